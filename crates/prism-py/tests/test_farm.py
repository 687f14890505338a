"""prism.farm: the part split, the scene bundle a farm carries (layout kept,
`..` paths included; the unpacked scene is the same scene), the command line's
errors, all without Ray; and, where Ray is installed, farm renders on a local
Ray equal to one render, bit for bit (tests/farm/ray.sh runs a real cluster)."""

import os
import subprocess
import sys

import numpy as np
import pytest

import prism
import prism.farm as farm
from conftest import SCENES, file_bytes

CORNELL = SCENES / "cornell.toml"
TINY = {"width": 24, "height": 20, "spp": 4}


def covered(parts, width, height, spp):
    """How many parts hold each (row, sample): every one exactly once is a split."""
    hits = np.zeros((height, spp), dtype=int)
    for p in parts:
        x0, y0, x1, y1 = p.crop or (0, 0, width, height)
        assert (x0, x1) == (0, width) and y1 > y0 and len(p.samples) > 0
        hits[y0:y1, p.samples.start : p.samples.stop] += 1
    return hits


@pytest.mark.parametrize("by,n", [("samples", 1), ("samples", 3), ("samples", 4), ("tiles", 5), ("tiles", 20),
                                  ("both", 8), ("both", 6), ("both", 7)])
def test_a_split_covers_every_pixel_and_sample_once(by, n):
    parts = farm.split(24, 20, 4, n, by)
    assert len(parts) == n and [p.index for p in parts] == list(range(n))
    assert (covered(parts, 24, 20, 4) == 1).all()
    if by == "samples":
        assert all(p.crop is None for p in parts)
    if by == "tiles":
        assert all(p.samples == range(0, 4) for p in parts)


def test_both_splits_rows_and_samples_and_names_its_parts():
    parts = farm.split(24, 20, 4, 8, "both")
    assert len({p.crop for p in parts}) == 4 and len({p.samples for p in parts}) == 2
    assert parts[1].describe() == "samples 2..4, rows 0..5"


@pytest.mark.parametrize("args,message", [
    ((24, 20, 4, 5, "samples"), "cannot split 4 spp into 5 sample ranges"),
    ((24, 20, 4, 21, "tiles"), "cannot split 20 rows into 21 bands"),
    ((24, 2, 1, 3, "both"), "no bands x sample ranges fit"),
    ((24, 20, 4, 0, "samples"), "`parts` must be a whole number of at least 1"),
    ((24, 20, 4, 2, "pixels"), "`by` must be one of samples, tiles, both"),
])
def test_a_split_that_cannot_be_made_is_refused(args, message):
    with pytest.raises(ValueError, match=message):
        farm.split(*args)


@pytest.mark.parametrize("by", farm.BY)
def test_the_parts_rendered_here_merge_into_the_whole_render(by):
    scene = prism.load(CORNELL, **TINY)
    films = [scene.render_film(samples=p.samples, crop=p.crop) for p in farm.split(24, 20, 4, 4, by)]
    assert np.array_equal(prism.Film.merge(films).image(), scene.render())


@pytest.mark.parametrize("by", ["samples", "tiles", "both"])
def test_merge_files_gives_the_whole_render_and_refuses_what_prism_merge_refuses(by, tmp_path):
    scene = prism.load(CORNELL, **TINY)
    paths = []
    for p in farm.split(24, 20, 4, 4, by):
        path = tmp_path / f"part-{p.index}.ckpt"
        scene.render_film(samples=p.samples, crop=p.crop).save(path)
        paths.append(path)
    assert np.array_equal(prism.merge_files(paths), scene.render())
    with pytest.raises(prism.MergeError, match="cannot merge: the parts (hold samples|do not fit together)"):
        prism.merge_files(paths[:-1])
    with pytest.raises(prism.MergeError, match="both hold the same samples"):
        prism.merge_files(paths + paths[:1])
    other = tmp_path / "other.ckpt"
    prism.load(CORNELL, **{**TINY, "seed": 9}).render_film(samples=range(0, 1)).save(other)
    with pytest.raises(prism.MergeError, match="different settings"):
        prism.merge_files([other, *paths])
    with pytest.raises(prism.MergeError, match="no parts"):
        prism.merge_files([])


def test_a_film_goes_to_bytes_and_back_with_its_bits():
    film = prism.load(CORNELL, **TINY).render_film(samples=range(1, 3), crop=(0, 4, 24, 9))
    data = film.to_bytes()
    back = prism.Film.from_bytes(data)
    assert (back.samples, back.crop, back.spp) == (range(1, 3), (0, 4, 24, 9), 4)
    assert np.array_equal(back.image(), film.image()) and back.to_bytes() == data
    with pytest.raises(prism.CheckpointError, match="not a film: it is not a prism checkpoint"):
        prism.Film.from_bytes(b"not a film at all")


