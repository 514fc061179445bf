#pragma once
// A scene as scene-file JSON (docs/scene-format.md): what `ugvr scene` prints. Reading the text back with
// parseScene gives the same scene, every number to the bit.
#include <string>

#include "ugvr/scene.h"

namespace ugvr {

std::string sceneToJson(const Scene& scene);

} // namespace ugvr
