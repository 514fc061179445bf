#pragma once
// Cameras chosen from a box, and the adjustments of any camera (docs/scene-format.md, "The automatic scene"):
// zoom, azimuth and elevation with vtkCamera's meaning, so that a ParaView user's numbers mean the same here.
#include <string>

#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// +x: the eye on the +x side looking towards -x, and so on; Iso: the three-quarter view (from -x, -y, +z's side,
// 30 degrees above the horizontal plane, 45 degrees round from -y).
enum class AxisView { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ, Iso };

// "+x", "-x", "+y", "-y", "+z", "-z" or "iso"; throws UsageError naming `what` otherwise.
AxisView parseAxisView(const std::string& text, const std::string& what);

// A perspective camera (view angle `viewAngleDeg`, vertical) looking at the box's centre from `view`'s direction,
// far enough that the box's bounding sphere fits the image of `width` x `height` pixels in both directions.
// view_up is the world axis closest to +z that is not along the view direction (+y for the +z and -z views).
CameraSpec fitCamera(const Bounds& box, AxisView view, int width, int height, double viewAngleDeg = 30);

// vtkCamera::Zoom: the view angle (perspective) or the parallel scale divided by `factor` (> 1 magnifies).
void zoomCamera(CameraSpec& camera, double factor);
// vtkCamera::Azimuth: the position turned by `degrees` about view_up through the focal point (right-handed).
void azimuthCamera(CameraSpec& camera, double degrees);
// vtkCamera::Elevation: the position turned by `degrees` about the image's left-pointing axis through the focal
// point (positive: the eye rises towards view_up), then view_up made orthogonal to the view direction (VTK's
// OrthogonalizeViewUp, which ParaView's interaction applies too), so that +-90 degrees stays well defined.
void elevationCamera(CameraSpec& camera, double degrees);

} // namespace ugvr
