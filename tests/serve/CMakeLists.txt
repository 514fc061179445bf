# ugvr serve end to end: its HTTP API against `ugvr render` (serve_api_test.py, one ctest entry per group so that
# they run in parallel, each with a server on a free port of its own), and the viewer page in headless chromium
# (viewer_e2e.cjs; its screenshot is left in the build folder, serve/e2e/viewer.png).
set(mesh ${UGVR_TEST_DATA_DIR}/onera-m6-small.vtu)
foreach(group SameBytesAsTheCommandLine RefusedRequests StartingSceneWithFiles UnderLoad Stopping)
  add_test(NAME ugvr_serve_api.${group}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_api_test.py $<TARGET_FILE:ugvr> ${mesh}
                   ${CMAKE_CURRENT_BINARY_DIR}/api-${group} ${group})
  set_tests_properties(ugvr_serve_api.${group} PROPERTIES TIMEOUT 900)
  if(UGVR_SANITIZE)
    set_tests_properties(ugvr_serve_api.${group} PROPERTIES ENVIRONMENT UGVR_SANITIZED=1)
  endif()
endforeach()
add_test(NAME ugvr_serve_viewer_e2e
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer_e2e.sh $<TARGET_FILE:ugvr> ${mesh} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/e2e)
set_tests_properties(ugvr_serve_viewer_e2e PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
# The render queue on its own (latest wins per client, its bounds).
ugvr_add_gtest(ugvr_serve_gate_tests render_gate_test.cpp ${PROJECT_SOURCE_DIR}/apps/ugvr/serve_gate.cpp)
target_include_directories(ugvr_serve_gate_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/ugvr)
