"""``prism.Mesh``: a triangle mesh from NumPy arrays, checked, for ``load_dict``."""


def _array(np, value, name, kinds, width, what):
    if not isinstance(value, np.ndarray):
        raise TypeError(f"`{name}` must be a numpy.ndarray of shape (n, {width}), got {type(value).__name__}")
    if value.dtype.kind not in kinds:
        raise TypeError(f"`{name}` must be an array of {what}, got dtype {value.dtype}")
    if value.ndim != 2 or value.shape[1] != width:
        raise ValueError(f"`{name}` must have shape (n, {width}), got {value.shape}")
    return value


class Mesh:
    """A triangle mesh: ``positions`` (n, 3) floats, ``indices`` (m, 3)
    integers into them, optional ``normals`` (n, 3) floats and ``uvs``
    (n, 2) floats, one per position. A wrong dtype is a ``TypeError`` and a
    wrong shape or an index out of range a ``ValueError``, each naming the
    argument. ``mesh.object(material="red")`` is the scene object
    (``type = "mesh"``) that ``prism.load_dict`` places; the values are
    written into the scene exactly (a copy: the scene is built from them).
    """

    def __init__(self, positions, indices, normals=None, uvs=None):
        import numpy as np

        self.positions = _array(np, positions, "positions", "f", 3, "floats")
        self.indices = _array(np, indices, "indices", "iu", 3, "integers")
        n = len(self.positions)
        if n == 0 or len(self.indices) == 0:
            raise ValueError("a mesh needs at least one position and one triangle (`positions`, `indices`)")
        lo, hi = int(self.indices.min()), int(self.indices.max())
        if lo < 0 or hi >= n:
            bad = lo if lo < 0 else hi
            raise ValueError(f"`indices` holds {bad}, outside the {n} positions (0 to {n - 1})")
        self.normals = None if normals is None else _array(np, normals, "normals", "f", 3, "floats")
        self.uvs = None if uvs is None else _array(np, uvs, "uvs", "f", 2, "floats")
        for name, a in (("normals", self.normals), ("uvs", self.uvs)):
            if a is not None and len(a) != n:
                raise ValueError(f"`{name}` has {len(a)} rows; it needs one per position ({n})")

    def object(self, **keys):
        """The scene object of this mesh, with the other keys of an object
        (``material``, ``transform``, ``name``, ...)."""
        o = {"type": "mesh", "positions": self.positions.tolist(), "indices": self.indices.tolist()}
        if self.normals is not None:
            o["normals"] = self.normals.tolist()
        if self.uvs is not None:
            o["uvs"] = self.uvs.tolist()
        o.update(keys)
        return o

    def __repr__(self):
        return f"<prism.Mesh {len(self.positions)} positions, {len(self.indices)} triangles>"
