"""`prism.load_dict`: scenes from plain dicts, in the TOML schema."""

import numpy as np
import pytest

import prism
from conftest import SCENES

tomllib = pytest.importorskip("tomllib")

SPHERE = {
    "render": {"width": 16, "height": 12, "spp": 2},
    "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "materials": {"red": {"color": [1, 0.1, 0.1]}},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"}],
    "lights": [{"type": "point", "position": [0, 5, 5]}],
}


def test_a_dict_renders_as_the_toml_file_it_reads_as():
    with open(SCENES / "whitted.toml", "rb") as f:
        d = tomllib.load(f)
    from_dict = prism.load_dict(d, base_dir=SCENES, width=32, height=24, spp=1)
    from_file = prism.load(SCENES / "whitted.toml", width=32, height=24, spp=1)
    assert np.array_equal(from_dict.render(), from_file.render())


def test_numpy_values_and_tuples_are_values():
    d = dict(SPHERE, camera={"eye": np.array([0.0, 0.0, 5.0]), "look_at": (0, 0, 0), "fov": np.float32(40)})
    img = prism.load_dict(d).render()
    assert img.shape == (12, 16, 3)
    assert np.array_equal(img, prism.load_dict(SPHERE).render())


def test_floats_are_written_exactly():
    text = prism.to_toml({"a": {"x": 0.1, "y": 1e-300, "z": 2.0**-40, "s": 'q"\\\n'}})
    back = tomllib.loads(text)
    assert back == {"a": {"x": 0.1, "y": 1e-300, "z": 2.0**-40, "s": 'q"\\\n'}}


def test_an_error_names_the_line_of_the_text_and_shows_it():
    bad = dict(SPHERE, materials={"red": {"colr": [1, 0, 0]}})
    with pytest.raises(prism.SceneError) as e:
        prism.load_dict(bad)
    assert e.value.file == "<dict>"
    text = prism.to_toml(bad)
    assert text.splitlines()[e.value.line - 1].startswith("colr")
    assert "colr = [1, 0, 0]" in str(e.value) and "did you mean `color`" in str(e.value)


def test_values_that_are_not_scene_values_raise_type_error():
    with pytest.raises(TypeError, match="camera.eye"):
        prism.load_dict(dict(SPHERE, camera={"eye": object()}))
    with pytest.raises(TypeError, match="keys must be strings"):
        prism.load_dict({1: 2})
    with pytest.raises(TypeError, match="must be a dict"):
        prism.load_dict([SPHERE])
