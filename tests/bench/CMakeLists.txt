add_test(NAME BenchSmoke
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.py $<TARGET_FILE:ugvr>
                 ${PROJECT_SOURCE_DIR}/data/onera-m6-small.vtu ${PROJECT_SOURCE_DIR}/data/onera-small-default.json)
set_tests_properties(BenchSmoke PROPERTIES TIMEOUT 300)
