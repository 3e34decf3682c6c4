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
    "Cancelled",
    "__version__",
    "analyze",
    "cut_handles",
    "cut_open",
    "format_report",
    "genus_n_sphere",
    "morph",
    "native_available",
    "native_error",
    "read_mesh",
    "read_polygons",
    "remove_handles",
    "spherical_embedding",
    "summary_line",
    "unwrap",
    "uv_metrics",
]

MESH_EXTENSIONS = (".obj", ".off", ".ply", ".stl")
# The names each choice option accepts, read from the library's tables (native option_names()); empty when the native
# module did not load, in which case no operator or command that reads them is registered or run.
_OPTION_NAMES = module().option_names() if native_available() else {}
UNWRAP_METHODS = _OPTION_NAMES.get("method", ())
CUT_MODES = _OPTION_NAMES.get("mode", ())
JOIN_METHODS = _OPTION_NAMES.get("join", ())
BOUNDARY_SHAPES = _OPTION_NAMES.get("boundary", ())
BOUNDARY_SPACINGS = _OPTION_NAMES.get("spacing", ())
SPHERE_MODES = _OPTION_NAMES.get("sphere_mode", ())
SPHERE_HOLES = _OPTION_NAMES.get("holes", ())
# Ranges of the numeric options (the command line checks its options against the same numbers).
ITERATIONS_MAX = 100_000  # refinement iterations per chart
# Refinement iterations per chart by default: a chart that starts squeezed onto a circle (high genus, many holes) may
# need 40-60 to reach the target; most stop far sooner, at the target energy or when an iteration gains little.
ITERATIONS_DEFAULT = 100
MAX_CONES_MAX = 10_000  # distortion cones per chart
BALANCE_STEPS_MAX = 1_000  # conjugate-gradient steps of the boundary scale
MARGIN_MAX = 0.25  # packing gap, a fraction of the unit square (below this)
CONFORMAL_WEIGHT_MAX = 1e6  # weight of the conformal energy (the add-on suggests 10-1000)
SPHERE_SWEEPS_MAX = 100_000  # refinement sweeps of a sphere map


class Cancelled(Exception):
    """A long computation was cancelled by its progress callback (nothing was returned or changed)."""


