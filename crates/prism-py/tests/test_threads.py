"""Rendering releases the GIL; Ctrl-C cancels between passes; renders run from
several Python threads at once."""

import _thread
import os
import signal
import threading

import numpy as np
import pytest

import prism
from conftest import SCENES


def long_render():
    # Far more samples than a test waits for: only an interrupt ends it soon.
    return prism.load(SCENES / "cornell.toml", width=32, height=32, spp=1 << 20)


def interrupt_main():
    _thread.interrupt_main()


def send_sigint():
    os.kill(os.getpid(), signal.SIGINT)


@pytest.mark.parametrize("interrupt", [interrupt_main, send_sigint])
def test_ctrl_c_stops_the_render_and_raises_keyboard_interrupt(interrupt):
    scene = long_render()
    seen = []

    def progress(done, total):
        # Interrupt from another thread once the render is under way.
        if done > 0 and not any(seen):
            threading.Timer(0.05, interrupt).start()
        seen.append(done)
        # Fails, rather than hangs, if the interrupt is lost.
        assert done < 4096, "the interrupt did not stop the render"

    with pytest.raises(KeyboardInterrupt):
        scene.render(progress=progress)
    assert seen[-1] < 1 << 20
    # The scene renders again afterwards.
    assert scene.render(spp=1).shape == (32, 32, 3)


def test_an_exception_in_progress_stops_the_render():
    class Stop(Exception):
        pass

    def progress(done, total):
        if done > 0:
            raise Stop()

    with pytest.raises(Stop):
        long_render().render(progress=progress)


def test_two_scenes_render_from_two_threads_at_once():
    a = prism.load(SCENES / "cornell.toml", width=24, height=24, spp=8)
    b = prism.load(SCENES / "whitted.toml", width=24, height=16)
    expected = [a.render(), b.render()]
    results = [None, None]
    started = threading.Barrier(2)

    def run(i, scene):
        started.wait()
        results[i] = scene.render()

    threads = [threading.Thread(target=run, args=(i, s)) for i, s in enumerate((a, b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], expected[0]) and np.array_equal(results[1], expected[1])


def test_the_gil_is_released_while_rendering():
    # Another Python thread keeps running while the main thread renders.
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=tick)
    before = len(ticks)
    t.start()
    prism.load(SCENES / "cornell.toml", width=32, height=32, spp=64).render()
    stop.set()
    t.join()
    assert len(ticks) - before > 10


def test_preview_hears_of_every_pass_and_its_last_image_is_the_render():
    s = prism.loads(
        "[render]\nwidth = 24\nheight = 16\nspp = 64\nintegrator = \"path\"\n"
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n"
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\n[[lights]]\ntype = \"point\"\nposition = [0, 3, 3]\n"
    )
    frames = []
    image = s.render(preview=lambda im: frames.append(im.copy()))
    assert frames and all(f.shape == (16, 24, 3) and f.dtype == np.float32 for f in frames)
    assert np.array_equal(frames[-1], image)
    with pytest.raises(TypeError, match="preview"):
        s.render(preview=3)


def test_notebook_preview_draws_once_then_updates(monkeypatch):
    import sys
    import types

    shown = []

    class Handle:
        def update(self, obj):
            shown.append(("update", obj))

    def display(obj, display_id=False):
        assert display_id is True
        shown.append(("display", obj))
        return Handle()

    fake = types.ModuleType("IPython.display")
    fake.display = display
    monkeypatch.setitem(sys.modules, "IPython", types.ModuleType("IPython"))
    monkeypatch.setitem(sys.modules, "IPython.display", fake)
    s = prism.loads("[render]\nwidth = 8\nheight = 8\nspp = 16\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n")
    p = prism.notebook_preview(tonemap="filmic")
    s.render(preview=p)
    assert shown[0][0] == "display" and all(k == "update" for k, _ in shown[1:])
    assert p.frames == len(shown) and shown[-1][1]._repr_png_()[:4] == b"\x89PNG"
