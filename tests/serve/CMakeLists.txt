# ugvr serve end to end: its HTTP API against `ugvr render` (serve_api_test.py, one ctest entry per group so that
# they run in parallel, each with a server on a free port of its own).
set(mesh ${UGVR_TEST_DATA_DIR}/onera-m6-small.vtu)
foreach(group SameBytesAsTheCommandLine RefusedRequests UnderLoad Stopping)
  add_test(NAME ugvr_serve_api.${group}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_api_test.py $<TARGET_FILE:ugvr> ${mesh}
                   ${CMAKE_CURRENT_BINARY_DIR}/api-${group} ${group})
  set_tests_properties(ugvr_serve_api.${group} PROPERTIES TIMEOUT 900)
endforeach()
# The render queue on its own (latest wins per client, its bounds).
ugvr_add_gtest(ugvr_serve_gate_tests render_gate_test.cpp ${PROJECT_SOURCE_DIR}/apps/ugvr/serve_gate.cpp)
target_include_directories(ugvr_serve_gate_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/ugvr)