def file_lines(film):
    """The checkpoint header's `file SIZE HASH PATH` lines: the scene's identity."""
    header = film.to_bytes().split(b"\n\n")[0].decode("utf-8", "replace")
    return [line for line in header.splitlines() if line.startswith("file ")]


@pytest.fixture
def scene_outside_its_folder(tmp_path):
    """proj/scenes/forest.toml reading ../shared/models/tree.obj (and its MTL beside it)."""
    (tmp_path / "proj" / "scenes").mkdir(parents=True)
    (tmp_path / "proj" / "shared" / "models").mkdir(parents=True)
    for name in ("tree.obj", "tree.mtl"):
        (tmp_path / "proj" / "shared" / "models" / name).write_bytes((SCENES / "models" / name).read_bytes())
    text = (SCENES / "forest.toml").read_text()
    assert text.count('"models/tree.obj"') == 1
    scene = tmp_path / "proj" / "scenes" / "forest.toml"
    scene.write_text(text.replace('"models/tree.obj"', '"../shared/models/tree.obj"'))
    return scene


def test_a_bundle_keeps_the_layout_of_files_outside_the_scenes_folder(scene_outside_its_folder, tmp_path):
    b = farm.bundle(scene_outside_its_folder)
    assert b.scene == "scenes/forest.toml" and b.absolute == ()
    assert sorted(b.files) == ["scenes/forest.toml", "shared/models/tree.mtl", "shared/models/tree.obj"]
    assert b.files["shared/models/tree.obj"] == (SCENES / "models" / "tree.obj").read_bytes()
    assert b.size == sum(len(v) for v in b.files.values())
    # Unpacked elsewhere, the scene loads from the copy alone...
    os.rename(tmp_path / "proj", tmp_path / "gone")
    scene = farm._bundle.unpack(b, tmp_path / "unpacked")
    assert scene == tmp_path / "unpacked" / "scenes" / "forest.toml"
    copy = prism.load(scene, width=16, height=12, spp=2)
    assert copy.files == ["forest.toml", "../shared/models/tree.obj", "../shared/models/tree.mtl"]
    # ... and is the same scene: the same digests, so parts of each merge.
    original = prism.load(tmp_path / "gone" / "scenes" / "forest.toml", width=16, height=12, spp=2)
    a, c = original.render_film(samples=range(0, 1)), copy.render_film(samples=range(1, 2))
    assert file_lines(a) == file_lines(c) and len(file_lines(a)) == 3
    assert np.array_equal(prism.Film.merge([a, c]).image(), original.render())


def test_a_changed_file_in_a_bundle_is_another_scene(scene_outside_its_folder, tmp_path):
    b = farm.bundle(scene_outside_its_folder)
    files = dict(b.files)
    files["shared/models/tree.mtl"] += b"\n# changed\n"
    scene = farm._bundle.unpack(b._replace(files=files), tmp_path / "unpacked")
    a = prism.load(scene_outside_its_folder, width=8, height=8, spp=2).render_film(samples=range(0, 1))
    c = prism.load(scene, width=8, height=8, spp=2).render_film(samples=range(1, 2))
    with pytest.raises(prism.MergeError, match="different scenes"):
        prism.Film.merge([a, c])


@pytest.mark.parametrize("bad", ["../escape.toml", "/abs/s.toml", "a/../../b", ""])
def test_unpacking_refuses_paths_that_leave_the_folder(tmp_path, bad):
    b = farm.Bundle(bad, {bad: b"x"}, ())
    with pytest.raises(ValueError, match="is not a relative path inside the bundle"):
        farm._bundle.unpack(b, tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_without_ray_render_names_the_install_and_a_bad_scene_comes_first(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    with pytest.raises(ImportError, match=r"pip install ray"):
        farm.render(CORNELL, 2, **TINY)
    bad = tmp_path / "bad.toml"
    bad.write_text("[render]\nwidht = 3\n")
    with pytest.raises(prism.SceneError) as e:
        farm.render(bad, 2)
    assert e.value.line == 2
    with pytest.raises(ValueError, match="cannot split 4 spp into 9"):
        farm.render(CORNELL, 9, **TINY)
    with pytest.raises(prism.ImageError, match="the extension must be one of"):
        farm.render(CORNELL, 2, output=tmp_path / "x.jpg", **TINY)
    with pytest.raises(prism.ImageError, match="does not exist"):
        farm.render(CORNELL, 2, output=tmp_path / "no" / "x.exr", **TINY)
    with pytest.raises(ValueError, match="`tonemap` must be one of clamp"):
        farm.render(CORNELL, 2, tonemap="gamma", **TINY)
    with pytest.raises(ValueError, match="`cpus_per_part` must be a number above 0"):
        farm.render(CORNELL, 2, cpus_per_part=0, **TINY)


def farm_cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "prism.farm", *map(str, args)], capture_output=True, text=True,
                          env=env)


