"""The public Python API of genusmap (numpy arrays in, numpy arrays and plain dicts out).

Works in plain Python and inside Blender; nothing here imports bpy.
"""

import os
import warnings

import numpy as np

from . import arrays
from .native import module, native_available, native_error
from .report import format_report, summary_line
from .version import __version__

__all__ = [
    "__version__",
    "analyze",
    "format_report",
    "native_available",
    "native_error",
    "read_mesh",
    "read_polygons",
    "summary_line",
]

MESH_EXTENSIONS = (".obj", ".off", ".ply", ".stl")


def read_polygons(path):
    """Read a mesh file's polygons exactly as stored (.obj .off .ply ascii/binary .stl ascii/binary).

    Returns ``(V, loop_vertices, polygon_sizes)``: float64 (n,3) positions, int32 (L,) vertex indices of all polygons
    one after another, int32 (P,) polygon sizes. Non-manifold or misoriented faces are kept (``analyze`` repairs and
    reports them). Raises FileNotFoundError for a missing file and ValueError for an unreadable one.
    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no such mesh file: '{path}'")
    if not path.lower().endswith(MESH_EXTENSIONS):
        raise ValueError(f"'{path}' is not a mesh format genusmap reads ({' '.join(MESH_EXTENSIONS)})")
    V, loops, sizes = module().read_polygons(path)
    return np.ascontiguousarray(V), loops.astype(np.int32, copy=False), sizes.astype(np.int32, copy=False)


def read_mesh(path, polygons=False):
    """Read a mesh file as triangles: ``(V, F)``, or ``(V, F, tri_polygon)`` with ``polygons=True``.

    Polygons are fan-triangulated; ``tri_polygon[t]`` is the file polygon triangle ``t`` comes from.
    Polygons with fewer than three vertices make no triangle and are reported with a warning.
    """
    V, loops, sizes = read_polygons(path)
    F, tri_polygon, skipped, first = module().triangulate_polygons(loops, sizes)
    if skipped:
        warnings.warn(f"{path}: {skipped} polygon(s) with fewer than three vertices skipped (first: polygon {first})")
    F = F.astype(np.int32, copy=False)
    tri_polygon = tri_polygon.astype(np.int32, copy=False)
    return (V, F, tri_polygon) if polygons else (V, F)


def analyze(V, F, weld=False, weld_distance=None, tri_polygon=None, strict=False, zero_area_tolerance=1e-14):
    """Exact topology of a triangle mesh, per connected component, after validation and repair.

    Parameters
    ----------
    V : (n,3) float array of vertex positions.
    F : (m,3) int array of vertex indices.
    weld : merge vertices closer than ``weld_distance`` first (STL files store every triangle separately).
    weld_distance : merge radius; default 1e-6 times the bounding-box diagonal.
    tri_polygon : optional (m,) polygon index of each triangle, to count the user's polygons per component.
    strict : refuse (ValueError) instead of repairing faces that repeat a vertex, duplicate faces, zero-area faces
        and unreferenced vertices.
    zero_area_tolerance : a face is zero-area when its area < tolerance * (bounding-box diagonal)^2.

    Returns a dict: ``vertices, edges, faces, [polygons], euler_characteristic, genus`` (sum over orientable
    components), ``boundary_loops, orientable, closed, components`` (list of dicts with ``index, vertices, edges,
    faces, [polygons], euler_characteristic, boundary_loops, boundary_loop_vertices`` (input vertex indices),
    ``genus`` (None if non-orientable), ``crosscaps`` (None if orientable), ``orientable, closed``), ``repairs`` and
    ``warnings`` (lists of dicts with ``kind, count, example, message``) and ``timings`` (stage -> seconds).
    The input arrays are never modified. Bad input raises ValueError naming the first offending vertex or face.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    if tri_polygon is not None:
        tri_polygon = arrays.index_array(tri_polygon, None, "tri_polygon")
        if tri_polygon.shape[0] != F.shape[0]:
            raise ValueError(f"tri_polygon has {tri_polygon.shape[0]} entries but F has {F.shape[0]} triangles")
    distance = -1.0 if weld_distance is None else float(weld_distance)
    if weld and weld_distance is not None and not distance > 0:
        raise ValueError(f"weld_distance must be positive, got {weld_distance}")
    return module().analyze(V, F, bool(weld), distance, bool(strict), float(zero_area_tolerance), tri_polygon)
