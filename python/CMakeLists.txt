# The Python module (docs/python.md): ugvr._ugvr, the library's bindings (pybind11), and the package around it
# (python/ugvr/), assembled in ${PROJECT_BINARY_DIR}/python/ugvr so that PYTHONPATH=build/python imports it.
# The extension holds the library's position-independent objects (ugvr_pic, cmake/UgvrInstall.cmake), so it
# needs no libugvr.so at run time.
set(UGVR_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ugvr)
# NO_EXTRAS: no link-time optimisation (the library objects are optimised already) and no stripping.
pybind11_add_module(ugvr_python MODULE NO_EXTRAS src/module.cpp src/error_bindings.cpp src/grid_bindings.cpp
                    src/scene_bindings.cpp src/renderer_bindings.cpp src/image_bindings.cpp)
set_target_properties(ugvr_python PROPERTIES OUTPUT_NAME _ugvr LIBRARY_OUTPUT_DIRECTORY ${UGVR_PYTHON_PACKAGE_DIR})
target_include_directories(ugvr_python PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(ugvr_python PRIVATE UGVR_VERSION="${PROJECT_VERSION}")
target_link_libraries(ugvr_python PRIVATE ugvr_pic ${UGVR_LIBRARY_DEPENDENCIES})

set(UGVR_PYTHON_SOURCES __init__.py __init__.pyi py.typed _errors.py _mesh.py _scene.py _render.py _image.py _vtk.py)
set(copied)
foreach(f ${UGVR_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${UGVR_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/${f} ${UGVR_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/${f})
  list(APPEND copied ${UGVR_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(ugvr_python_files ALL DEPENDS ${copied})
add_dependencies(ugvr_python ugvr_python_files)

# Installed for the interpreter it was built for: lib/python3.X/dist-packages on Debian (on sys.path for the
# prefixes /usr and /usr/local alike), its own site-packages elsewhere.
if(EXISTS /etc/debian_version)
  set(ugvr_python_default_dir lib/python3.${Python3_VERSION_MINOR}/dist-packages)
else()
  set(ugvr_python_default_dir lib/python3.${Python3_VERSION_MINOR}/site-packages)
endif()
set(UGVR_PYTHON_INSTALL_DIR ${ugvr_python_default_dir} CACHE PATH "Where `cmake --install` puts the ugvr Python package (relative: under the prefix)")
install(TARGETS ugvr_python LIBRARY DESTINATION ${UGVR_PYTHON_INSTALL_DIR}/ugvr)
list(TRANSFORM UGVR_PYTHON_SOURCES PREPEND ugvr/)
install(FILES ${UGVR_PYTHON_SOURCES} DESTINATION ${UGVR_PYTHON_INSTALL_DIR}/ugvr)
