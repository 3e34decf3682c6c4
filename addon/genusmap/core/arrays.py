"""Shape and dtype checks at the Python boundary: float64 C-contiguous (n,3) positions, int32 (m,3) faces."""

import numpy as np


def positions(V, name="V"):
    """V as a float64 C-contiguous (n,3) array (a view when it already is one)."""
    try:
        arr = np.ascontiguousarray(V, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an (n,3) array of numbers: {exc}") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n,3), got {arr.shape}")
    return arr


def index_array(F, columns, name):
    """F as an int32 C-contiguous array with `columns` columns (None: 1-D). Refuses non-integral values."""
    arr = np.asarray(F)
    if arr.dtype.kind == "f":
        if not np.all(np.isfinite(arr)) or not np.all(arr == np.round(arr)):
            raise ValueError(f"{name} must hold whole-number vertex indices")
    elif arr.dtype.kind not in "iub" and arr.size > 0:
        raise ValueError(f"{name} must be an integer array, got dtype {arr.dtype}")
    if arr.size and (arr.max() > np.iinfo(np.int32).max or arr.min() < np.iinfo(np.int32).min):
        bad = int(np.argmax((arr > np.iinfo(np.int32).max) | (arr < np.iinfo(np.int32).min)))
        raise ValueError(f"{name} holds an index that does not fit 32 bits (entry {bad})")
    arr = np.ascontiguousarray(arr, dtype=np.int32)
    if columns is None:
        if arr.ndim != 1:
            raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    elif arr.ndim != 2 or arr.shape[1] != columns:
        if arr.size == 0:
            return np.zeros((0, columns), dtype=np.int32)
        raise ValueError(f"{name} must have shape (m,{columns}), got {arr.shape}")
    return arr


def faces(F, name="F"):
    return index_array(F, 3, name)


def triangle_polygons(tri_polygon, F, vertex_count=0):
    """The optional triangle-to-polygon map as int32 (m,) matching F, or None.

    Polygon indices are >= 0 and leave room for the native side's own labels: the unwrap numbers one extra polygon
    per filled hole (at most one per vertex) after the largest index, in a C++ int."""
    if tri_polygon is None:
        return None
    tri_polygon = index_array(tri_polygon, None, "tri_polygon")
    if tri_polygon.shape[0] != F.shape[0]:
        raise ValueError(f"tri_polygon has {tri_polygon.shape[0]} entries but F has {F.shape[0]} triangles")
    limit = NATIVE_INT_MAX - 1 - int(vertex_count)
    bad = (tri_polygon < 0) | (tri_polygon > limit)
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise ValueError(f"tri_polygon entry {first} is {int(tri_polygon[first])}: polygon indices must be in "
                         f"[0, {limit}]")
    return tri_polygon


# ---------------------------------------------------------------------------------------------- option checks
# Every option of the public API goes through one of these, so each bad value (wrong type, NaN, infinity, out of
# range, too big for the native int) raises a ValueError that names the option, before anything reaches the native
# module (whose pybind11 signature errors would otherwise show the raw binding and the mesh arrays).

NATIVE_INT_MAX = 2**31 - 1  # the native side stores options and indices in a C++ int


def _interval(lo, hi, lo_open=False, hi_open=False):
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    if hi is not None:
        return f"{'<' if hi_open else '<='} {hi:g}"
    return "finite"


def int_option(name, value, lo=0, hi=NATIVE_INT_MAX):
    """``value`` as a Python int in [lo, hi] (hi at most the native int's maximum); ValueError naming ``name``.

    Accepts Python and numpy integers and whole-number floats; refuses booleans, strings, NaN and fractions."""
    hi = NATIVE_INT_MAX if hi is None else min(hi, NATIVE_INT_MAX)
    lo = -NATIVE_INT_MAX - 1 if lo is None else lo
    expected = f"must be a whole number in [{lo}, {hi}]"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} {expected}, got {value!r}")
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value) or value != np.floor(value):
            raise ValueError(f"{name} {expected}, got {value!r}")
    number = int(value)
    if not lo <= number <= hi:
        raise ValueError(f"{name} {expected}, got {number}")
    return number


def float_option(name, value, lo=None, hi=None, lo_open=False, hi_open=False):
    """``value`` as a finite Python float within the bounds (None: unbounded on that side; ``*_open``: the bound
    itself excluded); ValueError naming ``name`` for NaN, infinity, out-of-range values and non-numbers."""
    expected = f"must be a finite number {_interval(lo, hi, lo_open, hi_open)}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} {expected}, got {value!r}")
    number = float(value)
    if (not np.isfinite(number) or (lo is not None and (number <= lo if lo_open else number < lo))
            or (hi is not None and (number >= hi if hi_open else number > hi))):
        raise ValueError(f"{name} {expected}, got {number!r}")
    return number


def bool_option(name, value):
    """``value`` as a bool: True/False (Python or numpy) or the integers 0 and 1. Anything else (a string such as
    "false", None, 2) is refused, since Python would read most of those as true."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and value in (0, 1):
        return bool(value)
    raise ValueError(f"{name} must be True or False, got {value!r}")


def choice_option(name, value, choices):
    """``value`` if it is one of the strings ``choices``; ValueError naming ``name`` and the choices otherwise."""
    if isinstance(value, str) and value in choices:
        return value
    quoted = [f"'{choice}'" for choice in choices]
    listed = f"{quoted[0]} or {quoted[1]}" if len(quoted) == 2 else "one of " + ", ".join(quoted)
    raise ValueError(f"{name} must be {listed}, got {value!r}")


def vertex_pairs(pairs, vertex_count, name="seams"):
    """Vertex pairs as an int32 C-contiguous (k,2) array whose entries index the ``vertex_count`` vertices.

    Refuses anything but an integer array of shape (k,2) (an empty array or list is k = 0): no reshaping of
    (2,k) or flat input, no floats, no booleans, no negative or out-of-range indices."""
    if pairs is None:
        raise ValueError(f"{name} must be a (k,2) array of vertex pairs, got None")
    try:
        arr = np.asarray(pairs)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a (k,2) array of vertex pairs: {exc}") from None
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.int32)
    if arr.dtype.kind not in "iu":
        raise ValueError(f"{name} must be an integer array of vertex pairs, got dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{name} must have shape (k,2) (one vertex pair per row), got {arr.shape}")
    bad = (arr < 0) | (arr >= vertex_count)
    if bad.any():
        row, column = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"{name} row {row} uses vertex {int(arr[row, column])} but the mesh has {vertex_count} "
                         "vertices")
    return np.ascontiguousarray(arr, dtype=np.int32)
