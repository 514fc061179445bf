# Mesh conversion: cell splitting, validation, field extraction, describeGrid.
target_sources(ugvr_core PRIVATE
  boundary_faces.cpp
  face_matching.cpp
  build_tet_mesh.cpp
  cell_tets.cpp
  selected_field.cpp
  cell_split.cpp
  describe_grid.cpp
  field_stats.cpp
  memory_estimate.cpp
  sample_field.cpp
  side_set_faces.cpp)
