"""Plain Python values as the TOML text of a Prism scene (``prism.load_dict``).

Scalars and arrays first, then each sub-table under its own ``[a.b]`` header
and each list of tables as ``[[a]]``, so that an error message's quoted line
shows the key at fault in its table. Floats are written with ``repr``, the
shortest text that reads back as the same double, so no value changes.
"""

import math


def to_toml(scene: dict) -> str:
    """The TOML text of a scene given as nested dicts, lists and scalars."""
    if not isinstance(scene, dict):
        raise TypeError(f"a scene must be a dict, got {type(scene).__name__}")
    out = []
    _table(scene, [], out)
    return "\n".join(out) + "\n"


def _key(k, path):
    if not isinstance(k, str):
        raise TypeError(f"keys must be strings: {'.'.join(path) or 'the scene'} has key {k!r}")
    if k and all(c.isalnum() or c in "-_" for c in k) and k.isascii():
        return k
    return _string(k)


def _string(s):
    out = ['"']
    for c in s:
        if c == '"':
            out.append('\\"')
        elif c == "\\":
            out.append("\\\\")
        elif ord(c) < 0x20 or ord(c) == 0x7F:
            out.append(f"\\u{ord(c):04x}")
        else:
            out.append(c)
    out.append('"')
    return "".join(out)


def _plain(v):
    """NumPy scalars and arrays (or anything with ``tolist``) as Python values."""
    if hasattr(v, "tolist") and not isinstance(v, (bool, int, float, str)):
        return v.tolist()
    return v


def _is_table(v):
    return isinstance(v, dict)


def _is_table_list(v):
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _value(v, path):
    v = _plain(v)
    where = ".".join(path)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, path + [str(i)]) for i, x in enumerate(v)) + "]"
    if isinstance(v, dict):
        items = ", ".join(f"{_key(k, path)} = {_value(x, path + [k])}" for k, x in v.items())
        return "{ " + items + " }" if items else "{}"
    raise TypeError(f"`{where}`: {type(v).__name__} is not a scene value (use numbers, strings, bools, lists, dicts)")


def _table(t, path, out):
    tables, lists = [], []
    for k, v in t.items():
        v = _plain(v)
        key = _key(k, path)
        if _is_table(v):
            tables.append((key, v))
        elif _is_table_list(v):
            lists.append((key, v))
        else:
            out.append(f"{key} = {_value(v, path + [k])}")
    for key, v in tables:
        out.append("")
        out.append("[" + ".".join(path + [key]) + "]")
        _table(v, path + [key], out)
    for key, items in lists:
        for item in items:
            out.append("")
            out.append("[[" + ".".join(path + [key]) + "]]")
            _table(item, path + [key], out)
