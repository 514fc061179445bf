# Mesh conversion: conforming cell splitting, validation, field extraction, describeGrid, boundary face matching; a
# time step's field on a kept mesh and its blocks (replaceField, Partition::setField).
ugvr_add_gtest(ugvr_mesh_tests
  split_test.cpp
  build_tet_mesh_test.cpp
  build_threads_test.cpp
  boundary_faces_test.cpp
  face_matching_test.cpp
  replace_field_test.cpp)
