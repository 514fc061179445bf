target_sources(ugvr_core PRIVATE scene_json.cpp view.cpp transfer_function.cpp annotation_spec.cpp)
