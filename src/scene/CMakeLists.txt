target_sources(ugvr_core PRIVATE scene_json.cpp camera_path.cpp view.cpp transfer_function.cpp annotation_spec.cpp
  color_spaces.cpp colormap_sampling.cpp colormap_presets.cpp colormap.cpp colormap_scene.cpp nan_color.cpp
  paraview_camera.cpp small_text_file.cpp auto_scene.cpp camera_fit.cpp scene_checks.cpp scene_writer.cpp
  scene_surfaces.cpp)

# The built-in colour maps (ParaView's presets, presets/builtin_presets.json) compiled into the library.
set(UGVR_BUILTIN_PRESETS ${CMAKE_CURRENT_SOURCE_DIR}/presets/builtin_presets.json)
set(UGVR_BUILTIN_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_presets_data.cpp)
add_custom_command(OUTPUT ${UGVR_BUILTIN_PRESETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${UGVR_BUILTIN_PRESETS} -DOUTPUT=${UGVR_BUILTIN_PRESETS_CPP}
          -DSYMBOL=kBuiltinPresetsJson -P ${CMAKE_CURRENT_SOURCE_DIR}/presets/embed_text.cmake
  DEPENDS ${UGVR_BUILTIN_PRESETS} ${CMAKE_CURRENT_SOURCE_DIR}/presets/embed_text.cmake
  COMMENT "Embedding the built-in colour maps")
# ugvr_core is defined in the top folder: it sees the generated file through a target of this folder.
add_custom_target(ugvr_builtin_presets DEPENDS ${UGVR_BUILTIN_PRESETS_CPP})
set_source_files_properties(${UGVR_BUILTIN_PRESETS_CPP} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES GENERATED TRUE)
target_sources(ugvr_core PRIVATE ${UGVR_BUILTIN_PRESETS_CPP})
add_dependencies(ugvr_core ugvr_builtin_presets)
