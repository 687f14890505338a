"""Browser tests of `prism serve`: headless Chromium, driven over WebDriver,
against a real server. Usage: test_serve.py PRISM CHROMEDRIVER [SHOTS_DIR]
(run.sh finds both). Each check prints one line; any failure exits 1."""

import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

from webdriver import Session, mean, read_png, rmse

PRISM, DRIVER = sys.argv[1], sys.argv[2]
SHOTS = sys.argv[3] if len(sys.argv) > 3 else None
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WHITTED = os.path.join(ROOT, "scenes", "whitted.toml")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def wait(predicate, what, limit=120.0):
    """Polls until `predicate()` is true; a hang is a failure, not a timing."""
    end = time.monotonic() + limit
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"gave up waiting for {what}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Serve:
    """`prism serve SCENE ARGS` on a free port."""

    def __init__(self, scene, *args, cwd):
        self.proc = subprocess.Popen([PRISM, "serve", scene, "--port", "0", *args], cwd=cwd,
                                     stderr=subprocess.PIPE, text=True)
        line = self.proc.stderr.readline()
        m = re.search(r"serving (http://\S+/)", line)
        assert m, f"prism serve printed {line!r}"
        self.url = m.group(1)

    def status(self):
        import json
        with urllib.request.urlopen(self.url + "status", timeout=30) as r:
            return json.loads(r.read())

    def stop(self):
        self.proc.send_signal(2)
        try:
            return self.proc.communicate(timeout=60)[1]
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return ""


def canvas(b):
    return read_png(b.element_png("#frame"))


def cli_png(scene, args, cwd, name):
    out = os.path.join(cwd, name)
    subprocess.run([PRISM, "render", scene, "-q", "-o", out, *args], check=True, cwd=cwd)
    with open(out, "rb") as f:
        return read_png(f.read())


