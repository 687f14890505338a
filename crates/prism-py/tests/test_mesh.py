"""`prism.Mesh`: NumPy arrays checked by name, rendered as the inline mesh they are."""

import numpy as np
import pytest

import prism

P = np.array([[1, 0, 0], [-1, 0, 0], [0, 1.4, 0], [0, -1.4, 0], [0, 0, 1], [0, 0, -1]], np.float32)
I = np.array([[0, 2, 4], [4, 2, 1], [1, 2, 5], [5, 2, 0], [4, 3, 0], [1, 3, 4], [5, 3, 1], [0, 3, 5]], np.uint32)


def scene(obj):
    return {
        "render": {"width": 20, "height": 16, "spp": 1},
        "camera": {"eye": [0, 0.5, 4], "look_at": [0, 0, 0], "fov": 40},
        "materials": {"m": {"color": [0.8, 0.6, 0.2]}},
        "objects": [obj],
        "lights": [{"type": "point", "position": [2, 4, 4]}],
    }


def test_a_mesh_renders_as_the_inline_mesh_of_its_values():
    from_arrays = prism.load_dict(scene(prism.Mesh(P, I).object(material="m"))).render()
    as_lists = {"type": "mesh", "material": "m", "positions": P.tolist(), "indices": I.tolist()}
    assert np.array_equal(from_arrays, prism.load_dict(scene(as_lists)).render())
    assert from_arrays.max() > 0


def test_normals_and_uvs_go_with_the_mesh():
    n = P / np.linalg.norm(P, axis=1, keepdims=True)
    uv = np.zeros((6, 2), np.float64)
    m = prism.Mesh(P.astype(np.float64), I.astype(np.int64), normals=n, uvs=uv)
    assert prism.load_dict(scene(m.object(material="m"))).render().shape == (16, 20, 3)
    assert "6 positions, 8 triangles" in repr(m)


def test_wrong_dtypes_and_shapes_name_the_argument():
    with pytest.raises(TypeError, match="`positions` must be an array of floats, got dtype int64"):
        prism.Mesh(P.astype(np.int64), I)
    with pytest.raises(TypeError, match="`indices` must be an array of integers, got dtype float32"):
        prism.Mesh(P, I.astype(np.float32))
    with pytest.raises(TypeError, match="`positions` must be a numpy.ndarray"):
        prism.Mesh(P.tolist(), I)
    with pytest.raises(ValueError, match=r"`positions` must have shape \(n, 3\), got \(6, 2\)"):
        prism.Mesh(P[:, :2], I)
    with pytest.raises(ValueError, match=r"`indices` must have shape \(n, 3\), got \(24,\)"):
        prism.Mesh(P, I.ravel())
    with pytest.raises(ValueError, match="`indices` holds 6, outside the 6 positions"):
        prism.Mesh(P, I + 1)
    with pytest.raises(ValueError, match="`indices` holds -1"):
        prism.Mesh(P, I.astype(np.int32) - 1)
    with pytest.raises(ValueError, match="`normals` has 5 rows"):
        prism.Mesh(P, I, normals=P[:5])
    with pytest.raises(ValueError, match=r"`uvs` must have shape \(n, 2\)"):
        prism.Mesh(P, I, uvs=P)
    with pytest.raises(TypeError, match="`uvs` must be an array of floats"):
        prism.Mesh(P, I, uvs=np.zeros((6, 2), np.int8))
    with pytest.raises(ValueError, match="at least one"):
        prism.Mesh(P, I[:0])
