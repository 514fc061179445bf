"""Rendering in a loop does not leak: 200 frames grow the process by less than a few MB."""
import os

import numpy as np

import ugvr
from conftest import ONERA


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_two_hundred_renders():
    renderer = ugvr.Renderer(ONERA, threads=2)
    scene = ugvr.Scene.auto(ONERA, width=96, height=72)
    for _ in range(20):  # allocator pools and caches settle
        renderer.render(scene)
        renderer.render(scene, dtype=np.uint8)
    before = rss_bytes()
    for k in range(200):
        image = renderer.render(scene, dtype=np.uint8 if k % 2 else np.float32)
        assert image.shape[:2] == (72, 96)
    grown = rss_bytes() - before
    assert grown < 4 * 1024 * 1024, f"RSS grew by {grown / 1024:.0f} KiB over 200 renders"


def test_renderers_made_and_dropped():
    mesh = ugvr.read(ONERA)
    scene = ugvr.Scene.auto(mesh, width=48, height=36)
    for _ in range(5):
        ugvr.Renderer(mesh, threads=2).render(scene)
    before = rss_bytes()
    for _ in range(30):
        ugvr.Renderer(mesh, threads=2).render(scene)
    grown = rss_bytes() - before
    assert grown < 8 * 1024 * 1024, f"RSS grew by {grown / 1024:.0f} KiB over 30 renderers"
