"""Prints, as JSON, the camera positions vtkCamera gives for orbits: for each case (position, focal point,
view up, azimuth and elevation per frame, frame count) and each frame k, a fresh camera turned by
Azimuth(k * azimuth) and then Elevation(k * elevation). The reference for tests/scene/camera_path_test.cpp."""
import json
import sys

from vtkmodules.vtkRenderingCore import vtkCamera


def main():
    cases = json.load(sys.stdin)
    out = []
    for c in cases:
        frames = []
        for k in range(c["frames"]):
            cam = vtkCamera()
            cam.SetPosition(*c["position"])
            cam.SetFocalPoint(*c["focal_point"])
            cam.SetViewUp(*c["view_up"])
            cam.Azimuth(k * c["azimuth"])
            cam.Elevation(k * c["elevation"])
            frames.append(list(cam.GetPosition()))
        out.append(frames)
    json.dump(out, sys.stdout)


main()
