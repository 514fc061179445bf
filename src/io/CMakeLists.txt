# Input files: the mesh readers (.vtu, .pvtu, legacy .vtk, .msh, .cgns) and the surface readers (.vtp, .stl, .obj).
target_sources(ugvr_core PRIVATE
  base64.cpp
  block_decompress.cpp
  cell_types.cpp
  cgns_detect.cpp
  cgns_element_types.cpp
  cgns_file.cpp
  cgns_reader.cpp
  declared_counts.cpp
  exodus_file.cpp
  exodus_reader.cpp
  file_bytes.cpp
  grid_join.cpp
  io_common.cpp
  msh_cursor.cpp
  msh_reader.cpp
  netcdf_declared_size.cpp
  obj_reader.cpp
  pvtu_reader.cpp
  read_grid.cpp
  read_surface.cpp
  stl_reader.cpp
  time_series.cpp
  vtk_legacy_reader.cpp
  vtk_xml_arrays.cpp
  vtp_reader.cpp
  vtu_reader.cpp)
