"""How a render is split into farm parts: sample ranges, bands of rows, or both.

Any split merges to the same bits (the film's block sums do not depend on how
samples and pixels are divided), so the choice is only about cost: a sample
range repeats the scene's load and BVH build for the whole image, a band
renders fewer pixels but its rows may cost unevenly (docs/farm.md)."""

from typing import List, NamedTuple, Optional, Tuple

BY = ("samples", "tiles", "both")


class Part(NamedTuple):
    """One part of a render: its sample indices and its pixels
    (x0, y0, x1, y1, ends exclusive; None for the whole image)."""

    index: int
    samples: range
    crop: Optional[Tuple[int, int, int, int]]

    def describe(self) -> str:
        """``samples 0..8, rows 0..64``, for messages."""
        s = f"samples {self.samples.start}..{self.samples.stop}"
        if self.crop is None:
            return s
        return f"{s}, rows {self.crop[1]}..{self.crop[3]}"

    def pixels(self, width: int, height: int) -> int:
        """How many pixels the part renders."""
        if self.crop is None:
            return width * height
        x0, y0, x1, y1 = self.crop
        return (x1 - x0) * (y1 - y0)


def _cuts(total: int, n: int) -> List[range]:
    """``n`` contiguous, nearly equal, non-empty ranges covering ``0..total``."""
    return [range(total * i // n, total * (i + 1) // n) for i in range(n)]


def _grid(parts: int, height: int, spp: int) -> Tuple[int, int]:
    """(bands, ranges) with bands * ranges == parts for ``by="both"``: the
    squarest factorisation that fits the image's rows and the spp."""
    best = None
    for ranges in range(1, parts + 1):
        bands, rest = divmod(parts, ranges)
        if rest or ranges > spp or bands > height:
            continue
        score = abs(bands - ranges)
        if best is None or score < best[0]:
            best = (score, bands, ranges)
    if best is None:
        raise ValueError(
            f"cannot split a {height}-row render of {spp} spp into {parts} parts by both: "
            "no bands x sample ranges fit (use fewer parts)"
        )
    return best[1], best[2]


def split(width: int, height: int, spp: int, parts: int, by: str = "samples") -> List[Part]:
    """The parts of a ``width`` x ``height`` render of ``spp`` samples per
    pixel: ``parts`` sample ranges (``by="samples"``), ``parts`` bands of rows
    (``"tiles"``), or bands x ranges making ``parts`` in all (``"both"``).
    Every part is non-empty; a split that cannot be made raises ValueError."""
    if isinstance(parts, bool) or not isinstance(parts, int) or parts < 1:
        raise ValueError(f"`parts` must be a whole number of at least 1, got {parts!r}")
    if by not in BY:
        raise ValueError(f"`by` must be one of {', '.join(BY)}, got {by!r}")
    if by == "samples":
        if parts > spp:
            raise ValueError(f"cannot split {spp} spp into {parts} sample ranges: use at most {spp} parts")
        bands, ranges = 1, parts
    elif by == "tiles":
        if parts > height:
            raise ValueError(f"cannot split {height} rows into {parts} bands: use at most {height} parts")
        bands, ranges = parts, 1
    else:
        bands, ranges = _grid(parts, height, spp)
    out = []
    for rows in _cuts(height, bands):
        crop = None if bands == 1 else (0, rows.start, width, rows.stop)
        for samples in _cuts(spp, ranges):
            out.append(Part(len(out), samples, crop))
    return out