@pytest.mark.parametrize("args,message", [
    (["ray", CORNELL, "-o", "x.exr"], "the following arguments are required: --parts"),
    (["ray", CORNELL, "--parts", "2"], "the following arguments are required: -o/--output"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "0"], "argument --parts: 0 is below 1"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "two"], "argument --parts: 'two' is not a whole number"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "2", "--by", "pixels"], "argument --by: invalid choice: 'pixels'"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "2", "--exposure", "inf"], "is not an exposure"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "2", "--tonemap", "gamma"], "argument --tonemap: invalid choice"),
    (["slurm", CORNELL], "argument ENGINE: invalid choice: 'slurm'"),
    ([], "the following arguments are required: ENGINE"),
    (["ray", SCENES / "missing.toml", "-o", "x.exr", "--parts", "2"], "missing.toml"),
    (["ray", CORNELL, "-o", "x.jpg", "--parts", "2"], "the extension must be one of .png, .ppm, .exr, .pfm"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "99", "--spp", "4"], "cannot split 4 spp into 99 sample ranges"),
    (["ray", CORNELL, "-o", "x.exr", "--parts", "2", "--cpus-per-part", "0"], "must be a number above 0, got 0.0"),
])
def test_the_command_line_refuses_bad_arguments_in_one_line(args, message):
    r = farm_cli(*args)
    assert r.returncode == 1, r.stderr
    assert message in r.stderr and r.stderr.startswith("error: ") and not r.stderr.startswith("error: error:")
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert r.stdout == ""


# --- On a local Ray (skipped where Ray is not installed: CI's venv has none;
# tests/farm/ray.sh installs it and runs a two-node cluster).


@pytest.fixture(scope="module")
def local_ray():
    os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")  # loopback only
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="warning")
    yield ray
    ray.shutdown()


@pytest.mark.parametrize("by,n,cpus", [("samples", 4, 1), ("tiles", 3, 1), ("both", 4, 1), ("samples", 2, 2)])
def test_a_farm_render_is_one_render_bit_for_bit(local_ray, cli, tmp_path, by, n, cpus):
    seen = []
    out = tmp_path / "farm.exr"
    img = farm.render(CORNELL, n, by=by, output=out, progress=seen.append, cpus_per_part=cpus, **TINY)
    whole = prism.load(CORNELL, **TINY).render()
    assert img.dtype == np.float32 and np.array_equal(img, whole)
    cli("render", CORNELL, "--width", 24, "--height", 20, "--spp", 4, "-o", tmp_path / "cli.exr", "--quiet")
    assert file_bytes(out) == file_bytes(tmp_path / "cli.exr")
    last = seen[-1]
    assert (last.parts_done, last.parts, last.retries) == (n, n, 0)
    assert last.samples_done == last.samples_total == 24 * 20 * 4
    assert all(a.parts_done <= b.parts_done for a, b in zip(seen, seen[1:]))


def test_files_read_by_absolute_path_are_not_carried_and_a_part_that_fails_is_named(local_ray, tmp_path):
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "scene").mkdir()
    mesh = tmp_path / "elsewhere" / "tree.obj"
    mesh.write_bytes((SCENES / "models" / "tree.obj").read_bytes())
    (tmp_path / "elsewhere" / "tree.mtl").write_bytes((SCENES / "models" / "tree.mtl").read_bytes())
    scene = tmp_path / "scene" / "s.toml"
    scene.write_text((SCENES / "forest.toml").read_text().replace('"models/tree.obj"', f'"{mesh}"'))
    small = {"width": 8, "height": 8, "spp": 2}
    b = farm.bundle(scene, **small)
    assert b.absolute == (str(mesh), str(mesh.with_suffix(".mtl"))) and list(b.files) == ["s.toml"]
    # This worker sees the files where they are, as a shared file system would show them.
    img = farm.render(scene, 2, progress=False, **small)
    assert np.array_equal(img, prism.load(scene, **small).render())
    # A worker that does not see them fails its part, named, with the scene's error.
    mesh.unlink()
    from prism.farm import _ray

    with pytest.raises(prism.RenderError, match=r"part \d \(samples \d\.\.\d\) failed: .*tree\.obj"):
        _ray.run(b, farm.split(8, 8, 2, 2), small, 0, None)
