"""The Ray side of ``prism.farm.render``: each part a Ray task (re-run by Ray
when its worker dies), a small actor that hears of the parts' starts and
passes, and the driver's loop that gathers the films as they finish.

Imported only once Ray is: ``prism.farm`` itself works without it."""

import os
import socket
import tempfile
from typing import Any, Callable, Dict, List, Optional, Set

import ray

from .. import RenderError, load, merge_files
from . import _bundle
from ._split import Part

# How often the driver looks at the parts' progress while it waits (seconds).
POLL = 0.5


class Reporter:
    """What the parts tell the driver: each start (so a part started twice
    was re-run after its worker was lost) and each pass's samples done."""

    def __init__(self) -> None:
        self.starts: Dict[int, List[Dict[str, Any]]] = {}
        self.done: Dict[int, int] = {}

    def started(self, part: int, pid: int, host: str) -> None:
        self.starts.setdefault(part, []).append({"pid": pid, "host": host})
        self.done[part] = 0

    def passed(self, part: int, done: int) -> None:
        self.done[part] = done

    def snapshot(self):
        return self.starts, self.done


def render_part(bundle: _bundle.Bundle, part: Part, settings: Dict[str, Any], reporter) -> bytes:
    """One part: the bundle unpacked into a temporary folder, the scene loaded
    from there with ``settings``, the part's samples and pixels rendered; the
    film's bytes (``Film.to_bytes``) back to the driver."""
    if reporter is not None:
        # Waited for: a start the driver has heard of before the render
        # begins, so a worker lost during the render always shows as a retry.
        ray.get(reporter.started.remote(part.index, os.getpid(), socket.gethostname()))

    def passed(done: int, total: int) -> None:
        if reporter is not None:
            reporter.passed.remote(part.index, done)

    with tempfile.TemporaryDirectory(prefix="prism-farm-") as folder:
        scene = load(_bundle.unpack(bundle, folder), **settings)
        film = scene.render_film(samples=part.samples, crop=part.crop, progress=passed)
    return film.to_bytes()


def run(
    bundle: _bundle.Bundle,
    parts: List[Part],
    settings: Dict[str, Any],
    max_retries: int,
    on_progress: Optional[Callable[[Dict[int, List[Dict[str, Any]]], Dict[int, int], Set[int]], None]],
    cpus_per_part: float = 1,
) -> Any:
    """Runs every part on the Ray cluster ``ray.init`` joined and merges their
    films into the image. Each film goes to a temporary folder as it arrives
    and the merge reads them a band of rows at a time (``prism.merge_files``),
    so the driver holds about two films, however many parts.
    ``on_progress(starts, done, finished)`` hears of the parts' starts,
    samples done and which have finished, about every ``POLL`` seconds.
    Each part reserves ``cpus_per_part`` of Ray's CPUs.
    Pending parts are cancelled if this stops early (an error, Ctrl-C)."""
    reporter = ray.remote(num_cpus=0)(Reporter).remote() if on_progress is not None else None
    if reporter is not None:
        # Up before any part starts: calls to an actor not yet running wait
        # in the caller, and a worker killed then would take its start along.
        ray.get(reporter.snapshot.remote())
    task = ray.remote(max_retries=max_retries, num_cpus=cpus_per_part)(render_part)
    shared = ray.put(bundle)
    pending = {task.remote(shared, p, settings, reporter): p for p in parts}
    files = []
    finished = set()
    with tempfile.TemporaryDirectory(prefix="prism-farm-films-") as folder:
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=len(pending), timeout=POLL)
                for ref in ready:
                    part = pending.pop(ref)
                    try:
                        data = ray.get(ref)
                    except ray.exceptions.RayError as e:
                        raise PartError(part, e) from None
                    path = os.path.join(folder, f"part-{part.index}.ckpt")
                    with open(path, "wb") as f:
                        f.write(data)
                    del data
                    files.append(path)
                    finished.add(part.index)
                if on_progress is not None:
                    starts, done = ray.get(reporter.snapshot.remote())
                    on_progress(starts, done, finished)
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)
            if reporter is not None:
                ray.kill(reporter)
        return merge_files(files)


class PartError(RenderError):
    """A part that failed for good (its retries spent, or an error in it)."""

    def __init__(self, part: Part, cause: Exception) -> None:
        self.part = part
        # A task's error carries the worker's traceback; its last line says what went wrong.
        cause_of = getattr(cause, "cause", None)
        why = str(cause_of) if cause_of is not None else str(cause).strip().splitlines()[-1]
        super().__init__(f"part {part.index} ({part.describe()}) failed: {why}")
