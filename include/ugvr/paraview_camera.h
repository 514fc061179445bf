#pragma once
// ParaView's camera files (.pvcc, "Save Camera" in ParaView's camera dialog): the render view's
// CameraPosition, CameraFocalPoint, CameraViewUp, CameraViewAngle, CameraParallelScale and
// CameraParallelProjection, as XML (<PVCameraConfiguration><Proxy><Property name=...><Element .../>).
// docs/scene-format.md, "camera", describes them.
#include <string>

#include "ugvr/scene.h"

namespace ugvr {

// Parses .pvcc XML text; `name` is used in messages. CameraPosition and CameraFocalPoint are required, the
// others default as in ParaView (view up +y, 30 degrees, perspective). Throws InputError naming the file and
// the property.
CameraSpec parseParaViewCamera(const std::string& xmlText, const std::string& name);
CameraSpec loadParaViewCamera(const std::string& path);

// The camera as a .pvcc file that ParaView's camera dialog loads ("Load Camera"): its six properties, also
// CenterOfRotation (the focal point) as ParaView writes it, numbers in full precision (%.17g), so that
// parseParaViewCamera gives the camera back bit for bit.
std::string paraViewCameraXml(const CameraSpec& camera);

} // namespace ugvr