def read_polygons(path):
    """Read a mesh file's polygons exactly as stored (.obj .off .ply ascii/binary .stl ascii/binary).

    Returns ``(V, loop_vertices, polygon_sizes)``: float64 (n,3) positions, int32 (L,) vertex indices of all polygons
    one after another, int32 (P,) polygon sizes. Non-manifold or misoriented faces are kept (``analyze`` repairs and
    reports them). Positions are the file's coordinates exactly, as float64. Raises FileNotFoundError for a missing
    file and ValueError for a directory or an unreadable file (the message names the file and the line or element).
    """
    path = os.fspath(path)
    if os.path.isdir(path):
        raise ValueError(f"'{path}' is a directory, not a mesh file")
    if not os.path.exists(path):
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
    zero_area_tolerance : a face is zero-area when its area < tolerance * (its longest edge)^2 (collinear or
        coincident vertices; a vertex far from the rest changes no other face's test).

    Returns a dict: ``vertices, edges, faces`` (of the triangles), with ``tri_polygon`` also ``polygons`` and
    ``polygon_edges`` (the user's polygons and their edges, leaving out the diagonals inside a polygon; vertices -
    polygon_edges + polygons is the same Euler characteristic), ``euler_characteristic, genus`` (sum over orientable
    components), ``boundary_loops, orientable, closed, components`` (list of dicts with ``index, vertices, edges,
    faces, [polygons, polygon_edges], euler_characteristic, boundary_loops, boundary_loop_vertices`` (input vertex
    indices),
    ``genus`` (None if non-orientable), ``crosscaps`` (None if orientable), ``orientable, closed``), ``repairs`` and
    ``warnings`` (lists of dicts with ``kind, count, example, message``) and ``timings`` (stage -> seconds).
    The input arrays are never modified. Bad input raises ValueError naming the first offending vertex or face.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    tri_polygon = arrays.triangle_polygons(tri_polygon, F, len(V))
    weld = arrays.bool_option("weld", weld)
    strict = arrays.bool_option("strict", strict)
    distance = -1.0 if weld_distance is None else arrays.float_option("weld_distance", weld_distance, lo=0.0,
                                                                        lo_open=True)
    zero_area_tolerance = arrays.float_option("zero_area_tolerance", zero_area_tolerance, lo=0.0, hi=1.0)
    return module().analyze(V, F, weld, distance, strict, zero_area_tolerance, tri_polygon)


def cut_handles(V, F, tri_polygon=None, mode="lee", join="geodesic", handles_only=False, smoothing=True, weld=False,
                tree_cotree=False, prefer_tunnels=False):
    """Find and cut the handles of every component, then open it into one disk.

    Per component: a harmonic field between the two farthest vertices (Lee et al.), its exact Reeb graph, one loop per
    Reeb cycle (``mode="lee"``: Lee's node-to-node shortest paths; ``"paragraph"``: Para-Graph's meridian contours),
    min-cut smoothing of each loop (``smoothing``), then the boundaries are linked into one (``join="geodesic"``).
    The cut-open component is verified to be a disk (chi = 1, one boundary); if not, the tree-cotree cut graph is
    used instead (``tree_cotree=True`` forces it). ``handles_only`` cuts only the g loops. ``prefer_tunnels`` tries,
    per Reeb cycle, the tunnel loops (around a hole through the solid, whose cap closes the hole) before the
    handle-type ones (around the solid part).

    ``tri_polygon`` (m,) maps triangles to the user's polygons: seams then never use triangulation diagonals.

    Returns a dict: ``seams`` int32 (k,2) input vertex pairs (mesh edges), ``loops`` (list of dicts ``vertices, kind``
    ("handle" | "tunnel" | "unknown"), ``length, component, smoothed``), ``components`` (list of dicts ``index, genus,
    boundary_loops, method`` ("reeb" | "reeb+tree-cotree" | "tree-cotree" | "already-disk" | "single-cut" | "skipped"),
    ``loops, reeb_loops, cotree_loops`` (loops the Reeb cycles did not give, drawn from a tree-cotree decomposition),
    ``critical_points, disk, reason``), ``seam_length``, ``repairs``, ``warnings``, ``timings``. Lengths are in the
    units of V. Non-orientable components and components of zero area (collinear or coincident vertices) are skipped
    (method "skipped", reason given, and a warning).
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    tri_polygon = arrays.triangle_polygons(tri_polygon, F, len(V))
    mode = arrays.choice_option("mode", mode, CUT_MODES)
    join = arrays.choice_option("join", join, JOIN_METHODS)
    handles_only, smoothing, weld, tree_cotree, prefer_tunnels = (arrays.bool_option(name, value) for name, value in (
        ("handles_only", handles_only), ("smoothing", smoothing), ("weld", weld), ("tree_cotree", tree_cotree),
        ("prefer_tunnels", prefer_tunnels)))
    result = module().cut_handles(V, F, tri_polygon, weld, mode=mode, join=join, handles_only=handles_only,
                                  smoothing=smoothing, tree_cotree=tree_cotree, prefer_tunnels=prefer_tunnels)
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
    seams = arrays.vertex_pairs(seams, len(V), "seams")
    result = module().cut_open(V, F, seams, arrays.bool_option("weld", weld))
    for key in ("F", "vertex_origin", "face_origin", "face_flipped"):
        result[key] = np.ascontiguousarray(result[key], dtype=np.int32)
    return result


def unwrap(V, F, seams=None, method="auto", tri_polygon=None, boundary="circle", spacing="arc_length",
           iterations=ITERATIONS_DEFAULT, pack=True, margin=0.01, weld=False, mode="lee", join="geodesic",
           prevent_overlap=True, tolerance=1e-3, conformal_weight=0.0, fill_holes=True, max_cones=12, max_scale=4.0,
           target_energy=4.4, balance_steps=3, progress=None):
    """UV-unwrap a triangle mesh of any genus into bijective disk charts.

    Charts: with ``seams=None`` every component is cut into one disk by ``cut_handles`` (``mode``, ``join`` as there);
    with ``seams`` ((k,2) input vertex pairs, mesh edges) the charts they define are used and handle cuts are added only
    inside charts that are not yet disks. Every chart is verified to be a disk (chi = 1, one boundary loop) — with
    ``fill_holes`` (automatic seams only), a disk apart from the mesh's own holes: every hole but the longest of its
    component stays a hole inside its chart (closed by a virtual cone for the cut and the map, which keeps the hole
    from folding over the chart) instead of being linked to the others by seams; ``fill_holes=False`` links them all
    (``join="parameter"``: Para-Graph's straight cuts in the parameter domain).

    Methods per chart:
      * ``"auto"`` (default): a verified bijective start refined by SLIM iterations on the symmetric Dirichlet
        energy with a free boundary; the line search never lets a triangle flip and, with ``prevent_overlap``, never
        lets the boundary cross itself, so the chart stays bijective. Distortion cones are first placed where the
        conformal map would scale lengths by more than ``max_scale`` and cut to the chart's boundary
        (``cone_seams``), until no part is predicted beyond it (at most ``max_cones`` per chart); a cone set is kept
        only if the cut chart's conformal map is bijective, else the next candidate is tried. Cones are added on top
        of given ``seams`` too (e.g. those of ``cut_handles``); ``max_cones=0`` keeps the charts exactly as the
        seams (and any handle cuts) make them. A chart the refinement leaves above ``target_energy`` takes cones
        again under stricter limits (the square root of ``max_scale``, then of that, down to 1.03), each kept if it
        maps lower and bijectively, until one reaches the target (a closed shape cut open by a short slit, such as a
        CAD cylinder, is predicted to stretch little and does not). A chart that still stays above
        ``target_energy`` is named in a ``above_target_energy`` warning with the value it reached. The
        start is boundary first flattening whose boundary scale is chosen by ``balance_steps`` conjugate-gradient
        steps to even out the area scale (0: the boundary lengths kept), or a map onto a circle when that is lower
        in energy or BFF folds. The refinement stops once a chart's energy is at most ``target_energy`` (4 is an
        isometry; 0 refines to convergence, at most ``iterations``: until an iteration removes less than
        ``tolerance`` of the energy left above the isometric 4). ``conformal_weight`` > 0 adds that times the
        conformal (MIPS) energy, trading area for angle preservation.
      * ``"tutte"``, ``"mvc"``, ``"harmonic"``: fixed convex boundary (``boundary`` "circle" | "square", ``spacing``
        "arc_length" | "uniform"), uniform / Floater mean-value / cotangent weights; bijective.
      * ``"conformal"``: spectral conformal map (LSCM's energy, no pins), free boundary; ``"bff"``: boundary first
        flattening with the boundary lengths kept. Not guaranteed flip-free: the metrics say.

    ``pack`` places the charts in the unit square (simple native shelf packer, ``margin`` gap); with ``pack=False``
    every chart keeps UV area = 3D area in the units of V (one texel density), e.g. for Blender's own packer.
    ``progress(fraction, stage)`` is called now and then; returning False raises ``Cancelled``.

    Returns a dict: ``uv`` float64 (m,3,2) per input triangle corner (counter-clockwise in the repaired orientation: a
    face the repair flipped, listed under ``repairs``, turns clockwise in its input winding), ``chart`` int32 (m,) (-1:
    triangle dropped by the repair or in a chart that could not be mapped), ``seams`` int32 (k,2) every seam used: the
    user's, ``added_seams`` (those the handle cut added) and ``repair_seams`` (edges the repair cut open: where a
    non-orientable strip's orientation clashes, split non-manifold edges), ``charts`` (per chart: ``index, faces,
    method, iterations, initial_energy, disk, note`` and its metrics), ``metrics`` (``flipped, degenerate, overlaps,
    overlaps_capped, quasi_conformal_mean, quasi_conformal_max, symmetric_dirichlet, l2_stretch, area`` (in the units of
    V), ``charts, triangles, seam_length`` (/ sqrt(area)), ``packing_efficiency``; as ``uv_metrics``), ``cut`` (per
    component of the handle cut, as ``cut_handles``'s ``components``), ``repairs``, ``warnings``, ``timings``. Bad input
    raises ValueError naming the face, vertex or seam; so does a mesh with no surface (every vertex at one point, every
    face of zero area). A component of zero area beside others is left unmapped (chart -1) with a ``chart_zero_area``
    warning naming it and its faces. The result never holds a non-finite UV, and does not depend on the mesh's scale or
    position: the computation runs on the mesh moved and scaled to a unit bounding-box diagonal. The UVs are measured as
    computed (float64); ``genusmap.uvmaps.measure_stored_uvs`` measures them again as stored (e.g. float32).
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    tri_polygon = arrays.triangle_polygons(tri_polygon, F, len(V))
    if seams is not None:  # None: automatic seams
        seams = arrays.vertex_pairs(seams, len(V), "seams")
    method = arrays.choice_option("method", method, UNWRAP_METHODS)
    boundary = arrays.choice_option("boundary", boundary, BOUNDARY_SHAPES)
    spacing = arrays.choice_option("spacing", spacing, BOUNDARY_SPACINGS)
    mode = arrays.choice_option("mode", mode, CUT_MODES)
    join = arrays.choice_option("join", join, JOIN_METHODS)
    iterations = arrays.int_option("iterations", iterations, 0, ITERATIONS_MAX)
    max_cones = arrays.int_option("max_cones", max_cones, 0, MAX_CONES_MAX)
    balance_steps = arrays.int_option("balance_steps", balance_steps, 0, BALANCE_STEPS_MAX)
    margin = arrays.float_option("margin", margin, 0.0, MARGIN_MAX, hi_open=True)
    tolerance = arrays.float_option("tolerance", tolerance, 0.0, 1.0)
    conformal_weight = arrays.float_option("conformal_weight", conformal_weight, 0.0, CONFORMAL_WEIGHT_MAX)
    max_scale = arrays.float_option("max_scale", max_scale, lo=1.0)
    target_energy = arrays.float_option("target_energy", target_energy, lo=0.0)
    pack, weld, prevent_overlap, fill_holes = (arrays.bool_option(name, value) for name, value in (
        ("pack", pack), ("weld", weld), ("prevent_overlap", prevent_overlap), ("fill_holes", fill_holes)))
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable (fraction, stage) -> bool")
    native = module()
    try:
        result = native.unwrap(V, F, seams, tri_polygon, weld, progress, method=method, boundary=boundary,
                               spacing=spacing, iterations=iterations, pack=pack, margin=margin, mode=mode, join=join,
                               prevent_overlap=prevent_overlap, tolerance=tolerance,
                               conformal_weight=conformal_weight, fill_holes=fill_holes, max_cones=max_cones,
                               max_scale=max_scale, target_energy=target_energy, balance_steps=balance_steps)
    except native.Cancelled:
        raise Cancelled("unwrap was cancelled") from None
    result["uv"] = np.ascontiguousarray(result["uv"]).reshape(-1, 3, 2)
    result["chart"] = np.ascontiguousarray(result["chart"], dtype=np.int32)
    for key in ("seams", "added_seams", "repair_seams", "cone_seams"):
        result[key] = np.ascontiguousarray(result[key], dtype=np.int32).reshape(-1, 2)
    return result


def uv_metrics(V, F, uv, overlaps=True):
    """Distortion of any per-corner UV map ``uv`` (m,3,2) of triangles ``F``, with genusmap's metric (DESIGN.md).

    Charts are found from shared UV corners; each chart is scaled so its UV area equals its 3D area. Returns a dict:
    ``flipped`` (det J <= 0, degenerate triangles included), ``degenerate`` (triangles whose UV area is at most 1e-14
    of their 3D area after that scaling: collapsed to a point or a segment), ``overlaps`` (pairs of triangles of one
    chart whose interiors intersect; skipped with ``overlaps=False``), ``overlaps_capped``, ``quasi_conformal_mean,
    quasi_conformal_max, symmetric_dirichlet, l2_stretch`` (area-weighted, a flipped triangle measured as its mirror
    image; a degenerate triangle is infinitely distorted, so any degenerate triangle makes all four ``inf``),
    ``area`` (3D, in the units of V), ``charts, triangles``. Nothing depends on the scale of the UVs or of V (both
    are brought to a unit frame first): UVs times 1e300 or 1e-300 measure as the originals. Non-finite UVs raise
    ValueError.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    overlaps = arrays.bool_option("overlaps", overlaps)
    uv = np.ascontiguousarray(np.asarray(uv, dtype=np.float64))
    if uv.shape not in ((len(F), 3, 2), (len(F), 6)):
        raise ValueError(f"uv must have shape ({len(F)}, 3, 2), got {uv.shape}")
    if not np.all(np.isfinite(uv)):
        bad = int(np.argwhere(~np.isfinite(uv.reshape(-1, 6)))[0][0])
        raise ValueError(f"uv of triangle {bad} is not finite")
    metrics = module().uv_metrics(V, F, uv.reshape(-1, 6), overlaps)
    if len(F) and metrics["triangles"] == 0:
        # every triangle has zero area in 3D: there is no surface to measure a map of
        raise ValueError(f"none of the {len(F)} triangles has a non-zero area in 3D (their vertices are collinear or "
                         "coincide), so no map of them can be measured")
    return metrics


def spherical_embedding(V, F, mode="conformal", holes="fill", iterations=None, tolerance=1e-4, weld=False,
                        progress=None):
    """Map every component of a genus-0 mesh onto its own unit sphere, bijectively, with a certificate.

    Per component: holes closed by a cone for the map (``holes="fill"``, reported under ``repairs``) or the call
    refused (``holes="refuse"``); a start that cannot fold in the plane (the mesh punctured at one vertex star, mapped
    harmonically onto a disk and wrapped onto the sphere by inverse stereographic projection; for a long shape whose
    ends that conformal start would crowd below double precision, an annulus between its two farthest vertices mapped
    onto a cylinder and spread over the sphere by equal-area latitudes); the Mobius normalisation that puts the
    surface's area centre at the sphere's centre; then a refinement that never lets a triangle flip, on the
    conformal energy (``mode="conformal"``) or the symmetric Dirichlet energy (``mode="area_balanced"``: angle traded
    for area): first up to 100 steps that move every vertex together (the energy's gradient smoothed by the
    surface's Laplacian: what a start gets wrong over the whole surface, such as the shear a puncture leaves on an
    elongated shape, goes in tens of steps; in conformal mode kept only if it lowers the quasi-conformal mean), then
    sweeps that move one vertex at a time. ``iterations`` caps those sweeps (None: 10 conformal, 300 area-balanced;
    0: the start as it is, with no refinement at all); a sweep that lowers the energy by less than ``tolerance`` ends
    them.

    Every result is certified: every chordal triangle (the flat triangle through a face's three sphere points) is
    positively oriented against the outward normal and the signed spherical areas sum to 4 pi, so the map is a
    bijection; ``bijective`` says whether that holds for every component, and a component where it does not is
    named in a ``sphere_not_bijective`` warning; a certified conformal map whose mean quasi-conformal distortion
    stays above 10 (needle or sliver triangles, or a long thin shape crowded below float32) is named in a
    ``sphere_far_from_conformal`` warning with its distortion. Orientation follows the faces (as repaired: ``faces``).

    Returns a dict: ``positions`` float64 (n,3) on the unit sphere, one row per vertex of ``faces``; ``faces`` int32
    (m,3), the triangles the positions belong to; ``vertex_origin`` (n,) and ``face_origin`` (m,) the input vertex and
    triangle of each row; ``vertex_component`` (n,) the component (the sphere) of each row; ``input_numbering``: True
    when the repaired mesh has each input vertex exactly once (nothing split, welded or unused), and then ``positions``
    rows are ``V``'s rows and ``faces`` is ``F`` (less dropped faces, any misoriented face turned); ``bijective``;
    ``metrics`` (``triangles, flipped, quasi_conformal_mean, quasi_conformal_max, symmetric_dirichlet, l2_stretch,
    area_distortion``: DESIGN.md's terms on the chordal triangles scaled to the surface's area; area distortion is the
    area-weighted mean of max(s, 1/s), s a triangle's share of the sphere over its share of the surface); ``components``
    (per component ``index, vertices, faces, capped_holes, start`` (``conformal_disk``, ``circle_disk``, ``cylinder`` or
    ``progressive``), ``puncture`` (input vertex), ``steps`` (whole-surface), ``sweeps, initial_energy, energy,
    mobius_iterations, bijective, area_sum, min_det, radius_error, metrics``); ``repairs``, ``warnings``, ``timings``.
    ``progress(fraction, stage)`` is called now and then; returning False raises ``Cancelled``. Raises ValueError for
    bad arrays and for a component that is not genus 0 (its genus named), not orientable, of zero area, or with holes
    when ``holes="refuse"``.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    mode = arrays.choice_option("mode", mode, SPHERE_MODES)
    holes = arrays.choice_option("holes", holes, SPHERE_HOLES)
    iterations = -1 if iterations is None else arrays.int_option("iterations", iterations, 0, SPHERE_SWEEPS_MAX)
    tolerance = arrays.float_option("tolerance", tolerance, 0.0, 1.0)
    weld = arrays.bool_option("weld", weld)
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable (fraction, stage) -> bool")
    native = module()
    try:
        result = native.spherical_embedding(V, F, weld, progress, mode=mode, holes=holes, iterations=iterations,
                                            tolerance=tolerance)
    except native.Cancelled:
        raise Cancelled("spherical_embedding was cancelled") from None
    result["positions"] = np.ascontiguousarray(result["positions"]).reshape(-1, 3)
    for key in ("faces", "vertex_origin", "vertex_component", "face_origin"):
        result[key] = np.ascontiguousarray(result[key], dtype=np.int32)
    result["faces"] = result["faces"].reshape(-1, 3)
    return result


def remove_handles(V, F, prefer_tunnels=True, poisson=True, reconstruction=True, growth_steps=1.0, weld=False,
                   progress=None, holes="refuse"):
    """Remove every handle of a closed genus-n mesh (Lee et al.): a genus-0 positive mesh O and one closed genus-0
    negative mesh per handle, with S = (O ∪ union parts) − difference parts. ``holes="fill"`` closes the holes of a
    mesh with holes first, each by a cone (a fan to its rim's centroid; reported under ``repairs``) that stays on O,
    and S is the closed surface; ``"refuse"`` raises for them.

    Per component, in rounds: handle loops (tunnel loops first with ``prefer_tunnels``, min-cut smoothed); per loop a
    strip grown on both sides by the seed's growth distance (times ``growth_steps``) with its boundary smoothed; the
    strip removed and both boundaries closed by caps fitted by Poisson stitching (``poisson=False``: flat centroid
    fans). A part encloses air (``"difference"``: a tunnel's plug, filling the hole) or material (``"union"``: a cut
    tube), told by its signed volume. O and every part are checked: closed, manifold, genus 0, outward oriented, free
    of self-intersections (CGAL); caps that fail are lowered, and a handle whose caps still fail waits for the next
    round's loops (rounds cycle through tunnel or handle loops first, min-cut smoothed or not; after a cycle without
    progress loops may cross earlier caps, then caps follow the hole's outline or, last, are flat fans; after another
    a coarse component is midpoint-subdivided, reported as a repair; a component left with handles is done again, up
    to twice, with its vertices numbered otherwise, which gives its loops and strips other tie-breaks, and then once
    with fans for every cap). With ``reconstruction`` the Booleans (CGAL corefinement, exact constructions) are run
    and the result's genus and its sampled symmetric Hausdorff distance to S checked (at most 0.5% of the diagonal).

    Returns a dict: ``positive`` (V (n,3) float64, F (m,3) int32) in input units; ``negatives`` [(V, F), ...];
    ``kinds`` per negative (``"difference"`` or ``"union"``); ``handles`` per negative (``component, round, loop``
    (input vertices), ``loop_kind, kind, strip_faces, growth_distance, smoothed_faces, rim_vertices, cap_vertices,
    bulge, rim_dihedral, fan_rim_dihedral``: the mean angle in radians between surface and cap normals across the
    caps' rims, for these caps and for flat fans on the same rims; ``fan_caps``: the caps are flat centroid fans,
    which close a handle where no stitched cap keeps the pieces free of self-intersections (long coarse tunnels),
    named in a ``fan_caps`` warning); ``positive_origin`` (n,) and ``negative_origin``
    [(k,), ...]: the input vertex each piece vertex is (-1: a cap vertex); ``genus``; ``overlapping``: some part
    runs over the caps of an earlier round (where no loop off them was left), so S is O with the parts undone in
    reverse order rather than (O ∪ unions) − differences; ``boolean_order``: the negatives (indices) in the order
    their Booleans make S again (the unions, then the differences; with overlapping parts every part in reverse
    order of removal), the order the reconstruction check, the morph and Blender's modifiers use; ``welded_to`` (n,)
    per input vertex the input vertex it was welded into (itself without ``weld``): a welded copy is on the pieces
    as that vertex; ``reconstruction``
    (``computed, ok, error, genus, hausdorff, hausdorff_ratio``); ``repairs, warnings, timings`` (a face with
    collinear corners is mended by an edge flip, reported). Raises ValueError for bad arrays, a component with holes
    or one that is not orientable, a surface that intersects itself (naming two input faces that meet) and a
    degenerate face no flip mends (naming it); RuntimeError naming the component
    when some handle cannot be removed; ``Cancelled`` when ``progress`` returns False.
    """
    V = arrays.positions(V)
    F = arrays.faces(F)
    options = dict(prefer_tunnels=arrays.bool_option("prefer_tunnels", prefer_tunnels),
                   poisson=arrays.bool_option("poisson", poisson),
                   reconstruction=arrays.bool_option("reconstruction", reconstruction),
                   growth_steps=arrays.float_option("growth_steps", growth_steps, 0.0, 8.0),
                   fill_holes=arrays.choice_option("holes", holes, SPHERE_HOLES) == "fill")
    weld = arrays.bool_option("weld", weld)
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable (fraction, stage) -> bool")
    native = module()
    try:
        result = native.remove_handles(V, F, weld, progress, **options)
    except native.Cancelled:
        raise Cancelled("remove_handles was cancelled") from None

    def piece(pair):
        return (np.ascontiguousarray(pair[0], dtype=np.float64).reshape(-1, 3),
                np.ascontiguousarray(pair[1], dtype=np.int32).reshape(-1, 3))

    result["positive"] = piece(result["positive"])
    result["negatives"] = [piece(n) for n in result["negatives"]]
    result["positive_origin"] = np.ascontiguousarray(result["positive_origin"], dtype=np.int32)
    result["negative_origin"] = [np.ascontiguousarray(o, dtype=np.int32) for o in result["negative_origin"]]
    result["welded_to"] = np.ascontiguousarray(result["welded_to"], dtype=np.int32)
    return result


def genus_n_sphere(V, F, mode="conformal", iterations=None, weld=False, progress=None, holes="fill", **removal):
    """Spherical parameterization of a genus-n mesh by n + 1 spheres (Lee et al.): ``remove_handles`` (its keyword
    options pass through; ``holes="fill"`` closes a mesh's holes by cones first, reported, as spherical_embedding
    does; ``"refuse"`` raises for them), then ``spherical_embedding`` of the positive mesh and of every negative
    mesh, each certified on its own.

    Returns a dict: ``removal`` (the ``remove_handles`` result); ``spheres``: per piece (the positive first, then
    the negatives in order) the ``spherical_embedding`` result over that piece's (V, F); ``vertex_piece`` (n,) per
    input vertex the piece it is mapped on (0: the positive, i: negative i - 1; a vertex on a strip's rim lies on both
    and is given the positive; -1 for an input vertex no face uses) and ``positions`` (n,3) its position on that
    piece's unit sphere (a vertex welded into another, with ``weld``, is mapped as that one); ``bijective``: every
    piece's certificate holds.
    """
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable (fraction, stage) -> bool")

    def part(start, share):  # progress of one stage as its share of the whole
        if progress is None:
            return None
        return lambda fraction, stage: progress(start + share * fraction, stage)

    removed = remove_handles(V, F, weld=weld, progress=part(0.0, 0.5), holes=holes, **removal)
    pieces = [removed["positive"]] + list(removed["negatives"])
    origins = [removed["positive_origin"]] + list(removed["negative_origin"])
    total = sum(len(PF) for _, PF in pieces) or 1
    spheres, done = [], 0
    for PV, PF in pieces:
        spheres.append(spherical_embedding(PV, PF, mode=mode, iterations=iterations,
                                           progress=part(0.5 + 0.5 * done / total, 0.5 * len(PF) / total)))
        done += len(PF)
    n = len(arrays.positions(V))
    vertex_piece = np.full(n, -1, dtype=np.int32)
    positions = np.zeros((n, 3))
    for index, (origin, sphere) in enumerate(zip(origins, spheres)):
        rows = np.full(len(origin), -1, dtype=np.int64)
        rows[sphere["vertex_origin"]] = np.arange(len(sphere["vertex_origin"]))
        for local, vertex in enumerate(origin):
            if vertex >= 0 and vertex_piece[vertex] < 0 and rows[local] >= 0:
                vertex_piece[vertex] = index
                positions[vertex] = sphere["positions"][rows[local]]
    welded = removed["welded_to"]  # a vertex welded into another is mapped where that one is
    copies = np.flatnonzero(welded != np.arange(n))
    vertex_piece[copies] = vertex_piece[welded[copies]]
    positions[copies] = positions[welded[copies]]
    return {"removal": removed, "spheres": spheres, "vertex_piece": vertex_piece, "positions": positions,
            "bijective": all(s["bijective"] for s in spheres)}


from .morph import morph  # noqa: E402  (the morph pipeline stands on the functions above)
