"""Every format prism-scene reads loads through `prism.load`; overrides apply."""

import numpy as np
import pytest

import prism
from conftest import SCENES


def test_toml_loads_with_its_settings_and_overrides():
    s = prism.load(SCENES / "whitted.toml")
    assert (s.width, s.height) == (1280, 720)
    o = prism.load(SCENES / "whitted.toml", width=32, height=24, spp=2, seed=5, integrator="raycast", max_depth=3)
    assert (o.width, o.height, o.spp) == (32, 24, 2)
    assert o.settings["integrator"] == "raycast" and o.settings["seed"] == "5" and o.settings["max_depth"] == "3"
    assert o.files[0] == "whitted.toml"
    assert "objects" in o.summary
    assert "whitted.toml" in repr(o)


def test_pbrt_loads(pbrt_file):
    s = prism.load(pbrt_file)
    assert (s.width, s.height, s.spp) == (24, 16, 2)
    img = s.render()
    assert img.shape == (16, 24, 3) and img.max() > 0


def test_mitsuba_loads_with_defines(mitsuba_file):
    assert prism.load(mitsuba_file).spp == 2
    s = prism.load(mitsuba_file, defines={"spp": 3})
    assert s.spp == 3
    assert s.render().shape == (16, 24, 3)


@pytest.mark.parametrize("model", ["models/robot.gltf", "models/tree.obj"])
def test_a_model_file_alone_is_framed(model):
    s = prism.load(SCENES / model, width=16, height=12, spp=1)
    img = s.render()
    assert img.shape == (12, 16, 3) and np.isfinite(img).all() and img.max() > 0


def test_format_names_the_format_whatever_the_extension(tmp_path, pbrt_file):
    p = tmp_path / "scene.txt"
    p.write_text(pbrt_file.read_text())
    with pytest.raises(prism.SceneError, match="cannot tell the format"):
        prism.load(p)
    assert prism.load(p, format="pbrt").width == 24
    with pytest.raises(ValueError, match="format"):
        prism.load(p, format="blend")


def test_loads_reads_text_in_any_format(pbrt_file):
    s = prism.loads(pbrt_file.read_text(), name="inline.pbrt", format="pbrt")
    assert s.spp == 2 and "inline.pbrt" in repr(s)


def test_unknown_and_mistyped_overrides_raise_type_error():
    with pytest.raises(TypeError, match="unexpected keyword argument `sp`"):
        prism.load(SCENES / "whitted.toml", sp=4)
    with pytest.raises(TypeError, match="`spp`"):
        prism.load(SCENES / "whitted.toml", spp="four")
    with pytest.raises(TypeError, match="defines"):
        prism.load(SCENES / "whitted.toml", defines=[("a", 1)])


def test_a_new_image_size_renders_as_loading_at_that_size(mitsuba_file):
    # Mitsuba's fov is horizontal by default: the camera depends on the aspect ratio.
    at_load = prism.load(mitsuba_file, width=16, height=16).render()
    later = prism.load(mitsuba_file).render(width=16, height=16)
    assert np.array_equal(at_load, later)
