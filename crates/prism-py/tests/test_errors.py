"""Every error class, with the library's messages; NumPy argument errors."""

import numpy as np
import pytest

import prism
from conftest import SCENES

CLASSES = [prism.SceneError, prism.RenderError, prism.ImageError, prism.CheckpointError, prism.MergeError]


def test_every_class_is_a_prism_error():
    for c in CLASSES:
        assert issubclass(c, prism.PrismError) and c.__module__ == "prism"
    assert issubclass(prism.PrismError, Exception)


def test_scene_errors_carry_file_line_and_column(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[render]\nwidth = 16\n\n[materials.red]\ncolr = [1, 0, 0]\n")
    with pytest.raises(prism.SceneError) as e:
        prism.load(p)
    assert (e.value.file, e.value.line, e.value.column) == (str(p), 5, 1)
    assert e.value.hint == "did you mean `color`?"
    assert f"{p}:5:1" in str(e.value) and "unknown key `colr` in material `red`" in str(e.value)
    with pytest.raises(prism.SceneError, match="cannot read scene file"):
        prism.load(tmp_path / "missing.toml")


def test_render_errors_name_the_setting():
    s = prism.load(SCENES / "whitted.toml", width=8, height=8)
    with pytest.raises(prism.RenderError, match="samples per pixel 0"):
        s.render(spp=0)
    with pytest.raises(prism.RenderError, match="unknown integrator `pathh`"):
        s.render(integrator="pathh")
    with pytest.raises(prism.RenderError, match="goes past the 4 samples"):
        s.render(samples=range(2, 9))
    with pytest.raises(prism.RenderError, match="does not fit"):
        s.render(crop=(0, 0, 9, 8))
    with pytest.raises(ValueError, match="step 1"):
        s.render(samples=range(0, 4, 2))
    with pytest.raises(TypeError, match="samples"):
        s.render(samples="0..2")
    with pytest.raises(TypeError, match="progress"):
        s.render(progress=3)


def test_image_errors(tmp_path):
    img = np.zeros((4, 5, 3), np.float32)
    with pytest.raises(prism.ImageError, match="unknown image extension '.jpg'"):
        prism.write(img, tmp_path / "x.jpg")
    with pytest.raises(prism.ImageError, match="cannot read image"):
        prism.read(tmp_path / "missing.exr")
    with pytest.raises(prism.ImageError, match="different sizes"):
        prism.compare(img, np.zeros((5, 4, 3), np.float32))
    with pytest.raises(ValueError, match="tonemap"):
        prism.write(img, tmp_path / "x.png", tonemap="aces")


def test_checkpoint_errors(tmp_path):
    (tmp_path / "bad.ckpt").write_bytes(b"PRISMCKP not really")
    with pytest.raises(prism.CheckpointError):
        prism.Film.load(tmp_path / "bad.ckpt")
    with pytest.raises(prism.CheckpointError, match="cannot read checkpoint"):
        prism.Film.load(tmp_path / "missing.ckpt")


def test_merge_errors():
    s = prism.load(SCENES / "whitted.toml", width=8, height=8)
    a = s.render_film(samples=range(0, 2))
    with pytest.raises(prism.MergeError, match="overlap"):
        prism.Film.merge([a, s.render_film(samples=range(1, 3))])
    with pytest.raises(prism.MergeError, match="different settings"):
        prism.Film.merge([a, s.render_film(samples=range(2, 4), seed=3)])
    with pytest.raises(prism.MergeError, match="no films"):
        prism.Film.merge([])


def test_numpy_arguments_are_checked_by_name(tmp_path):
    out = tmp_path / "x.exr"
    with pytest.raises(TypeError, match="`image` must be an array of floats.*int64"):
        prism.write(np.zeros((2, 2, 3), np.int64), out)
    with pytest.raises(TypeError, match="`image` must be a numpy.ndarray.*list"):
        prism.write([[[0, 0, 0]]], out)
    with pytest.raises(ValueError, match=r"`image` must have shape \(height, width, 3\).*\[2, 2, 4\]"):
        prism.write(np.zeros((2, 2, 4), np.float32), out)
    with pytest.raises(ValueError, match="`test` must have shape"):
        prism.compare(np.zeros((2, 2, 3)), np.zeros((2, 2)))
    # Other float dtypes and strides are taken as they are.
    img = np.random.default_rng(1).random((3, 4, 3))
    prism.write(img[:, ::-1], out)
    assert np.array_equal(prism.read(out), img[:, ::-1].astype(np.float32))


def test_compare_gives_the_clis_metrics(tmp_path):
    a = np.full((8, 8, 3), 0.5, np.float32)
    b = a.copy()
    b[0, 0] = [1.5, 0.5, 0.5]
    m = prism.compare(a, b, hdr=True)
    assert m["rmse"] == pytest.approx(np.sqrt(1.0 / (8 * 8 * 3)))
    assert m["mae"] == pytest.approx(1.0 / (8 * 8 * 3))
    assert m["mean_reference"] == pytest.approx([0.5] * 3) and m["flip"] > 0 and m["hdr_flip"] > 0
    prism.write(a, tmp_path / "a.exr")
    assert prism.compare(tmp_path / "a.exr", a) == prism.compare(a, a)
