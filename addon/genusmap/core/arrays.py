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


def triangle_polygons(tri_polygon, F):
    """The optional triangle-to-polygon map as int32 (m,) matching F, or None."""
    if tri_polygon is None:
        return None
    tri_polygon = index_array(tri_polygon, None, "tri_polygon")
    if tri_polygon.shape[0] != F.shape[0]:
        raise ValueError(f"tri_polygon has {tri_polygon.shape[0]} entries but F has {F.shape[0]} triangles")
    return tri_polygon
