"""Shared fixtures: the repository's paths and the `prism` CLI to compare with."""

import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
SCENES = REPO / "scenes"
SHARED = REPO.parent / "shared"

PBRT_SCENE = """LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective" "float fov" 45
Film "rgb" "integer xresolution" 24 "integer yresolution" 16 "string filename" "x.exr"
Sampler "independent" "integer pixelsamples" 2
Integrator "path" "integer maxdepth" 3
WorldBegin
LightSource "point" "rgb I" [4 4 4] "point3 from" [0 0 -5]
Shape "sphere" "float radius" 1
"""

MITSUBA_SCENE = """<scene version="3.0.0">
<default name="spp" value="2"/>
<sensor type="perspective">
<float name="fov" value="45"/>
<transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
<film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/><rfilter type="box"/></film>
<sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
</sensor>
<emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
<shape type="sphere"><bsdf type="diffuse"/></shape>
</scene>
"""


def _cli():
    """The `prism` binary: $PRISM_CLI, else the workspace's build (built if absent)."""
    if os.environ.get("PRISM_CLI"):
        return pathlib.Path(os.environ["PRISM_CLI"])
    for profile in ("release", "debug"):
        p = REPO / "target" / profile / "prism"
        if p.is_file():
            return p
    subprocess.run(["cargo", "build", "-p", "prism-cli", "--locked"], cwd=REPO, check=True)
    return REPO / "target" / "debug" / "prism"


@pytest.fixture(scope="session")
def cli():
    """Runs `prism ARGS...` and fails the test with its stderr if it fails."""
    exe = _cli()

    def run(*args, cwd=None):
        r = subprocess.run([str(exe), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        assert r.returncode == 0, f"prism {' '.join(map(str, args))} failed:\n{r.stderr}"
        return r

    return run


@pytest.fixture
def pbrt_file(tmp_path):
    p = tmp_path / "s.pbrt"
    p.write_text(PBRT_SCENE)
    return p


@pytest.fixture
def mitsuba_file(tmp_path):
    p = tmp_path / "s.xml"
    p.write_text(MITSUBA_SCENE)
    return p


def have_shared():
    return (SHARED / "bench" / "mitsuba" / "cornell.xml").is_file()


def file_bytes(p):
    return pathlib.Path(p).read_bytes()


def copy_scene(name, dest):
    """A scene of scenes/ copied into `dest` (with what it reads beside it)."""
    shutil.copy(SCENES / name, dest / name)
    return dest / name
