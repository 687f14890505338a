"""`prism.explain`: the ray tree of one pixel as Python values, as `prism explain` prints it."""

import pytest

import prism
from conftest import SCENES


def rays(node):
    yield node
    for c in node["children"]:
        yield from rays(c)


def test_a_mirror_pixel_shows_its_reflection(cli):
    s = prism.load(SCENES / "whitted.toml", width=64, height=36)
    # Find a pixel whose primary ray hits a reflecting surface: its tree has a reflected child.
    found = None
    for y in range(0, 36, 3):
        for x in range(0, 64, 3):
            e = prism.explain(s, pixel=(x, y))
            kinds = [r["kind"] for r in rays(e["tree"])]
            if "reflected" in kinds:
                found = (x, y, e)
                break
        if found:
            break
    assert found, "no pixel of scenes/whitted.toml shows a reflection"
    x, y, e = found
    tree = e["tree"]
    assert tree["kind"] == "primary" and tree["hit"] is not None and tree["stop"] == "recursed"
    child = next(c for c in tree["children"] if c["kind"] == "reflected")
    assert child["depth"] == tree["depth"] + 1
    assert len(tree["hit"]["point"]) == 3 and tree["hit"]["t"] > 0
    assert e["rays"] == sum(1 for _ in rays(tree))
    assert all(0 <= v for v in e["value"]) and e["samples"] == s.spp
    # The same pixel as the CLI tells it: its object's name and the ray count.
    out = cli("explain", SCENES / "whitted.toml", "--width", 64, "--height", 36, "--pixel", f"{x},{y}").stdout
    assert tree["hit"]["name"] in out
    assert f"{e['rays']} ray" in out


def test_a_background_pixel_leaves_the_scene_and_bad_pixels_raise():
    s = prism.loads("[render]\nwidth = 8\nheight = 8\nspp = 2\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n")
    e = s.explain(0, 0, sample=1)
    assert e["tree"]["hit"] is None and e["tree"]["stop"] == "left_scene" and e["tree"]["why"]
    with pytest.raises(ValueError, match="pixel"):
        s.explain(8, 0)
    with pytest.raises(ValueError, match="sample"):
        s.explain(0, 0, sample=2)
