"""Render farms: one render split into parts that run on many machines and
merge into the image of one render, bit for bit (docs/farm.md).

``prism.farm.render`` runs the parts as Ray tasks; ``python -m prism.farm
ray`` (what ``prism farm ray`` runs) does the same from the command line.
Ray is imported only when a render runs: splitting and bundling work
without it."""

import os
import sys
from typing import Any, Callable, NamedTuple, Optional, Union

from .. import TONEMAPS, ImageError, load, write
from . import _bundle
from ._bundle import Bundle
from ._split import BY, Part, split

__all__ = ["BY", "Bundle", "Part", "Status", "bundle", "render", "split"]

# The image formats `prism render` writes, by extension.
FORMATS = (".png", ".ppm", ".exr", ".pfm")


class Status(NamedTuple):
    """A farm render's progress, as ``render``'s ``progress`` callable hears it.

    ``samples_done`` and ``samples_total`` count pixel samples over all
    parts; ``attempts`` maps a part that was started more than once (its
    worker lost, Ray ran it again) to how many times it has started, and
    ``lost`` to the workers of its earlier attempts (``pid N on HOST``)."""

    parts_done: int
    parts: int
    samples_done: int
    samples_total: int
    attempts: "dict[int, int]"
    lost: "dict[int, list[str]]"

    @property
    def retries(self) -> int:
        """How many times parts were started again."""
        return sum(n - 1 for n in self.attempts.values())


def bundle(scene_path: "Union[str, os.PathLike[str]]", **settings: Any) -> Bundle:
    """The files ``scene_path`` reads, loaded with ``settings`` (``prism.load``'s
    overrides), as the bundle a farm carries to its workers. A bad scene
    raises ``SceneError``."""
    return _bundle.make(scene_path, load(scene_path, **settings))


def _import_ray(local: bool):
    if local and "ray" not in sys.modules:
        # A local Ray started here serves this machine only: with this
        # setting Ray takes the loopback address as the node's, so its
        # servers listen on 127.0.0.1 and not on every interface.
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
    try:
        import ray
    except ImportError:
        raise ImportError("prism.farm.render needs Ray: pip install ray") from None
    return ray


