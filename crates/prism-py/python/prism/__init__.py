"""Prism, the ray tracer, as a Python package.

Scenes load through the same library as the ``prism`` command (every format
it reads), render on its render session with the GIL released, and come back
as NumPy arrays of linear radiance; images and films go to the same files,
bit for bit, as ``prism render`` writes. See docs/python.md.

    import prism
    scene = prism.load("scenes/cornell.toml", spp=16)
    image = scene.render(width=64, height=64)      # float32 (64, 64, 3)
    prism.write(image, "cornell.exr")
"""

from ._prism import (
    INTEGRATORS,
    TONEMAPS,
    CheckpointError,
    Film,
    ImageError,
    MergeError,
    PrismError,
    RenderError,
    Scene,
    SceneError,
    SceneParams,
    __version__,
    compare,
    load,
    loads,
    merge_files,
    read,
    write,
)
from ._prism import png_bytes as _png_bytes
from ._mesh import Mesh
from ._toml import to_toml

import os as _os
from typing import Any as _Any, Optional as _Optional, Union as _Union

__all__ = [
    "INTEGRATORS",
    "TONEMAPS",
    "CheckpointError",
    "Film",
    "ImageError",
    "MergeError",
    "Mesh",
    "Preview",
    "PrismError",
    "RenderError",
    "Scene",
    "SceneError",
    "SceneParams",
    "compare",
    "explain",
    "load",
    "load_dict",
    "loads",
    "merge_files",
    "notebook_preview",
    "read",
    "show",
    "to_toml",
    "write",
]


def load_dict(
    scene: "dict[str, _Any]",
    *,
    name: str = "<dict>",
    base_dir: "_Optional[_Union[str, _os.PathLike[str]]]" = None,
    **overrides: _Any,
) -> Scene:
    """Builds a scene from plain Python values in the TOML scene schema.

    ``scene`` is a dict as a Prism TOML file reads: ``{"render": {...},
    "camera": {...}, "materials": {"red": {...}}, "objects": [{...}],
    "lights": [{...}]}`` (docs/scene-format.md); NumPy scalars and arrays
    are taken as their values. The dict is written as TOML text
    (``prism.to_toml``) and loaded as a scene file named ``name``, so it is
    checked as a file is and an error names its line and column in that text
    (shown in the message). Paths in it (meshes, textures) are relative to
    ``base_dir`` (the current folder by default). Other keyword arguments
    are ``load``'s overrides.
    """
    return loads(to_toml(scene), name=name, base_dir=base_dir, **overrides)


class Preview:
    """An image that shows itself in a notebook (``_repr_png_``): 8-bit sRGB
    after ``exposure`` (stops) and ``tonemap``, as ``prism.write`` writes a PNG."""

    def __init__(self, image: _Any, tonemap: str = "clamp", exposure: float = 0.0) -> None:
        self.image = image
        self.tonemap = tonemap
        self.exposure = exposure

    def png(self) -> bytes:
        """The PNG file's bytes."""
        return _png_bytes(self.image, tonemap=self.tonemap, exposure=self.exposure)

    def _repr_png_(self) -> bytes:
        return self.png()

    def __repr__(self) -> str:
        h, w = self.image.shape[:2]
        return f"<prism.Preview {w}x{h}, tonemap {self.tonemap!r}, exposure {self.exposure}>"


class notebook_preview:
    """A ``preview=`` callback for ``Scene.render`` that shows the image in the
    notebook cell and redraws it in place after every pass (IPython's
    ``display`` with a ``display_id``)::

        image = scene.render(spp=256, preview=prism.notebook_preview(tonemap="filmic"))

    Each redraw is one PNG of the image so far; passes come about twice a second."""

    def __init__(self, tonemap: str = "clamp", exposure: float = 0.0) -> None:
        from IPython.display import display  # the notebook's own; ImportError outside IPython

        self._display = display
        self._handle = None
        self.tonemap = tonemap
        self.exposure = exposure
        self.frames = 0

    def __call__(self, image: _Any) -> None:
        frame = Preview(image, tonemap=self.tonemap, exposure=self.exposure)
        if self._handle is None:
            self._handle = self._display(frame, display_id=True)
        else:
            self._handle.update(frame)
        self.frames += 1


def explain(scene: Scene, pixel: "tuple[int, int]", *, sample: _Optional[int] = None) -> dict:
    """The ray tree of one pixel of ``scene``, as ``prism explain`` shows it:
    ``scene.explain(x, y, sample=sample)`` (its docstring says what the dict holds)."""
    x, y = pixel
    return scene.explain(x, y, sample=sample)


def show(image: _Any, tonemap: str = "clamp", exposure: float = 0.0) -> Preview:
    """The image (an array, or a ``Film``) as a ``Preview``: the last
    expression of a notebook cell shows it."""
    if isinstance(image, Film):
        image = image.image()
    return Preview(image, tonemap=tonemap, exposure=exposure)
