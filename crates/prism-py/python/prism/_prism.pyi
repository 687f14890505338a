"""Type stubs of the native module ``prism._prism`` (re-exported by ``prism``)."""

import os
from typing import Callable, Iterator, List, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]
_Image = npt.NDArray[np.float32]
_Progress = Union[bool, None, Callable[[int, int], object]]
_Samples = Union[range, Tuple[int, int]]
_Crop = Tuple[int, int, int, int]

__version__: str
INTEGRATORS: List[str]
TONEMAPS: List[str]

class PrismError(Exception): ...

class SceneError(PrismError):
    file: str
    line: Optional[int]
    column: Optional[int]
    hint: Optional[str]

class RenderError(PrismError): ...
class ImageError(PrismError): ...
class CheckpointError(PrismError): ...
class MergeError(PrismError): ...

class Metrics(TypedDict):
    rmse: float
    relmse: float
    relmse_pbrt: float
    mae: float
    mean_reference: List[float]
    mean_test: List[float]
    flip: float
    hdr_flip: Optional[float]

_ParamValue = Union[float, Tuple[float, float, float], Tuple[Tuple[float, float, float, float], ...]]

class SceneParams:
    """A scene's editable parameters by name; set values apply at the next render."""

    def keys(self) -> List[str]: ...
    def items(self) -> List[Tuple[str, _ParamValue]]: ...
    def kind(self, name: str) -> str: ...
    @property
    def pending(self) -> bool: ...
    def update(self) -> None: ...
    def __getitem__(self, name: str) -> _ParamValue: ...
    def __setitem__(self, name: str, value: object) -> None: ...
    def __contains__(self, name: object) -> bool: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[str]: ...

class Scene:
    """A loaded scene, built once, rendered many times."""

    @property
    def params(self) -> SceneParams: ...
    def explain(self, x: int, y: int, *, sample: Optional[int] = None) -> dict: ...

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def spp(self) -> int: ...
    @property
    def settings(self) -> dict[str, str]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def files(self) -> List[str]: ...
    @property
    def summary(self) -> str: ...
    def render(
        self,
        *,
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        integrator: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        max_depth: Optional[int] = None,
        crop: Optional[_Crop] = None,
        samples: Optional[_Samples] = None,
        progress: _Progress = None,
        preview: Optional[Callable[[_Image], object]] = None,
    ) -> _Image: ...
    def render_film(
        self,
        *,
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        integrator: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        max_depth: Optional[int] = None,
        crop: Optional[_Crop] = None,
        samples: Optional[_Samples] = None,
        progress: _Progress = None,
        preview: Optional[Callable[[_Image], object]] = None,
    ) -> "Film": ...

class Film:
    """The exact sums of a render or a part of one (the checkpoint format)."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def crop(self) -> _Crop: ...
    @property
    def samples(self) -> range: ...
    @property
    def spp(self) -> int: ...
    @property
    def complete(self) -> bool: ...
    @property
    def nonfinite(self) -> int: ...
    def image(self) -> _Image: ...
    def save(self, path: _Path) -> None: ...
    @staticmethod
    def load(path: _Path) -> "Film": ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> "Film": ...
    @staticmethod
    def merge(films: List["Film"]) -> "Film": ...

def load(
    path: _Path,
    *,
    width: int = ...,
    height: int = ...,
    spp: int = ...,
    max_depth: int = ...,
    integrator: str = ...,
    seed: int = ...,
    format: str = ...,
    defines: dict[str, object] = ...,
    lenient: bool = ...,
    strict: bool = ...,
    camera: str = ...,
) -> Scene: ...
def loads(
    text: str,
    *,
    name: str = "<string>",
    base_dir: Optional[_Path] = None,
    width: int = ...,
    height: int = ...,
    spp: int = ...,
    max_depth: int = ...,
    integrator: str = ...,
    seed: int = ...,
    format: str = ...,
    defines: dict[str, object] = ...,
    lenient: bool = ...,
    strict: bool = ...,
) -> Scene: ...
def write(image: npt.NDArray[np.floating], path: _Path, *, tonemap: str = "clamp", exposure: float = 0.0) -> None: ...
def read(path: _Path) -> _Image: ...
def merge_files(paths: Sequence[_Path]) -> _Image: ...
def compare(
    reference: Union[npt.NDArray[np.floating], _Path],
    test: Union[npt.NDArray[np.floating], _Path],
    *,
    hdr: bool = False,
) -> Metrics: ...
def png_bytes(image: npt.NDArray[np.floating], *, tonemap: str = "clamp", exposure: float = 0.0) -> bytes: ...
