# Scene-level inputs: ParaView cameras (.pvcc files, scene keys) and colour maps (built-in and ParaView
# presets, checked against VTK's own vtkColorTransferFunction and vtkPiecewiseFunction through python3-vtk9).
ugvr_add_gtest(ugvr_scene_tests colormap_test.cpp colormap_vtk_test.cpp preset_reader_test.cpp colormap_scene_test.cpp
  paraview_camera_test.cpp)
