# Input files: the .vtu and legacy .vtk readers (fixtures in tests/fixtures/mesh-io) and the surface readers
# (.stl, .obj, .vtp: hand-written files, and VTK's writers at test time through make_surface_files.py).
ugvr_add_gtest(ugvr_io_tests
  exodus_reader_test.cpp
  fixture_read_test.cpp
  format_files_test.cpp
  reader_features_test.cpp
  hostile_input_test.cpp
  msh_reader_test.cpp
  onera_test.cpp
  surface_readers_test.cpp
  time_series_test.cpp)
target_link_libraries(ugvr_io_tests PRIVATE ZLIB::ZLIB PkgConfig::LZ4 PkgConfig::LZMA)
target_link_libraries(ugvr_io_tests PRIVATE ${UGVR_EXODUSII_LIBRARY})  # exodus_reader_test.cpp writes its files through the library
