"""``python -m prism.farm ray SCENE -o OUT --parts N ...``: a farm render from
the command line, what ``prism farm ray`` runs (the same arguments). Exit
status 0 when the image is written, 1 with one message on stderr otherwise."""

import argparse
import math
import sys
from typing import List, Optional

from .. import TONEMAPS, PrismError
from . import BY, render


class _Usage(Exception):
    """A command line that cannot be run."""


class _Parser(argparse.ArgumentParser):
    # argparse exits with status 2 and its usage; the contract is 1 and one line.
    def error(self, message: str):
        raise _Usage(message)


def _count(least: int):
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
        if v < least:
            raise argparse.ArgumentTypeError(f"{v} is below {least}")
        return v

    return parse


def _stops(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not math.isfinite(v) or abs(v) > 64:
        raise argparse.ArgumentTypeError(
            f"'{text}' is not an exposure: expected a number of stops between -64 and 64, like 1.5"
        )
    return v


def parser() -> argparse.ArgumentParser:
    """The command line: ``ray`` and its arguments."""
    p = _Parser(prog="prism farm", description="Render one scene in parts on a farm, merged to one render's bits.")
    sub = p.add_subparsers(dest="engine", metavar="ENGINE", parser_class=_Parser)
    sub.required = True
    r = sub.add_parser("ray", help="the parts as Ray tasks (docs/farm.md)")
    r.add_argument("scene", metavar="SCENE", help="the scene file")
    r.add_argument("-o", "--output", metavar="OUT", required=True, help="the merged image (.png, .ppm, .exr, .pfm)")
    r.add_argument("--parts", metavar="N", type=_count(1), required=True, help="how many parts")
    r.add_argument("--address", metavar="A", default=None,
                   help="the Ray cluster: auto (the one running here), ray://HOST:PORT; default: start a local Ray")
    r.add_argument("--by", choices=BY, default="samples", help="split by sample ranges, bands of rows, or both")
    r.add_argument("--width", metavar="W", type=_count(1))
    r.add_argument("--height", metavar="H", type=_count(1))
    r.add_argument("--spp", metavar="N", type=_count(1))
    r.add_argument("--seed", metavar="S", type=_count(0))
    r.add_argument("--max-depth", metavar="D", type=_count(0))
    r.add_argument("--integrator", metavar="I")
    r.add_argument("--tonemap", metavar="MAP", choices=TONEMAPS, default="clamp")
    r.add_argument("--exposure", metavar="STOPS", type=_stops, default=0.0)
    r.add_argument("--max-retries", metavar="R", type=_count(0), default=3,
                   help="runs of a part after its worker is lost (default 3)")
    r.add_argument("--cpus-per-part", metavar="C", type=float, default=1,
                   help="CPUs Ray reserves for a part (a part renders on every core of its machine; default 1)")
    r.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    """Runs the command line ``argv``; the exit status."""
    try:
        a = parser().parse_args(argv)
    except _Usage as e:
        sys.stderr.write(f"error: {e}\n")
        return 1
    settings = {k: getattr(a, k) for k in ("width", "height", "spp", "seed", "max_depth", "integrator")}
    settings = {k: v for k, v in settings.items() if v is not None}
    try:
        render(
            a.scene, a.parts, address=a.address, by=a.by, output=a.output,
            progress=False if a.quiet else True, max_retries=a.max_retries, cpus_per_part=a.cpus_per_part,
            tonemap=a.tonemap, exposure=a.exposure, **settings,
        )
    except KeyboardInterrupt:
        sys.stderr.write("\nerror: interrupted: the parts still running were cancelled\n")
        return 1
    except (PrismError, ImportError, ValueError, TypeError, OSError) as e:
        # A scene error is already the CLI's `error: ...` with its file and line.
        text = str(e)
        sys.stderr.write(f"{text if text.startswith('error: ') else 'error: ' + text}\n")
        return 1
    except Exception as e:  # a Ray error (no cluster, lost connection): one line, no traceback
        sys.stderr.write(f"error: {type(e).__name__}: {str(e).strip().splitlines()[0] if str(e).strip() else e!r}\n")
        return 1
    if not a.quiet:
        sys.stderr.write(f"wrote {a.output}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
