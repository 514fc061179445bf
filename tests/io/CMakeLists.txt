# Input files: the .vtu and legacy .vtk readers (fixtures in tests/fixtures/mesh-io) and the surface readers
# (.stl, .obj, .vtp: hand-written files, and VTK's writers at test time through make_surface_files.py); CGNS
# files written at test time through the CGNS library (cgns_writer.cpp).
ugvr_add_gtest(ugvr_io_tests
  cgns_reader_test.cpp
  cgns_writer.cpp
  exodus_cube.cpp
  exodus_reader_test.cpp
  exodus_side_set_test.cpp
  fixture_read_test.cpp
  format_files_test.cpp
  grid_join_test.cpp
  reader_features_test.cpp
  hostile_input_test.cpp
  msh_reader_test.cpp
  onera_test.cpp
  surface_readers_test.cpp
  series_reader_test.cpp
  time_series_test.cpp
  connectivity_check_test.cpp
  truncated_file_test.cpp)
target_link_libraries(ugvr_io_tests PRIVATE ZLIB::ZLIB PkgConfig::LZ4 PkgConfig::LZMA CGNS::CGNS)  # CGNS: the test files' writer
target_link_libraries(ugvr_io_tests PRIVATE ${UGVR_EXODUSII_LIBRARY})  # exodus_reader_test.cpp writes its files through the library

# The seeds of the CGNS fuzz target, written by the CGNS library (run by hand; its output is committed under
# fuzz/corpus/cgns, see fuzz/make_seeds.py).
add_executable(ugvr_make_cgns_seeds make_cgns_seeds.cpp cgns_writer.cpp)
target_link_libraries(ugvr_make_cgns_seeds PRIVATE ugvr_core CGNS::CGNS)
# The side set seeds of the Exodus fuzz target, written by the Exodus library (run by hand; committed under
# fuzz/corpus/exodus).
add_executable(ugvr_make_exodus_seeds make_exodus_seeds.cpp exodus_cube.cpp)
target_link_libraries(ugvr_make_exodus_seeds PRIVATE ${UGVR_EXODUSII_LIBRARY})
target_include_directories(ugvr_make_exodus_seeds PRIVATE ${UGVR_EXODUSII_INCLUDE_DIR})
