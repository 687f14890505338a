"""The progress bar of ``render(progress=True)``: tqdm's when installed, else a text bar on stderr."""

import sys


class _TextBar:
    """A one-line text bar: ``rendering [=====>    ] 12/32 spp``."""

    def __init__(self, width=40):
        self.width = width
        self.shown = False

    def __call__(self, done, total):
        filled = self.width * done // max(total, 1)
        bar = "=" * filled + (">" if filled < self.width else "") + " " * (self.width - filled - 1)
        sys.stderr.write(f"\rrendering [{bar[: self.width]}] {done}/{total} spp")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


class _TqdmBar:
    """tqdm's bar, in samples per pixel."""

    def __init__(self, tqdm):
        self.tqdm = tqdm
        self.bar = None

    def __call__(self, done, total):
        if self.bar is None:
            self.bar = self.tqdm(total=total, unit="spp", desc="rendering")
        self.bar.update(done - self.bar.n)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def bar():
    """A progress callback ``(done, total)`` with a ``close()``."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _TextBar()
    return _TqdmBar(tqdm)
