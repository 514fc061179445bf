# Input files: the mesh readers (.vtu, legacy .vtk) and the surface readers (.vtp, .stl, .obj).
target_sources(ugvr_core PRIVATE
  base64.cpp
  cell_types.cpp
  file_bytes.cpp
  io_common.cpp
  obj_reader.cpp
  read_grid.cpp
  read_surface.cpp
  stl_reader.cpp
  vtk_legacy_reader.cpp
  vtk_xml_arrays.cpp
  vtp_reader.cpp
  vtu_reader.cpp)
