#!/usr/bin/python3
"""ugvr serve's HTTP API (docs/viewer.md) against the command line it must agree with.

Run by ctest: serve_api_test.py UGVR_BINARY MESH WORK_DIR [unittest arguments]. Each test class starts its own
server on a free port (--port 0, the port read from the line the server prints), so that tests run in parallel.
"""
import http.client
import json
import math
import os
import random
import re
import select
import signal
import subprocess
import sys
import threading
import time
import unittest

UGVR, MESH, WORK = sys.argv[1:4]
# A sanitizer build (tests/serve/CMakeLists.txt says so): frames take ten times as long, and the resident set holds
# AddressSanitizer's quarantine of freed memory (a leak is LeakSanitizer's finding at exit instead).
SANITIZED = os.environ.get("UGVR_SANITIZED") == "1"
THREADS = "2"  # the server and `ugvr render` alike: the same renderer configuration


class Server:
    """`ugvr serve MESH --port 0` running; .port is the port it printed."""

    def __init__(self, *extra):
        self.proc = subprocess.Popen([UGVR, "serve", MESH, "--port", "0", "--threads", THREADS, *extra],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self._read_line(timeout=180)
        match = re.search(r"http://([^/]+):(\d+)/", line)
        if not match:
            self.proc.kill()
            raise AssertionError("ugvr serve printed no URL: %r; stderr: %s" % (line, self.proc.stderr.read()))
        self.port = int(match.group(2))

    def _read_line(self, timeout):
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
        return self.proc.stdout.readline() if ready else ""

    def request(self, method, path, body=None, headers=None, timeout=120):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            conn.request(method, path, body=body, headers=headers or {})
            res = conn.getresponse()
            return res.status, dict(res.getheaders()), res.read()
        finally:
            conn.close()

    def render(self, scene, path="/api/render", headers=None):
        body = scene if isinstance(scene, (str, bytes)) else json.dumps(scene)
        return self.request("POST", path, body, {"Content-Type": "application/json", **(headers or {})})

    def info(self):
        status, _, body = self.request("GET", "/api/info")
        assert status == 200, status
        return json.loads(body)

    def rss_kib(self):
        with open("/proc/%d/status" % self.proc.pid) as f:
            return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))

    def stop(self, sig=signal.SIGTERM, timeout=30):
        """Sends `sig`, returns (exit status, stderr)."""
        self.proc.send_signal(sig)
        try:
            _, err = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            _, err = self.proc.communicate()
            raise AssertionError("ugvr serve did not stop within %d s of signal %d" % (timeout, sig))
        return self.proc.returncode, err


def cli_render(scene_text, name):
    """`ugvr render MESH --scene FILE -o FILE.png`: (exit status, PNG bytes or None, stderr)."""
    scene_path = os.path.join(WORK, name + ".json")
    png_path = os.path.join(WORK, name + ".png")
    with open(scene_path, "w") as f:
        f.write(scene_text)
    if os.path.exists(png_path):
        os.remove(png_path)
    run = subprocess.run([UGVR, "render", MESH, "--scene", scene_path, "-o", png_path, "--threads", THREADS, "--quiet"],
                         capture_output=True, text=True, timeout=300)
    if run.returncode != 0:
        return run.returncode, None, run.stderr
    with open(png_path, "rb") as f:
        return run.returncode, f.read(), run.stderr


def turned(camera, azimuth_deg, elevation_deg):
    """The camera turned about view_up and then about the image's horizontal axis, through the focal point."""
    def rot(v, axis, deg):
        t = math.radians(deg)
        c, s = math.cos(t), math.sin(t)
        d = sum(a * b for a, b in zip(axis, v))
        cr = [axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2], axis[0] * v[1] - axis[1] * v[0]]
        return [v[i] * c + cr[i] * s + axis[i] * d * (1 - c) for i in range(3)]

    def unit(v):
        n = math.sqrt(sum(x * x for x in v))
        return [x / n for x in v]

    fp, pos = camera["focal_point"], camera["position"]
    offset = [p - f for p, f in zip(pos, fp)]
    up = unit(camera["view_up"])
    offset = rot(offset, up, azimuth_deg)
    right = unit([-(offset[1] * up[2] - offset[2] * up[1]), -(offset[2] * up[0] - offset[0] * up[2]),
                  -(offset[0] * up[1] - offset[1] * up[0])])
    offset = rot(offset, right, elevation_deg)
    out = dict(camera)
    out["position"] = [f + o for f, o in zip(fp, offset)]
    out["view_up"] = rot(up, right, elevation_deg)
    return out


class SameBytesAsTheCommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        cls.start = cls.server.info()["scene"]

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def check_same(self, scene, name):
        text = json.dumps(scene, indent=1)
        status, headers, png = self.server.render(text)
        self.assertEqual(status, 200, png[:400])
        self.assertEqual(headers.get("Content-Type"), "image/png")
        self.assertGreater(float(headers["X-Ugvr-Frame-Ms"]), 0)
        self.assertGreater(int(headers["X-Ugvr-Segments"]), 0)
        code, expected, err = cli_render(text, name)
        self.assertEqual(code, 0, err)
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        self.assertTrue(png == expected, "%s: /api/render gave %d bytes, ugvr render %d bytes, not the same" %
                        (name, len(png), len(expected)))
        return png

    def test_the_starting_scene(self):
        scene = dict(self.start, width=160, height=120)
        self.check_same(scene, "start")

    def test_turned_camera_colormap_walls_and_legend(self):
        scene = dict(self.start, width=200, height=140, camera=turned(self.start["camera"], 70, 20))
        tf = dict(scene["transfer_function"])
        tf.pop("color_points", None)
        scene["transfer_function"] = tf
        scene["colormap"] = "Viridis"
        scene["surfaces"] = "walls"
        scene["legend"] = True
        first = self.check_same(scene, "viridis")
        self.assertNotEqual(first, self.check_same(dict(scene, colormap="Inferno"), "inferno"))

    def test_another_field_in_parallel_projection(self):
        camera = dict(turned(self.start["camera"], -40, 10), parallel=True, parallel_scale=3.0)
        scene = {"field": "Cp", "width": 120, "height": 150, "background": [1, 1, 1], "camera": camera,
                 "transfer_function": {"color_points": [[-0.57, 0, 0, 1], [0.93, 1, 0, 0]],
                                       "opacity_points": [[-0.57, 0.5], [0.0, 0.0], [0.93, 2.0]]},
                 "surfaces": "none"}
        self.check_same(scene, "cp")
        self.check_same(dict(self.start, width=64, height=48), "back-to-start")  # and back to the first field


