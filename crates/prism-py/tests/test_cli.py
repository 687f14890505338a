"""The same bits as the CLI: `scene.render` + `prism.write` against `prism render`'s
EXR, and films against its checkpoints, both ways."""

import numpy as np
import pytest

import prism
from conftest import SCENES, SHARED, file_bytes, have_shared

# (scene, render flags): small sizes, few samples; W, C and the path-traced materials.
CASES = [
    (SCENES / "whitted.toml", {"width": 48, "height": 32}),
    (SCENES / "cornell.toml", {"width": 32, "height": 32, "spp": 4}),
    (SCENES / "meshes.toml", {"width": 40, "height": 24, "spp": 2}),
    (SCENES / "materials.toml", {"width": 32, "height": 20, "spp": 2, "seed": 9}),
    (SCENES / "whitted.toml", {"width": 30, "height": 20, "integrator": "path", "spp": 3, "max_depth": 4}),
]
MITSUBA = SHARED / "bench" / "mitsuba" / "cornell.xml"


def flags(kw):
    out = []
    for k, v in kw.items():
        out += ["--" + k.replace("_", "-"), str(v)]
    return out


def check_identical(cli, tmp_path, scene, kw, *, at_load):
    cli("render", scene, *flags(kw), "-o", tmp_path / "cli.exr", "--quiet")
    img = prism.load(scene, **kw).render() if at_load else prism.load(scene).render(**kw)
    assert img.dtype == np.float32 and img.shape == (kw["height"], kw["width"], 3)
    prism.write(img, tmp_path / "py.exr")
    assert file_bytes(tmp_path / "py.exr") == file_bytes(tmp_path / "cli.exr")
    assert np.array_equal(prism.read(tmp_path / "cli.exr"), img)


@pytest.mark.parametrize("scene,kw", CASES, ids=lambda c: c.name if hasattr(c, "name") else "")
def test_render_is_the_clis_exr_bit_for_bit(cli, tmp_path, scene, kw):
    check_identical(cli, tmp_path, scene, kw, at_load=True)
    # The same settings given to render() on a scene loaded as the file says.
    check_identical(cli, tmp_path, scene, kw, at_load=False)


@pytest.mark.skipif(not have_shared(), reason="needs ../shared/bench (the benchmark scenes)")
def test_mitsuba_cornell_box_is_the_clis_bit_for_bit(cli, tmp_path):
    check_identical(cli, tmp_path, MITSUBA, {"width": 24, "height": 24, "spp": 2}, at_load=False)


def test_crops_and_sample_ranges_are_the_clis(cli, tmp_path):
    scene = SCENES / "cornell.toml"
    cli("render", scene, "--width", 24, "--height", 24, "--spp", 4, "--samples", "1..3",
        "--crop", "2,3,20,17", "-o", tmp_path / "cli.exr", "--quiet")
    img = prism.load(scene, spp=4).render(width=24, height=24, samples=range(1, 3), crop=(2, 3, 20, 17))
    prism.write(img, tmp_path / "py.exr")
    assert file_bytes(tmp_path / "py.exr") == file_bytes(tmp_path / "cli.exr")
    assert not img[:3].any() and not img[:, 20:].any()


def test_a_films_checkpoint_is_the_clis_part_checkpoint(cli, tmp_path):
    scene = SCENES / "whitted.toml"
    cli("render", scene, "--width", 20, "--height", 16, "--samples", "0..2", "-o", tmp_path / "cli.exr", "--quiet")
    film = prism.load(scene).render_film(width=20, height=16, samples=range(0, 2))
    film.save(tmp_path / "py.exr.ckpt")
    assert file_bytes(tmp_path / "py.exr.ckpt") == file_bytes(tmp_path / "cli.exr.ckpt")


def test_python_and_cli_parts_merge_both_ways(cli, tmp_path):
    scene = SCENES / "whitted.toml"
    size = ["--width", 20, "--height", 16]
    cli("render", scene, *size, "-o", tmp_path / "full.exr", "--quiet")
    cli("render", scene, *size, "--samples", "0..2", "-o", tmp_path / "a.exr", "--quiet")
    s = prism.load(scene, width=20, height=16)
    b = s.render_film(samples=range(2, 4))
    b.save(tmp_path / "b.exr.ckpt")
    # The CLI merges a Python part...
    cli("merge", tmp_path / "a.exr", tmp_path / "b.exr", "-o", tmp_path / "merged.exr", "--quiet")
    assert file_bytes(tmp_path / "merged.exr") == file_bytes(tmp_path / "full.exr")
    # ... and Python merges the CLI's.
    merged = prism.Film.merge([prism.Film.load(tmp_path / "a.exr.ckpt"), b])
    assert merged.complete and merged.samples == range(0, 4)
    prism.write(merged.image(), tmp_path / "py.exr")
    assert file_bytes(tmp_path / "py.exr") == file_bytes(tmp_path / "full.exr")
