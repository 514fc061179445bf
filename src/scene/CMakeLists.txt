target_sources(ugvr_core PRIVATE scene_json.cpp view.cpp transfer_function.cpp
  auto_scene.cpp camera_fit.cpp scene_checks.cpp scene_writer.cpp)