class RefusedRequests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        cls.start = cls.server.info()["scene"]

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def assert_refused(self, body, status, *fragments, headers=None, path="/api/render"):
        got, response_headers, text = self.server.render(body, path=path, headers=headers)
        self.assertEqual(got, status, text[:500])
        for fragment in fragments:
            self.assertIn(fragment, text.decode())
        self.assertNotIn("Access-Control-Allow-Origin", response_headers)
        return text.decode()

    def assert_cli_message(self, body, name):
        """400 with the message `ugvr render --scene` prints for the same scene (its file name aside)."""
        text = self.assert_refused(body, 400)
        code, _, err = cli_render(body, name)
        self.assertEqual(code, 1)
        cli = err.strip().splitlines()[-1]
        scene_path = os.path.join(WORK, name + ".json")
        self.assertIn(scene_path + ": ", cli)
        self.assertEqual(text.strip().replace("request: ", "", 1), cli.split(scene_path + ": ", 1)[1])

    def test_malformed_json_has_the_command_lines_message(self):
        self.assert_cli_message('{"field": "p", "camera": ', "truncated")

    def test_out_of_range_values_have_the_command_lines_messages(self):
        self.assert_cli_message(json.dumps(dict(self.start, width=0)), "width0")
        self.assert_cli_message(json.dumps(dict(self.start, width=16385)), "wide")
        self.assert_cli_message(json.dumps(dict(self.start, width=16384, height=16384)), "many-pixels")
        camera = dict(self.start["camera"], focal_point=self.start["camera"]["position"])
        self.assert_cli_message(json.dumps(dict(self.start, camera=camera)), "eye-at-focus")

    def test_unknown_field(self):
        self.assert_refused(json.dumps(dict(self.start, field="nope")), 400, "nope")
        self.assert_refused(json.dumps(dict(self.start, field="U", component=7)), 400, "component")
        status, _, _ = self.server.render(dict(self.start, width=32, height=32))
        self.assertEqual(status, 200, "the refused field left the server unable to render")

    def test_no_file_may_be_named(self):
        self.assert_refused(json.dumps(dict(self.start, surfaces="/etc/passwd")), 400, "key surfaces", "names a file")
        self.assert_refused(json.dumps(dict(self.start, surfaces={"source": "wing.stl"})), 400, "surfaces.source")
        tf = {"opacity_points": self.start["transfer_function"]["opacity_points"]}
        self.assert_refused(json.dumps(dict(self.start, transfer_function=tf, colormap="/tmp/maps.json")), 400, "key colormap")
        self.assert_refused(json.dumps(dict(self.start, transfer_function=tf, colormap={"preset": "x.json"})), 400,
                            "colormap.preset")

    def test_deep_nesting_and_other_bodies(self):
        self.assert_refused("[" * 100000, 400, "nested more than 64 deep")
        self.assert_refused("[1, 2]", 400, "expected a JSON object")
        self.assert_refused("", 400, "empty")
        self.assert_refused(json.dumps(dict(self.start, orbit={"frames": 3})), 400, "3 frames")

    def test_bad_query_and_content_type(self):
        scene = json.dumps(dict(self.start, width=32, height=32))
        self.assert_refused(scene, 400, "format=gif", path="/api/render?format=gif")
        self.assert_refused(scene, 400, "quality=0", path="/api/render?format=jpeg&quality=0")
        self.assert_refused(scene, 400, "client id", headers={"X-Ugvr-Client": "a b"})
        self.assert_refused(scene, 415, "application/json", headers={"Content-Type": "text/plain"})

    def test_jpeg_when_asked(self):
        scene = json.dumps(dict(self.start, width=48, height=40))
        status, headers, data = self.server.render(scene, path="/api/render?format=jpeg&quality=70")
        self.assertEqual(status, 200)
        self.assertEqual(headers["Content-Type"], "image/jpeg")
        self.assertEqual(data[:3], b"\xff\xd8\xff")
        status, headers, data = self.server.render(scene, headers={"Accept": "image/jpeg"})
        self.assertEqual(headers["Content-Type"], "image/jpeg")

    def test_oversize_body_is_413(self):
        body = json.dumps(dict(self.start, title="x" * (1 << 20)))
        self.assert_refused(body, 413, "1 MiB")

    def test_unknown_paths_are_404(self):
        for method, path in [("GET", "/nope"), ("GET", "/api/nope"), ("POST", "/api/info"), ("GET", "/api/render"),
                             ("GET", "/../etc/passwd")]:
            status, headers, _ = self.server.request(method, path, body="{}" if method == "POST" else None)
            self.assertIn(status, (400, 404, 405), (method, path))
            self.assertNotIn("Access-Control-Allow-Origin", headers)

    def test_other_host_names_are_refused(self):
        status, _, text = self.server.request("GET", "/api/info", headers={"Host": "attacker.example:80"})
        self.assertEqual(status, 403, text)
        status, _, _ = self.server.request("GET", "/api/info", headers={"Host": "localhost:%d" % self.server.port})
        self.assertEqual(status, 200)

    def test_the_page_is_served(self):
        status, headers, body = self.server.request("GET", "/")
        self.assertEqual(status, 200)
        self.assertTrue(headers["Content-Type"].startswith("text/html"))
        self.assertIn(b'<script src="viewer.js">', body)
        status, headers, body = self.server.request("GET", "/viewer.js")
        self.assertEqual(status, 200)
        self.assertIn(b"/api/render", body)
        self.assertNotIn(b"http://", body.replace(b"http://127", b""))  # nothing fetched from elsewhere

    def test_info_describes_the_mesh(self):
        info = self.server.info()
        self.assertEqual(info["mesh"]["tets"], 68965)
        names = [f["name"] for f in info["fields"]]
        self.assertEqual(names, ["p", "Umag", "Cp", "Phi", "U"])
        p = info["fields"][0]
        self.assertAlmostEqual(p["range"][0], -0.284995, places=5)
        self.assertAlmostEqual(p["range"][1], 0.46628, places=5)
        self.assertEqual(sum(p["histogram"]["counts"]), 14671)
        self.assertEqual(info["fields"][4]["components"], 3)
        self.assertIn("Viridis", info["colormaps"])
        self.assertGreater(info["walls"]["faces"], 0)
        self.assertEqual(info["scene"]["field"], "p")


