# Scene-level inputs: ParaView cameras (.pvcc files, scene keys), colour maps (built-in and ParaView presets,
# checked against VTK's own vtkColorTransferFunction and vtkPiecewiseFunction through python3-vtk9) and camera
# paths (orbits against VTK's own vtkCamera Azimuth and Elevation at test time, keyframed paths against analytic
# answers).
ugvr_add_gtest(ugvr_scene_tests colormap_test.cpp colormap_vtk_test.cpp preset_reader_test.cpp colormap_scene_test.cpp nan_color_test.cpp
  paraview_camera_test.cpp camera_path_test.cpp)
# The automatic scene and its parts: field statistics, cameras (checked against vtkCamera through python3-vtk9),
# the scene writer and the warnings.
ugvr_add_gtest(ugvr_auto_scene_tests auto_scene_test.cpp camera_fit_test.cpp field_stats_test.cpp scene_checks_test.cpp)
