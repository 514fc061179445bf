# The Python module's tests (pytest, Debian python3-pytest): one CTest test per file, against the package in
# build/python and the build's ugvr for the images it must equal. Run by hand:
#   PYTHONPATH=build/python UGVR_EXE=build/apps/ugvr /usr/bin/python3 -m pytest tests/python
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy, PIL, vtkmodules"
                RESULT_VARIABLE ugvr_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(ugvr_pytest_missing)
  message(STATUS "ugvr: no Python module tests (needs python3-pytest, python3-numpy, python3-pil, python3-vtk9)")
  return()
endif()
set(ugvr_python_env PYTHONPATH=${PROJECT_BINARY_DIR}/python UGVR_EXE=$<TARGET_FILE:ugvr> UGVR_SOURCE_DIR=${PROJECT_SOURCE_DIR})
foreach(name api render_cli arrays errors threads memory)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${ugvr_python_env}" TIMEOUT 600)
endforeach()
# The example of docs/python.md, run as written.
add_test(NAME python.example_render_onera
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/render_onera.py ${PROJECT_SOURCE_DIR}/data/onera-m6-small.vtu
                 ${CMAKE_CURRENT_BINARY_DIR}/onera-from-arrays.png)
set_tests_properties(python.example_render_onera PROPERTIES ENVIRONMENT "${ugvr_python_env}" TIMEOUT 300)
