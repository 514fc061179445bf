# Scene files and camera paths: orbits against VTK's own vtkCamera (Azimuth, Elevation) at test time, keyframed
# paths against analytic answers.
ugvr_add_gtest(ugvr_scene_tests camera_path_test.cpp)
