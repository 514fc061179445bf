# 200 frames through the threaded renderer with random thread counts, buffer sizes, queue order and a tiny pool,
# every image compared with the first (also run under ThreadSanitizer by scripts/ci-sanitizers.sh).
ugvr_add_gtest(ugvr_stress_tests stress_test.cpp)