class StartingSceneWithFiles(unittest.TestCase):
    def test_the_page_gets_a_scene_it_may_post(self):
        # --scene may name files (a preset, a surface); the scene the page gets names none and renders.
        with open(os.path.join(WORK, "maps.json"), "w") as f:
            json.dump([{"Name": "Two", "ColorSpace": "RGB", "RGBPoints": [0, 0, 0, 1, 1, 1, 0, 0]}], f)
        with open(os.path.join(WORK, "wing.stl"), "w") as f:
            f.write("solid w\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                    "endloop\nendfacet\nendsolid w\n")
        probe = Server()
        start = probe.info()["scene"]
        probe.stop()
        scene = dict(start, colormap="maps.json:Two", surfaces="wing.stl")
        scene["transfer_function"] = {"opacity_points": start["transfer_function"]["opacity_points"]}
        path = os.path.join(WORK, "with-files.json")
        with open(path, "w") as f:
            json.dump(scene, f)
        server = Server("--scene", path)
        try:
            given = server.info()["scene"]
            self.assertNotIn("colormap", given)
            self.assertEqual(given["transfer_function"]["color_points"][0][1:], [0, 0, 1])
            self.assertIn("walls", json.dumps(given["surfaces"]))
            status, _, body = server.render(dict(given, width=40, height=30))
            self.assertEqual(status, 200, body[:300])
        finally:
            code, err = server.stop()
        self.assertEqual(code, 0)
        self.assertIn("the viewer shows the walls instead", err)


class UnderLoad(unittest.TestCase):
    def test_eight_clients_of_25_requests_with_random_cameras(self):
        server = Server()
        try:
            start = server.info()["scene"]
            results, errors = [], []

            def client(k):
                rng = random.Random(k)
                conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=300)
                for i in range(25):
                    scene = dict(start, width=rng.randint(40, 160), height=rng.randint(40, 160),
                                 camera=turned(start["camera"], rng.uniform(-180, 180), rng.uniform(-60, 60)))
                    try:
                        conn.request("POST", "/api/render", json.dumps(scene),
                                     {"Content-Type": "application/json", "X-Ugvr-Client": "c%d" % k})
                        res = conn.getresponse()
                        data = res.read()
                        results.append((res.status, data[:8]))
                    except Exception as e:  # noqa: BLE001 (any failure is the test's finding)
                        errors.append(repr(e))
                        conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=300)
                conn.close()

            for _ in range(2):  # warm: the allocator's arenas for every thread
                server.render(dict(start, width=160, height=160))
            rss_before = server.rss_kib()
            threads = [threading.Thread(target=client, args=(k,)) for k in range(8)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
            self.assertEqual(errors, [])
            self.assertEqual(len(results), 200)
            self.assertEqual([r for r in results if r != (200, b"\x89PNG\r\n\x1a\n")], [])
            growth = server.rss_kib() - rss_before
            if not SANITIZED:
                self.assertLess(growth, 150 * 1024, "the server's memory grew by %d KiB over 200 requests" % growth)
            self.assertIsNone(server.proc.poll())
        finally:
            code, err = server.stop()
        self.assertEqual(code, 0, err)

    def test_latest_wins_within_a_client(self):
        server = Server()
        try:
            start = server.info()["scene"]
            answers = {}

            def post(name, scene, client):
                status, _, _ = server.render(scene, headers={"X-Ugvr-Client": client})
                answers[name] = (status, time.monotonic())

            side = 1024 if SANITIZED else 2048  # long enough to queue behind, well within the 30 s a request may wait
            big = threading.Thread(target=post, args=("big", dict(start, width=side, height=side), "other"))
            big.start()
            time.sleep(0.3)  # the large frame is being rendered: the next requests wait
            small, sent = [], []
            for k in range(3):
                t = threading.Thread(target=post, args=("s%d" % k, dict(start, width=64 + k, height=64), "dragger"))
                sent.append(time.monotonic())
                t.start()
                small.append(t)
                time.sleep(0.05)
            for t in [big] + small:
                t.join()
            self.assertEqual(answers["big"][0], 200)
            if answers["big"][1] < sent[2]:
                self.skipTest("the large frame was done before the last small request was sent (a fast machine)")
            self.assertEqual((answers["s0"][0], answers["s1"][0], answers["s2"][0]), (409, 409, 200))
            self.assertLess(answers["s0"][1], answers["big"][1], "the superseded request was answered only after the render")
        finally:
            code, err = server.stop()
        self.assertEqual(code, 0, err)


class Stopping(unittest.TestCase):
    def check_stops(self, sig):
        server = Server()
        start = server.info()["scene"]
        status, _, _ = server.render(dict(start, width=64, height=64))
        self.assertEqual(status, 200)
        # A request still rendering when the signal comes is answered or cut, never a crash.
        t = threading.Thread(target=lambda: self._ignore(server.render, dict(start, width=512, height=512)))
        t.start()
        time.sleep(0.05)
        code, err = server.stop(sig)
        t.join()
        self.assertEqual(code, 0, err)
        self.assertIn("ugvr serve: stopped", err)

    @staticmethod
    def _ignore(f, *args):
        try:
            f(*args)
        except Exception:  # noqa: BLE001 (the connection may be closed by the stop)
            pass

    def test_sigint(self):
        self.check_stops(signal.SIGINT)

    def test_sigterm(self):
        self.check_stops(signal.SIGTERM)

    def test_refuses_a_port_in_use(self):
        first = Server()
        try:
            run = subprocess.run([UGVR, "serve", MESH, "--port", str(first.port)], capture_output=True, text=True, timeout=120)
            self.assertEqual(run.returncode, 1)
            self.assertIn("cannot listen there", run.stderr)
        finally:
            first.stop()

    def test_warns_when_not_loopback(self):
        server = Server("--host", "0.0.0.0")
        code, err = server.stop()
        self.assertEqual(code, 0)
        self.assertIn("warning: --host 0.0.0.0", err)


if __name__ == "__main__":
    os.makedirs(WORK, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + sys.argv[4:], verbosity=2)
