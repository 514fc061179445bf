"""render() releases the GIL: Python runs while a frame renders, and two renderers render at once."""
import threading
import time

import numpy as np

import ugvr
from conftest import ONERA


def test_python_runs_while_a_frame_renders():
    renderer = ugvr.Renderer(ONERA, threads=1)
    scene = ugvr.Scene.auto(ONERA, width=480, height=360)
    renderer.render(scene)  # the renderer's threads and surfaces made before the measured frame
    done = threading.Event()
    ticks = []

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.05)
    start = time.perf_counter()
    renderer.render(scene)
    end = time.perf_counter()
    done.set()
    counter.join()
    during = [t for t in ticks if start < t < end]
    # With the GIL held the counter would stand still for the whole frame (it gets the GIL back only after 5 ms
    # switch intervals between bytecodes, never inside the C++ call); released, it runs all along.
    assert end - start > 0.01, "the frame was too quick to tell"
    assert len(during) > 1000, f"{len(during)} counter steps during a {1000 * (end - start):.0f} ms frame"
    gaps = np.diff([start, *during, end])
    assert gaps.max() < 0.5 * (end - start), f"the counter stopped for {1000 * gaps.max():.0f} ms of {1000 * (end - start):.0f}"


def test_two_threads_on_two_renderers():
    scenes = [ugvr.Scene.auto(ONERA, width=160, height=120), ugvr.Scene.auto(ONERA, "Cp", width=160, height=120).azimuth(40)]
    renderers = [ugvr.Renderer(ONERA, "p", threads=1), ugvr.Renderer(ONERA, "Cp", threads=1)]
    alone = [r.render(s, dtype=np.uint8) for r, s in zip(renderers, scenes)]
    together = [None, None]
    errors = []

    def work(k):
        try:
            for _ in range(3):
                together[k] = renderers[k].render(scenes[k], dtype=np.uint8)
        except Exception as e:  # reported by the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert all(np.array_equal(a, b) for a, b in zip(alone, together))


def test_one_renderer_from_two_threads():
    renderer = ugvr.Renderer(ONERA, threads=1)
    scene = ugvr.Scene.auto(ONERA, width=96, height=72)
    expected = renderer.render(scene, dtype=np.uint8)
    results = []
    threads = [threading.Thread(target=lambda: results.append(renderer.render(scene, dtype=np.uint8))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2 and all(np.array_equal(r, expected) for r in results)
