#pragma once
// A camera made concrete for one image: the eye's frame and the pixel-centre rays (docs/scene-format.md, image
// conventions). Everything that needs a pixel's ray (projector, reference renderer) takes its numbers from
// here, so that they agree to the bit.
#include <vector>

#include "ugvr/scene.h"
#include "ugvr/vec3.h"

namespace ugvr {

struct View {
    int width = 0, height = 0;
    bool parallel = false;
    Vec3 eye;         // perspective: the eye; parallel: the centre of the image plane (the camera position)
    Vec3 right, up;   // image axes, orthonormal
    Vec3 forward;     // view direction d = -n, unit
    double tanX = 0;  // perspective: tan(theta/2) * W/H; parallel: half-width in world units
    double tanY = 0;  // perspective: tan(theta/2);       parallel: half-height in world units

    // Camera-frame coordinate of pixel column i and row j: X = x_ndc * tanX, Y = y_ndc * tanY.
    std::vector<double> columnX;  // width entries
    std::vector<double> rowY;     // height entries

    // Camera-frame coordinates of a world point: (right, up, forward) components of (p - eye).
    [[nodiscard]] Vec3 toCamera(Vec3 p) const {
        const Vec3 q = p - eye;
        return {dot(q, right), dot(q, up), dot(q, forward)};
    }
    // Factor from view depth (along forward) to distance along the pixel's ray: |(X, Y, 1)| in perspective,
    // 1 in parallel projection.
    [[nodiscard]] double depthScale(int i, int j) const;
    // World-space ray of pixel (i, j): origin and direction (direction not normalised: its forward component is 1).
    void pixelRay(int i, int j, Vec3& origin, Vec3& direction) const;
};

// Builds the view of a camera for a W x H image. The scene must have been validated.
View makeView(const CameraSpec& camera, int width, int height);

} // namespace ugvr
