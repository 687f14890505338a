"""The scene's files, carried with a farm job so that workers need no shared
file system: every file the loaded scene read (``Scene.files``), by its path
relative to a common ancestor folder, so that paths that leave the scene's
folder (``../shared/mesh.ply``) keep their layout. A part loads the scene
from the unpacked copy; the files' digests are named relative to the scene's
folder, so the parts' films are of the same scene as the original's."""

import os
import pathlib
from typing import Dict, NamedTuple, Tuple

from .. import Scene


class Bundle(NamedTuple):
    """The files of one scene: ``files`` maps a relative POSIX path to the
    file's bytes, ``scene`` is the scene file's path among them, and
    ``absolute`` names the files the scene reads by an absolute path (not
    carried: a worker must see them where they are)."""

    scene: str
    files: Dict[str, bytes]
    absolute: Tuple[str, ...]

    @property
    def size(self) -> int:
        """The bytes carried."""
        return sum(len(b) for b in self.files.values())


def make(scene_path: "os.PathLike[str] | str", scene: Scene) -> Bundle:
    """The bundle of ``scene``, loaded from ``scene_path``."""
    folder = os.path.abspath(os.path.dirname(os.fspath(scene_path)))
    absolute = []
    found = []  # (the path the loader opened, where it lies once `..` is resolved)
    for name in scene.files:
        if os.path.isabs(name):
            absolute.append(name)
            continue
        opened = os.path.join(folder, name)
        found.append((opened, os.path.normpath(opened)))
    if not found:
        raise ValueError(f"scene '{scene_path}' names no files it read: it cannot be bundled")
    root = os.path.commonpath([os.path.dirname(lexical) for _, lexical in found] + [folder])
    files = {}
    for opened, lexical in found:
        rel = pathlib.PurePath(os.path.relpath(lexical, root)).as_posix()
        # Read from the path the loader opened, so a symlinked folder gives the same bytes.
        with open(opened, "rb") as f:
            files[rel] = f.read()
    first = pathlib.PurePath(os.path.relpath(found[0][1], root)).as_posix()
    return Bundle(first, files, tuple(absolute))


def _safe(rel: str) -> pathlib.PurePosixPath:
    """A bundle path that stays inside the folder it is unpacked into."""
    p = pathlib.PurePosixPath(rel)
    if p.is_absolute() or not p.parts or any(part in ("..", "") for part in p.parts):
        raise ValueError(f"bundle path {rel!r} is not a relative path inside the bundle")
    return p


def unpack(bundle: Bundle, folder: "os.PathLike[str] | str") -> pathlib.Path:
    """Writes the bundle's files under ``folder`` and returns the scene file's path there."""
    base = pathlib.Path(folder)
    for rel, data in bundle.files.items():
        dest = base.joinpath(*_safe(rel).parts)
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_bytes(data)
    return base.joinpath(*_safe(bundle.scene).parts)
