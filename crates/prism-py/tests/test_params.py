"""`Scene.params`: a loaded scene's parameters by name, edited and rendered
again without loading it anew, to the same bits as loading the edited file."""

import numpy as np
import pytest

import prism

SCENE = """
[render]
width = 24
height = 16
spp = 4
integrator = "path"
max_depth = 3

[camera]
eye = [0, 1, 5]
look_at = [0, 0.5, 0]
fov = 40

[materials.red]
type = "diffuse"
color = [0.8, 0.2, 0.1]

[materials.glass]
type = "metallic_roughness"
metallic = 0
roughness = 0.2
transmission = 1
volume = true
attenuation_color = [0.5, 0.8, 0.9]
attenuation_distance = 1

[[objects]]
type = "sphere"
name = "ball"
center = [0, 0.5, 0]
radius = 0.5
material = "red"

[[objects]]
type = "box"
min = [0.7, 0, -0.5]
max = [1.5, 1, 0.5]
material = "glass"

[[lights]]
type = "point"
position = [2, 4, 3]
intensity = 20
"""


def edited(**subs):
    """SCENE with each `old` text replaced by `new` (keys are labels)."""
    text = SCENE
    for old, new in subs.values():
        assert old in text
        text = text.replace(old, new)
    return text


def test_parameters_are_listed_read_and_typed():
    s = prism.loads(SCENE)
    p = s.params
    names = list(p)
    assert "camera.eye" in names and "materials.red.color" in names and "lights.0.intensity" in names
    assert "materials.glass.attenuation_color" in p and len(p) == len(names) == len(p.keys())
    assert p["camera.eye"] == pytest.approx((0, 1, 5))
    assert p["lights.0.intensity"] == pytest.approx(20)
    assert p.kind("materials.red.color") == "color" and p.kind("objects.ball.transform") == "matrix"
    assert dict(p.items())["camera.fov"] == pytest.approx(40)
    assert not p.pending and "parameters" in repr(p)


def test_edits_render_as_the_edited_file_loads():
    s = prism.loads(SCENE)
    before = s.render()
    s.params["materials.red.color"] = (0.1, 0.3, 0.9)
    s.params["lights.0.intensity"] = 35.0
    s.params["camera.eye"] = [0.5, 1.2, 4.5]
    s.params["materials.glass.attenuation_color"] = 0.6
    assert s.params.pending
    after = s.render()
    assert not s.params.pending
    fresh = prism.loads(edited(
        color=("color = [0.8, 0.2, 0.1]", "color = [0.1, 0.3, 0.9]"),
        light=("intensity = 20", "intensity = 35"),
        eye=("eye = [0, 1, 5]", "eye = [0.5, 1.2, 4.5]"),
        att=("attenuation_color = [0.5, 0.8, 0.9]", "attenuation_color = 0.6"),
    )).render()
    assert not np.array_equal(after, before)
    assert np.array_equal(after, fresh)


def test_a_moved_object_renders_where_the_file_puts_it():
    s = prism.loads(SCENE)
    m = [list(r) for r in s.params["objects.ball.transform"]]
    m[0][3] = -0.6
    s.params["objects.ball.transform"] = np.array(m, dtype=np.float32)
    s.params.update()
    moved = s.render()
    fresh = prism.loads(SCENE.replace('material = "red"', 'material = "red"\ntransform = [{ translate = [-0.6, 0, 0] }]'))
    # A transform written as steps inverts step by step, a matrix as a whole: within float rounding.
    assert np.allclose(moved, fresh.render(), rtol=1e-4, atol=1e-5)


def test_edits_survive_a_render_at_another_size():
    s = prism.loads(SCENE)
    s.params["materials.red.color"] = (0.1, 0.3, 0.9)
    big = s.render(width=36, height=24)
    fresh = prism.loads(edited(color=("color = [0.8, 0.2, 0.1]", "color = [0.1, 0.3, 0.9]")), width=36, height=24)
    assert np.array_equal(big, fresh.render())


def test_bad_parameters_raise_the_right_errors():
    s = prism.loads(SCENE)
    with pytest.raises(KeyError, match="materials.redd.color"):
        s.params["materials.redd.color"] = 1.0
    with pytest.raises(KeyError):
        s.params["no.such"]
    with pytest.raises(TypeError, match="camera.eye"):
        s.params["camera.eye"] = "up"
    with pytest.raises(TypeError, match="camera.fov"):
        s.params["camera.fov"] = (1, 2, 3)
    with pytest.raises(ValueError, match="attenuation_color"):
        s.params["materials.glass.attenuation_color"] = 2.0
    with pytest.raises(ValueError, match="transform"):
        s.params["objects.ball.transform"] = np.zeros((4, 4))
    with pytest.raises(TypeError):
        s.params["objects.ball.transform"] = [[1, 0, 0], [0, 1, 0]]
    # A refused value leaves nothing staged.
    assert not s.params.pending
