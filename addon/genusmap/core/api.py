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
    "cut_handles",
    "cut_open",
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
    tri_polygon = arrays.triangle_polygons(tri_polygon, F)
    distance = -1.0 if weld_distance is None else float(weld_distance)
    if weld and weld_distance is not None and not distance > 0:
        raise ValueError(f"weld_distance must be positive, got {weld_distance}")
    return module().analyze(V, F, bool(weld), distance, bool(strict), float(zero_area_tolerance), tri_polygon)


def cut_handles(V, F, tri_polygon=None, mode="lee", join="geodesic", handles_only=False, smoothing=True, weld=False,
                tree_cotree=False):
    """Find and cut the handles of every component, then open it into one disk.

    Per component: a harmonic field between the two farthest vertices (Lee et al.), its exact Reeb graph, one loop per
    Reeb cycle (``mode="lee"``: Lee's node-to-node shortest paths; ``"paragraph"``: Para-Graph's meridian contours),
    min-cut smoothing of each loop (``smoothing``), then the boundaries are linked into one (``join="geodesic"``).
    The cut-open component is verified to be a disk (chi = 1, one boundary); if not, the tree-cotree cut graph is
    used instead (``tree_cotree=True`` forces it). ``handles_only`` cuts only the g loops.

    ``tri_polygon`` (m,) maps triangles to the user's polygons: seams then never use triangulation diagonals.

    Returns a dict: ``seams`` int32 (k,2) input vertex pairs (mesh edges), ``loops`` (list of dicts ``vertices,
    kind`` ("handle" | "tunnel" | "unknown"), ``length, component, smoothed``), ``components`` (list of dicts ``index,
    genus, boundary_loops, method`` ("reeb" | "reeb+tree-cotree" | "tree-cotree" | "already-disk" | "single-cut" | "skipped"), ``loops,
    reeb_loops, critical_points, disk, reason``), ``seam_length``, ``repairs``, ``warnings``, ``timings``.
    Non-orientable components are skipped (method "skipped", reason given, and a warning).
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    tri_polygon = arrays.triangle_polygons(tri_polygon, F)
    result = module().cut_handles(V, F, tri_polygon, str(mode), str(join), bool(handles_only), bool(smoothing),
                                  bool(weld), bool(tree_cotree))
    result["seams"] = np.ascontiguousarray(result["seams"], dtype=np.int32).reshape(-1, 2)
    return result


def cut_open(V, F, seams, weld=False):
    """The mesh cut open along ``seams`` ((k,2) input vertex pairs, e.g. ``cut_handles(...)["seams"]``).

    Returns a dict: ``V`` (n',3) and ``F`` (m',3) of the cut mesh (each seam vertex split into one copy per side),
    ``vertex_origin`` (n',) the input vertex each cut vertex copies, ``face_origin`` (m',) the input triangle of each
    row of F (degenerate or duplicate input triangles are left out), ``face_flipped`` (m',) 1 where the repaired
    orientation reverses the input triangle, and ``components``: per component of the cut mesh its
    ``euler_characteristic``, ``boundary_loops`` and ``disk`` (chi = 1 and one boundary loop).
    Raises ValueError if a seam is not an edge of the mesh.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    seams = arrays.index_array(np.asarray(seams).reshape(-1, 2), 2, "seams")
    result = module().cut_open(V, F, seams, bool(weld))
    for key in ("F", "vertex_origin", "face_origin", "face_flipped"):
        result[key] = np.ascontiguousarray(result[key], dtype=np.int32)
    return result
