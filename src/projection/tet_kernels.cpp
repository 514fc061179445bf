// The projector's dispatch point: each instruction set's kernels (tet_kernel_*.cpp, point_transform_*.cpp).
#include "projection/tet_projector.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ugvr {

#define UGVR_DECLARE_PROJECT_TETS(ns)                                                                                \
    namespace ns {                                                                                                     \
    void projectTets(TetProjector&, const CellBlock&, const ProjectedVertices&, const std::uint32_t*, std::size_t,   \
                     const ProjectionSetup&, SinkRef&);                                                                \
    void transformPoints(const double*, const double*, const double*, std::size_t, const ProjectionSetup&,            \
                         const PointsInView&);                                                                         \
    }
UGVR_DECLARE_PROJECT_TETS(scalar)
#if UGVR_KERNELS_AVX2
UGVR_DECLARE_PROJECT_TETS(avx2)
#endif
#if UGVR_KERNELS_AVX512
UGVR_DECLARE_PROJECT_TETS(avx512)
#endif
#undef UGVR_DECLARE_PROJECT_TETS

ProjectTetsKernel projectTetsKernel(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return scalar::projectTets;
#if UGVR_KERNELS_AVX2
    case Isa::Avx2: return avx2::projectTets;
#endif
#if UGVR_KERNELS_AVX512
    case Isa::Avx512: return avx512::projectTets;
#endif
    default: break;
    }
    throw std::logic_error(std::string("projector kernel for ") + isaName(isa) + " not compiled in");
}

TransformPointsKernel transformPointsKernel(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return scalar::transformPoints;
#if UGVR_KERNELS_AVX2
    case Isa::Avx2: return avx2::transformPoints;
#endif
#if UGVR_KERNELS_AVX512
    case Isa::Avx512: return avx512::transformPoints;
#endif
    default: break;
    }
    throw std::logic_error(std::string("point transform for ") + isaName(isa) + " not compiled in");
}

} // namespace ugvr
