# Mesh input: the .vtu and legacy .vtk readers (fixtures in tests/fixtures/mesh-io).
ugvr_add_gtest(ugvr_io_tests
  fixture_read_test.cpp
  reader_features_test.cpp
  hostile_input_test.cpp
  onera_test.cpp)
target_link_libraries(ugvr_io_tests PRIVATE ZLIB::ZLIB)
