"""A W3C WebDriver client over HTTP (the standard library only) and a PNG
reader for its screenshots: what the browser tests of `prism serve` need."""

import base64
import json
import struct
import urllib.request
import zlib

ELEMENT = "element-6066-11e4-a52e-4f735466cecf"


class WebDriverError(Exception):
    pass


class Session:
    """One browser session of a WebDriver server (chromedriver) at `url`."""

    def __init__(self, url, args):
        self.url = url
        caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {"args": args}}}}
        self.id = self._call("POST", "/session", caps)["sessionId"]

    def _call(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.url + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=120) as r:
                value = json.loads(r.read())["value"]
        except urllib.error.HTTPError as e:
            raise WebDriverError(f"{method} {path}: {e.read().decode(errors='replace')}") from None
        return value

    def call(self, method, path, body=None):
        return self._call(method, f"/session/{self.id}{path}", body)

    def get(self, url):
        self.call("POST", "/url", {"url": url})

    def script(self, source, *args):
        return self.call("POST", "/execute/sync", {"script": source, "args": list(args)})

    def find(self, css):
        return self.call("POST", "/element", {"using": "css selector", "value": css})[ELEMENT]

    def text(self, css):
        return self.call("GET", f"/element/{self.find(css)}/text")

    def click(self, css):
        self.call("POST", f"/element/{self.find(css)}/click", {})

    def click_at(self, css, dx, dy):
        """A real pointer click `dx`, `dy` pixels from the element's centre."""
        origin = {ELEMENT: self.find(css)}
        actions = [{"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": [
            {"type": "pointerMove", "duration": 0, "origin": origin, "x": dx, "y": dy},
            {"type": "pointerDown", "button": 0}, {"type": "pointerUp", "button": 0}]}]
        self.call("POST", "/actions", {"actions": actions})

    def element_png(self, css):
        return base64.b64decode(self.call("GET", f"/element/{self.find(css)}/screenshot"))

    def page_png(self):
        return base64.b64decode(self.call("GET", "/screenshot"))

    def quit(self):
        try:
            self._call("DELETE", f"/session/{self.id}")
        except Exception:
            pass


def read_png(data):
    """(width, height, rows of RGB triples) of an 8-bit RGB or RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour in (2, 6) and interlace == 0, "an 8-bit RGB(A) PNG"
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw, stride, prev, rows, at = zlib.decompress(idat), width * bpp, None, [], 0
    for _ in range(height):
        f, line = raw[at], bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        up = prev or bytearray(stride)
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = up[i], (up[i - bpp] if i >= bpp else 0)
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        prev = line
    return width, height, rows


def rmse(a, b):
    """Root mean square difference of two equally sized images, 8-bit units."""
    (wa, ha, ra), (wb, hb, rb) = a, b
    assert (wa, ha) == (wb, hb), f"{wa}x{ha} against {wb}x{hb}"
    total = sum((p - q) ** 2 for row_a, row_b in zip(ra, rb) for pa, pb in zip(row_a, row_b) for p, q in zip(pa, pb))
    return (total / (wa * ha * 3)) ** 0.5


def mean(img):
    w, h, rows = img
    return sum(sum(p) for row in rows for p in row) / (w * h * 3)
