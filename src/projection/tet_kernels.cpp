// The projector's dispatch point: each instruction set's kernel (tet_kernel_*.cpp).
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
    void transformBlock(const CellBlock&, const ProjectionSetup&, ProjectedVertices&);                                 \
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

TransformBlockKernel transformBlockKernel(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return scalar::transformBlock;
#if UGVR_KERNELS_AVX2
    case Isa::Avx2: return avx2::transformBlock;
#endif
#if UGVR_KERNELS_AVX512
    case Isa::Avx512: return avx512::transformBlock;
#endif
    default: break;
    }
    throw std::logic_error(std::string("block transform for ") + isaName(isa) + " not compiled in");
}

} // namespace ugvr
