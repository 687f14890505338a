"""Films: parts rendered apart merge into one render's bits; save and load keep them."""

import numpy as np
import pytest

import prism
from conftest import SCENES


@pytest.fixture(scope="module")
def scene():
    return prism.load(SCENES / "cornell.toml", width=16, height=16, spp=6)


def test_sample_ranges_and_crops_merge_into_the_whole_render(scene):
    whole = scene.render()
    parts = [scene.render_film(samples=r) for r in (range(0, 1), range(1, 4), range(4, 6))]
    assert [p.complete for p in parts] == [False, False, False]
    merged = prism.Film.merge(parts[::-1])
    assert merged.complete and np.array_equal(merged.image(), whole)
    tiles = [scene.render_film(crop=c) for c in ((0, 0, 16, 7), (0, 7, 16, 16))]
    assert np.array_equal(prism.Film.merge(tiles).image(), whole)


def test_a_saved_film_loads_with_the_same_bits(scene, tmp_path):
    f = scene.render_film(samples=range(0, 3), crop=(1, 2, 9, 12))
    f.save(tmp_path / "f.ckpt")
    g = prism.Film.load(tmp_path / "f.ckpt")
    assert (g.width, g.height, g.crop, g.samples, g.spp) == (16, 16, (1, 2, 9, 12), range(0, 3), 6)
    assert np.array_equal(f.image(), g.image())
    assert f.image()[:2].sum() == 0
    assert "samples 0..3 of 6" in repr(g) and g.nonfinite == 0


def test_an_image_array_is_handed_over_not_copied(scene):
    img = scene.render()
    # NumPy does not own the data: it is the Vec the film's pixels were made into.
    assert not img.flags.owndata and img.flags.c_contiguous and img.base is not None
    assert img.flags.writeable


def test_progress_hears_of_every_pass_up_to_the_total(scene):
    calls = []
    scene.render(progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (0, 6) and calls[-1] == (6, 6)
    assert all(a[0] <= b[0] for a, b in zip(calls, calls[1:]))


def test_progress_true_draws_a_bar(scene, capsys):
    scene.render(progress=True)
    err = capsys.readouterr().err
    assert "6/6" in err or "100%" in err


def test_notebook_preview_is_a_png(scene):
    img = scene.render()
    png = prism.show(img)._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert prism.show(scene.render_film()).png() == png
    assert prism.show(img, tonemap="filmic", exposure=1).png() != png
