"""Measures `prism serve`: the render's slowdown with a viewer polling as the
page does (status every 200 ms, the PNG of every new frame) against none,
runs interleaved, and the time to the first image. Not a test: numbers for
docs/serve.md. Usage: measure_serve.py PRISM SCENE RUNS [ARGS...]"""

import json
import re
import statistics
import subprocess
import sys
import threading
import time
import urllib.request

PRISM, SCENE, RUNS, ARGS = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]


def get(url):
    with urllib.request.urlopen(url, timeout=60) as r:
        return r.read()


def serve_run(viewer):
    t0 = time.monotonic()
    p = subprocess.Popen([PRISM, "serve", SCENE, "--port", "0", "-o", "/tmp/measure-serve.png", *ARGS],
                         stderr=subprocess.PIPE, text=True)
    url = re.search(r"(http://\S+/)", p.stderr.readline()).group(1)
    served = time.monotonic()
    first = None
    while first is None:
        try:
            get(url + "frame.png")
            first = time.monotonic()
        except urllib.error.HTTPError:
            time.sleep(0.01)
    stop, frames = threading.Event(), [0]

    def watch():
        shown = -1
        while not stop.is_set():
            s = json.loads(get(url + "status"))
            if s["frame"] != shown:
                get(url + "frame.png")
                shown = s["frame"]
                frames[0] += 1
            time.sleep(0.2)

    t = threading.Thread(target=watch)
    if viewer:
        t.start()
    while True:
        s = json.loads(get(url + "status"))
        if s["state"] == "complete":
            break
        time.sleep(0.2 if viewer else 0.5)
    stop.set()
    if viewer:
        t.join()
    p.send_signal(2)
    p.communicate(timeout=60)
    return s["elapsed"], first - served, first - t0, frames[0]


def render_run():
    t0 = time.monotonic()
    subprocess.run([PRISM, "render", SCENE, "-q", "-o", "/tmp/measure-render.png", *ARGS], check=True)
    return time.monotonic() - t0


alone, watched, cli, firsts, frames = [], [], [], [], []
for i in range(RUNS):
    e, f_served, f_start, _ = serve_run(False)
    alone.append(e)
    e, _, _, n = serve_run(True)
    watched.append(e)
    frames.append(n)
    firsts.append((f_served, f_start))
    cli.append(render_run())
    print(f"run {i}: no viewer {alone[-1]:.3f} s, viewer {watched[-1]:.3f} s ({n} frames), "
          f"prism render {cli[-1]:.3f} s (process), first image {f_served:.3f} s after serving, {f_start:.3f} s after start",
          flush=True)
m_a, m_w = statistics.median(alone), statistics.median(watched)
print(f"median render time: no viewer {m_a:.3f} s, viewer {m_w:.3f} s: {100 * (m_w / m_a - 1):+.1f} %")
print(f"median first image: {statistics.median(f[0] for f in firsts):.3f} s after serving began, "
      f"{statistics.median(f[1] for f in firsts):.3f} s after the process started")