def main():
    tmp = tempfile.mkdtemp(prefix="prism-browser-")
    port = free_port()
    driver = subprocess.Popen([DRIVER, f"--port={port}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    servers = []
    b = None
    try:
        wait(lambda: _up(f"http://127.0.0.1:{port}/status"), "chromedriver")
        b = Session(f"http://127.0.0.1:{port}", ["--headless=new", "--no-sandbox", "--disable-gpu",
                                                  "--window-size=1400,900", "--force-device-scale-factor=1"])
        # 1. The image appears and refines toward the CLI's image (path tracer, noisy at first).
        scene = os.path.join(tmp, "whitted.toml")
        shutil.copy(WHITTED, scene)
        args = ["--width", "160", "--height", "90", "--integrator", "path", "--spp", "2048"]
        s = Serve(scene, *args, "-o", os.path.join(tmp, "out.png"), cwd=tmp)
        servers.append(s)
        t0 = time.monotonic()
        b.get(s.url)
        check(b.script("return document.title") == "prism serve", "the page loads")
        wait(lambda: b.script("return document.getElementById('frame').dataset.frame || null"), "a first frame")
        first_image = time.monotonic() - t0
        print(f"     first image {first_image:.2f} s after the page was asked for (under load)")
        shots = []
        while True:
            st = s.status()
            shots.append(canvas(b))
            if st["state"] == "complete":
                break
            time.sleep(0.3)
        time.sleep(0.5)
        shots.append(canvas(b))
        # The CLI's image of the same scene and settings, rendered afterwards
        # so that it does not share the cores with the served render.
        cli = cli_png(scene, args, tmp, "cli.png")
        errors = [rmse(x, cli) for x in shots]
        print("     RMSE to the CLI image, screenshot by screenshot:", " ".join(f"{e:.2f}" for e in errors))
        check(len(set(mean(x) for x in shots)) > 1, f"successive screenshots change ({len(shots)} taken)")
        check(errors[-1] < 0.5, f"the last screenshot is the CLI's image (RMSE {errors[-1]:.3f})")
        check(errors[0] > errors[-1], "the screenshots converge toward it")
        # 2. Pause and resume (a new render with more samples).
        b.script("document.getElementById('spp').value = 100000")
        b.click("#restart")
        wait(lambda: s.status()["state"] == "rendering" and s.status()["done"] > 0, "the restart")
        b.click("#pause")
        wait(lambda: b.text("#state") == "paused", "the page to show paused")
        done = s.status()["done"]
        time.sleep(1.0)
        check(s.status()["done"] == done and s.status()["state"] == "paused", f"paused stays at {done} spp")
        check(b.text("#pause") == "resume", "the button offers resume")
        b.click("#pause")
        wait(lambda: s.status()["done"] > done, "samples after resume")
        check(s.status()["state"] == "rendering", "resume renders on from the film")
        s.stop()
        servers.remove(s)

        # 3. A click on the mirror sphere of scene W shows its reflection ray.
        s = Serve(scene, "--width", "160", "--height", "90", "-o", os.path.join(tmp, "w.png"), cwd=tmp)
        servers.append(s)
        b.get(s.url)
        wait(lambda: b.script("return document.getElementById('frame').dataset.frame || null"), "a frame")
        # Pixel 60,50 (the mirror sphere); offsets are from the canvas centre (80, 45).
        b.click_at("#frame", -20, 5)
        tree = wait(lambda: "ray" in b.text("#tree") and b.text("#tree"), "the ray tree")
        check('"mirror sphere"' in tree and "reflected ray" in tree, "the tree shows the mirror's reflected ray")
        check(b.text("#tree-pixel") == "of pixel 60,50", "of the clicked pixel " + b.text("#tree-pixel"))
        drawn = b.script("const c = document.getElementById('overlay').getContext('2d');"
                         "return Array.from(c.getImageData(0, 0, 160, 90).data).filter((v, i) => i % 4 == 3 && v > 0).length")
        check(drawn > 0, f"the rays are drawn over the image ({drawn} pixels)")
        b.call("POST", "/actions", {"actions": [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"},
               "actions": [{"type": "pointerMove", "duration": 0, "origin": {"element-6066-11e4-a52e-4f735466cecf": b.find("#frame")}, "x": 0, "y": 0}]}]})
        hover = wait(lambda: "linear RGB" in b.text("#hover") and b.text("#hover"), "the hover readout")
        check(hover.startswith("pixel 80,45: linear RGB ("), hover)

        # 4. An edited material re-renders (as parameters: the meshes kept).
        wait(lambda: s.status()["state"] == "complete", "the render")
        # The rays drawn over the image would be in its screenshots.
        b.script("document.getElementById('overlay').style.visibility = 'hidden'")
        before = canvas(b)
        gen = s.status()["generation"]
        text = open(scene).read()
        with open(scene, "w") as f:
            f.write(text.replace("kd = 0.8", "kd = 0.3", 1))
        wait(lambda: s.status()["generation"] > gen and s.status()["state"] == "complete", "the reload")
        check(s.status()["reload"] == "params", "the edit was applied as a parameter")
        time.sleep(0.5)
        after = canvas(b)
        edited = cli_png(scene, ["--width", "160", "--height", "90"], tmp, "edited.png")
        check(rmse(after, before) > 1 and rmse(after, edited) < 0.5,
              f"the page shows the edited scene (RMSE {rmse(after, edited):.3f} to its CLI image)")
        # 5. A broken scene shows its error, and the image stays.
        with open(scene, "w") as f:
            f.write(text.replace("radius = 1\n", "radius = -1\n", 1))
        err = wait(lambda: b.script("const e = document.getElementById('error'); return e.hidden ? null : e.textContent"),
                   "the error")
        check(re.search(r"whitted\.toml:\d+:\d+", err) is not None, "the error names file:line:col: " + err.splitlines()[0])
        check(rmse(canvas(b), after) < 0.5, "the last good image stays")
        with open(scene, "w") as f:
            f.write(text)
        wait(lambda: b.script("return document.getElementById('error').hidden"), "the error to clear")
        check(True, "a fixed scene clears the error")
        log = s.stop()
        servers.remove(s)
        check("wrote" in log, "Ctrl-C writes the image: " + log.strip().splitlines()[-1])
        if SHOTS:
            screenshots(b, scene, tmp, servers)
    finally:
        if b:
            b.quit()
        for s in servers:
            s.proc.kill()
        driver.terminate()
        driver.wait()
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len(failures)} failed" if failures else "all browser checks passed")
    return 1 if failures else 0


def screenshots(b, scene, tmp, servers):
    """The page at 640x360 for docs/serve.md: the inspector, then an error."""
    s = Serve(scene, "--width", "640", "--height", "360", "-o", os.path.join(tmp, "shot.png"), cwd=tmp)
    servers.append(s)
    b.get(s.url)
    wait(lambda: s.status()["state"] == "complete", "the render")
    time.sleep(0.5)
    b.click_at("#frame", 240 - 320, 200 - 180)  # pixel 240,200: the mirror sphere
    wait(lambda: "reflected ray" in b.text("#tree"), "the ray tree")
    time.sleep(0.3)
    with open(os.path.join(SHOTS, "inspector.png"), "wb") as f:
        f.write(b.page_png())
    text = open(scene).read()
    with open(scene, "w") as f:
        f.write(text.replace("radius = 1\n", "radius = -1\n", 1))
    wait(lambda: not b.script("return document.getElementById('error').hidden"), "the error")
    with open(os.path.join(SHOTS, "error.png"), "wb") as f:
        f.write(b.page_png())
    with open(scene, "w") as f:
        f.write(text)
    s.stop()
    servers.remove(s)
    print(f"     wrote {SHOTS}/inspector.png and {SHOTS}/error.png")


def _up(url):
    try:
        urllib.request.urlopen(url, timeout=2)
        return True
    except Exception:
        return False


if __name__ == "__main__":
    sys.exit(main())
