#pragma once
// The camera of each frame: the scene's orbit (azimuth, elevation, full turn) or its keyframed camera path
// (docs/scene-format.md, "camera_path").
#include <string>
#include <vector>

#include "ugvr/scene.h"

namespace ugvr {

// Frame k of an orbit: the camera turned by k x azimuth about view_up through the focal point (vtkCamera's
// Azimuth), then by k x elevation about the axis -right through the focal point (vtkCamera's Elevation: the
// eye rises towards view_up for positive angles; view_up itself is kept, as VTK keeps it). With fullTurn, the
// azimuth of frame k is k x 360 / orbit.frames.
CameraSpec orbitFrameCamera(const CameraSpec& camera, const OrbitSpec& orbit, int frame);

// The camera at `frame` on a keyframed path (keys sorted by frame, at least one): the keys' cameras exactly at
// their frames; between keys, position, focal point and view_up follow a cubic Hermite spline through the
// keys with Catmull-Rom tangents (m_i = (p_{i+1} - p_{i-1}) / (f_{i+1} - f_{i-1}), one-sided at the ends), and
// the view angle and parallel scale are interpolated linearly (so they never leave the keys' range). Before the
// first key and after the last, the camera holds still.
CameraSpec cameraOnPath(const std::vector<CameraKey>& keys, double frame);

// The camera of frame k of the scene: its camera path if it has one, else its orbit.
CameraSpec frameCamera(const Scene& scene, int frame);

// Every frame's camera checked (eye away from the focal point, view_up not along the view direction), for
// the scene's orbit.frames frames. Throws InputError naming `name` and the frame.
void validateFrameCameras(const Scene& scene, const std::string& name);

} // namespace ugvr
