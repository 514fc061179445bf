target_sources(ugvr_core PRIVATE scene_json.cpp camera_path.cpp view.cpp transfer_function.cpp)
