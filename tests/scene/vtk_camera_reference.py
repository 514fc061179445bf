"""vtkCamera's Zoom, Azimuth and Elevation on a camera, for camera_fit_test.cpp.

usage: vtk_camera_reference.py px py pz fx fy fz ux uy uz angle zoom azimuth elevation
prints: position, focal point, view up (orthogonalised, as the image uses it) and view angle, on one line
"""
import sys

import vtk

v = [float(x) for x in sys.argv[1:]]
c = vtk.vtkCamera()
c.SetPosition(v[0:3])
c.SetFocalPoint(v[3:6])
c.SetViewUp(v[6:9])
c.SetViewAngle(v[9])
c.Zoom(v[10])
c.Azimuth(v[11])
c.Elevation(v[12])
c.OrthogonalizeViewUp()
print(" ".join(repr(x) for x in list(c.GetPosition()) + list(c.GetFocalPoint()) + list(c.GetViewUp()) + [c.GetViewAngle()]))
