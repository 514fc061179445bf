# Mesh conversion: conforming cell splitting, validation, field extraction, describeGrid.
ugvr_add_gtest(ugvr_mesh_tests
  split_test.cpp
  build_tet_mesh_test.cpp
  boundary_faces_test.cpp)