def _check_output(output: "Union[str, os.PathLike[str]]") -> None:
    """Refuses an output `prism render` would refuse, before any part runs."""
    path = os.fspath(output)
    if os.path.splitext(path)[1].lower() not in FORMATS:
        raise ImageError(f"cannot write '{path}': the extension must be one of {', '.join(FORMATS)}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ImageError(f"cannot write '{path}': folder '{folder}' does not exist")


class _Bar:
    """``progress=True``: one line on stderr, parts and samples, and a line
    for each part started again."""

    def __init__(self) -> None:
        self.shown = False
        self.told = {}

    def __call__(self, s: Status) -> None:
        for part, n in sorted(s.attempts.items()):
            if self.told.get(part, 1) < n:
                self.told[part] = n
                lost = s.lost[part][-1]
                sys.stderr.write(f"\rpart {part} started again (attempt {n}): its worker ({lost}) was lost\n")
        pct = 100 * s.samples_done // max(s.samples_total, 1)
        retried = f", {s.retries} retried" if s.retries else ""
        sys.stderr.write(f"\rfarm: {s.parts_done}/{s.parts} parts done, {pct}% of samples{retried}")
        sys.stderr.flush()
        self.shown = True

    def close(self) -> None:
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


def render(
    scene_path: "Union[str, os.PathLike[str]]",
    parts: int,
    *,
    address: Optional[str] = None,
    by: str = "samples",
    output: "Optional[Union[str, os.PathLike[str]]]" = None,
    progress: "Union[bool, None, Callable[[Status], object]]" = True,
    max_retries: int = 3,
    cpus_per_part: float = 1,
    tonemap: str = "clamp",
    exposure: float = 0.0,
    **settings: Any,
):
    """Renders ``scene_path`` in ``parts`` parts as Ray tasks and returns the
    image: a float32 array (height, width, 3), bit for bit the one
    ``prism.load(scene_path, **settings).render()`` returns.

    ``settings`` are ``prism.load``'s overrides (``width``, ``height``,
    ``spp``, ``seed``, ``max_depth``, ``integrator``, ...). ``by`` splits by
    sample ranges (``"samples"``), bands of rows (``"tiles"``) or both
    (``prism.farm.split``). ``address``: None starts a local Ray
    (``ray.init()``, on loopback), ``"auto"`` joins the cluster running on
    this machine, ``"ray://host:port"`` a remote one through Ray Client
    (``pip install "ray[client]"``); a Ray already initialised in this
    process is used as it is. The scene's files go with the job
    (``prism.farm.bundle``): workers need no shared file system. A part whose worker dies is run again, up to
    ``max_retries`` times. ``cpus_per_part`` is the CPUs Ray reserves for
    a part (its ``num_cpus``): a part renders on every core of its machine
    whatever Ray reserves, so the node's core count runs one part per
    machine at a time, and 1 (the default) as many as it has cores.
    ``output`` writes the image as ``prism render
    -o`` does (``tonemap``, ``exposure`` for 8-bit files); the same bytes.
    ``progress`` is True (a line on stderr), False/None, or a callable
    ``progress(status)`` of a ``prism.farm.Status``, called about twice a
    second.

    A bad scene raises ``SceneError`` and a bad split ``ValueError`` before
    any part runs; without Ray, ``ImportError``; a part that fails for good,
    ``RenderError`` naming it.
    """
    scene = load(scene_path, **settings)
    width, height, spp = scene.width, scene.height, scene.spp
    plan = split(width, height, spp, parts, by)
    if isinstance(max_retries, bool) or not isinstance(max_retries, int) or max_retries < 0:
        raise ValueError(f"`max_retries` must be a whole number of at least 0, got {max_retries!r}")
    if isinstance(cpus_per_part, bool) or not isinstance(cpus_per_part, (int, float)) or not cpus_per_part > 0:
        raise ValueError(f"`cpus_per_part` must be a number above 0, got {cpus_per_part!r}")
    if output is not None:
        _check_output(output)
    if tonemap not in TONEMAPS:
        raise ValueError(f"`tonemap` must be one of {', '.join(TONEMAPS)}, got {tonemap!r}")
    if progress is not None and not isinstance(progress, bool) and not callable(progress):
        raise TypeError("`progress` must be True, False, None or a callable progress(status)")
    carried = _bundle.make(scene_path, scene)
    del scene  # the driver needs its size and files only

    ray = _import_ray(local=address is None)
    started = not ray.is_initialized()
    if started:
        # Ray's own INFO lines (the cluster joined, the workers' logs) stay
        # out of the command's stderr; a local Ray needs no dashboard.
        quiet = {"log_to_driver": False, "logging_level": "warning"}
        if address is None:
            quiet["include_dashboard"] = False
        ray.init(address=address, **quiet)
    from . import _ray

    bar = _Bar() if progress is True else None
    report = bar if bar is not None else (progress or None)
    pixels = {p.index: p.pixels(width, height) for p in plan}
    total = sum(pixels[p.index] * len(p.samples) for p in plan)

    def on_progress(starts, done, finished):
        # A finished part counts whole: its last pass's report may still be on its way.
        samples = sum(pixels[p.index] * (len(p.samples) if p.index in finished else done.get(p.index, 0))
                      for p in plan)
        again = {i: s for i, s in starts.items() if len(s) > 1}
        attempts = {i: len(s) for i, s in again.items()}
        lost = {i: [f"pid {w['pid']} on {w['host']}" for w in s[:-1]] for i, s in again.items()}
        report(Status(len(finished), len(plan), samples, total, attempts, lost))

    try:
        image = _ray.run(carried, plan, settings, max_retries, on_progress if report else None, cpus_per_part)
    finally:
        if bar is not None:
            bar.close()
        if started:
            ray.shutdown()
    if output is not None:
        write(image, output, tonemap=tonemap, exposure=exposure)
    return image
