# SPDX-License-Identifier: GPL-3.0-or-later
"""bpy-free helpers for Unwrap (any genus), shared by the Blender operator and the command line.

- the part of a mesh to unwrap (``select_region``): triangles of the chosen polygons with compact vertex indices;
- which mesh edges lie inside that part (``interior_edges``), so seams are read and written only there;
- per-loop UVs from ``genusmap.unwrap``'s per-corner UVs (``scatter_loop_uvs``, ``polygon_loop_uvs``);
- ``UnwrapSettings``: the user's choices (operator redo panel, command line) as ``genusmap.unwrap`` options;
- OBJ seams (``read_obj_seams``: the ``l`` lines ``genusmap cut`` writes) and the report lines.

Numpy only, no per-element Python loops, and no bpy, so plain Python can test it.
"""

from dataclasses import dataclass

import numpy as np

from . import seams as seam_tools
from .core import api
from .core import report as reporting

DEFAULT_MAX_CONES = 12  # per chart, when cone seams are on


@dataclass
class UnwrapSettings:
    """What the user chose, in the operator's and the command line's terms."""

    method: str = "auto"  # one of api.UNWRAP_METHODS
    iterations: int = 30  # most refinement iterations (auto)
    keep_holes: bool = True  # automatic seams: holes stay holes inside the charts
    angle_weight: float = 0.0  # auto: weight of the conformal energy in the refinement
    cone_seams: bool = True  # cut to the points a conformal map would stretch most (also on top of given seams)
    max_stretch: float = 4.0  # cone seams until the predicted length scale stays within [1/x, x]
    target_distortion: float = 4.4  # auto: stop refining at this symmetric Dirichlet energy (4: isometric; 0: never)

    def api_options(self):
        """Keyword arguments of ``genusmap.unwrap`` (all but the mesh, seams, packing and progress)."""
        return dict(method=str(self.method), iterations=int(self.iterations), fill_holes=bool(self.keep_holes),
                    conformal_weight=float(self.angle_weight),
                    max_cones=DEFAULT_MAX_CONES if self.cone_seams else 0, max_scale=float(self.max_stretch),
                    target_energy=float(self.target_distortion))


@dataclass
class Region:
    """The triangles to unwrap, as a mesh of their own (the dtype contract of the native module)."""

    vertices: np.ndarray  # (n', 3) float64 positions of the used vertices
    triangles: np.ndarray  # (m', 3) int32 local vertex indices
    tri_polygon: np.ndarray  # (m',) int32 local polygon index of each triangle
    vertex_of: np.ndarray  # (n',) int64 mesh vertex of each local vertex
    triangle_of: np.ndarray  # (m',) int64 mesh triangle of each local triangle

    def local_pairs(self, pairs, vertex_count):
        """Mesh vertex pairs (k, 2) -> local vertex pairs. Every vertex must be one of the region's."""
        local = np.full(vertex_count, -1, dtype=np.int64)
        local[self.vertex_of] = np.arange(len(self.vertex_of))
        mapped = local[np.asarray(pairs, dtype=np.int64).reshape(-1, 2)]
        if (mapped < 0).any():
            raise ValueError("a seam touches a vertex outside the faces being unwrapped")
        return mapped.astype(np.int32)

    def mesh_pairs(self, pairs):
        """Local vertex pairs (k, 2) (e.g. ``unwrap(...)["seams"]``) -> mesh vertex pairs."""
        return self.vertex_of[np.asarray(pairs, dtype=np.int64).reshape(-1, 2)]


def select_region(V, F, tri_polygon, polygon_mask):
    """The triangles of the polygons where ``polygon_mask`` is True, with compact vertex and polygon indices.

    ``V`` (n, 3), ``F`` (m, 3) triangles, ``tri_polygon`` (m,) polygon of each triangle, ``polygon_mask`` (P,) bool.
    """
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    tri_polygon = np.asarray(tri_polygon, dtype=np.int64)
    triangle_of = np.flatnonzero(np.asarray(polygon_mask, dtype=bool)[tri_polygon])
    chosen = F[triangle_of]
    vertex_of, local = np.unique(chosen, return_inverse=True)
    _, local_polygon = np.unique(tri_polygon[triangle_of], return_inverse=True)
    return Region(
        vertices=np.ascontiguousarray(np.asarray(V, dtype=np.float64)[vertex_of]),
        triangles=local.reshape(-1, 3).astype(np.int32),
        tri_polygon=local_polygon.reshape(-1).astype(np.int32),
        vertex_of=vertex_of.astype(np.int64),
        triangle_of=triangle_of.astype(np.int64),
    )


def triangle_edge_indices(edge_vertices, F, vertex_count):
    """(m, 3) index into ``edge_vertices`` of each triangle side (side c runs from corner c to corner c+1),
    -1 for sides that are no mesh edge (the diagonals that triangulate a polygon)."""
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    sides = np.stack([F, np.roll(F, -1, axis=1)], axis=2).reshape(-1, 2)
    keys = seam_tools.edge_keys(edge_vertices, vertex_count)
    if len(keys) == 0:
        return np.full(F.shape, -1, dtype=np.int64)
    order = np.argsort(keys, kind="stable")
    wanted = seam_tools.edge_keys(sides, vertex_count)
    position = np.minimum(np.searchsorted(keys[order], wanted), len(keys) - 1)
    found = keys[order][position] == wanted
    return np.where(found, order[position], -1).reshape(F.shape)


def interior_edges(edge_vertices, F, vertex_count, triangle_mask):
    """(E,) bool: mesh edges with at least two faces, all of them among the unwrapped triangles.

    These are the edges whose seam flag belongs to the unwrap: it reads the seams there and marks its own there.
    Each polygon side lies in exactly one of the polygon's triangles, so counting triangle sides counts polygons.
    """
    sides = triangle_edge_indices(edge_vertices, F, vertex_count)
    edge_count = len(edge_vertices)
    mask = np.broadcast_to(np.asarray(triangle_mask, dtype=bool)[:, None], sides.shape)
    real = sides >= 0
    total = np.bincount(sides[real], minlength=edge_count)
    inside = np.bincount(sides[real & mask], minlength=edge_count)
    return (total >= 2) & (inside == total)


def seam_flags(previous, interior, seam_edges):
    """``use_seam`` after the unwrap: inside the unwrapped faces exactly the seams used, elsewhere unchanged."""
    flags = np.asarray(previous, dtype=bool).copy()
    flags[np.asarray(interior, dtype=bool)] = False
    flags[np.asarray(seam_edges, dtype=np.int64)] = True
    return flags


def scatter_loop_uvs(previous, tri_loops, uv):
    """Per-loop UVs (L, 2) float32: ``previous`` with the loops of ``tri_loops`` (m', 3) set from ``uv`` (m', 3, 2).

    A polygon's triangles share its loops; every triangle of a polygon lies in one chart, so they agree.
    """
    result = np.array(previous, dtype=np.float32, copy=True).reshape(-1, 2)
    result[np.asarray(tri_loops, dtype=np.int64).reshape(-1)] = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    return result


def _polygon_corner_keys(loop_vertices, polygon_sizes, F, tri_polygon):
    """One int64 key per (polygon, vertex) pair: ``(loop_keys (L,), corner_keys (3m,))`` for the polygons' loops and
    for the triangles' corners, equal where a triangle corner is that polygon's loop at that vertex."""
    loop_vertices = np.asarray(loop_vertices, dtype=np.int64)
    sizes = np.asarray(polygon_sizes, dtype=np.int64)
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    span = np.int64(max(int(loop_vertices.max(initial=-1)), int(F.max(initial=-1))) + 1)
    loop_keys = np.repeat(np.arange(len(sizes), dtype=np.int64), sizes) * span + loop_vertices
    corner_keys = (np.asarray(tri_polygon, dtype=np.int64)[:, None] * span + F).reshape(-1)
    return loop_keys, corner_keys


def polygon_loop_uvs(loop_vertices, polygon_sizes, F, tri_polygon, uv):
    """Per-loop UVs (L, 2) float64 of polygons given as ``loop_vertices`` + ``polygon_sizes`` (a file's faces),
    from per-corner UVs ``uv`` (m, 3, 2) of their triangles ``F`` / ``tri_polygon``.

    Each polygon corner takes the UV of a triangle corner of the same polygon at the same vertex (the file
    reader's triangulation is not assumed). Returns ``(loop_uv, missing)``: ``missing`` (L,) bool marks corners no
    triangle covers (their UV is 0).
    """
    loop_keys, corner_keys = _polygon_corner_keys(loop_vertices, polygon_sizes, F, tri_polygon)
    order = np.argsort(corner_keys, kind="stable")
    loop_uv = np.zeros((len(loop_keys), 2), dtype=np.float64)
    if len(order) == 0:
        return loop_uv, np.ones(len(loop_keys), dtype=bool)
    position = np.minimum(np.searchsorted(corner_keys[order], loop_keys), len(order) - 1)
    found = corner_keys[order][position] == loop_keys
    flat_uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    loop_uv[found] = flat_uv[order[position[found]]]
    return loop_uv, ~found


def loop_corner_uvs(tri_loops, loop_uv):
    """Per-corner UVs (m, 3, 2) float64 of triangles whose corners are the loops ``tri_loops`` (m, 3), read from
    per-loop UVs ``loop_uv`` (L, 2) (e.g. a Blender UV layer read back with ``foreach_get``)."""
    loop_uv = np.asarray(loop_uv).reshape(-1, 2)
    return loop_uv[np.asarray(tri_loops, dtype=np.int64).reshape(-1, 3)].astype(np.float64)


def polygon_corner_uvs(loop_vertices, polygon_sizes, F, tri_polygon, loop_uv):
    """Per-corner UVs (m, 3, 2) float64 of the triangles ``F`` / ``tri_polygon`` of polygons given as
    ``loop_vertices`` + ``polygon_sizes``, from the polygons' per-loop UVs ``loop_uv`` (L, 2) (what an OBJ's ``vt``
    lines hold): each triangle corner takes the UV of its polygon's loop at the same vertex (the inverse of
    ``polygon_loop_uvs``). Raises ValueError if a triangle corner is no corner of its polygon."""
    loop_keys, corner_keys = _polygon_corner_keys(loop_vertices, polygon_sizes, F, tri_polygon)
    order = np.argsort(loop_keys, kind="stable")
    if len(order) == 0:
        if len(corner_keys):
            raise ValueError("the triangles have corners but the polygons have no loops")
        return np.zeros((0, 3, 2), dtype=np.float64)
    position = np.minimum(np.searchsorted(loop_keys[order], corner_keys), len(order) - 1)
    found = loop_keys[order][position] == corner_keys
    if not found.all():
        first = int(np.flatnonzero(~found)[0])
        raise ValueError(f"corner {first % 3} of triangle {first // 3} is no corner of its polygon")
    uv = np.asarray(loop_uv).reshape(-1, 2)[order[position]]
    return uv.astype(np.float64).reshape(-1, 3, 2)


def folded_triangles(V, F, uv, chart):
    """(m,) bool: triangles of a chart (``chart`` >= 0) with a 3D area whose UV triangle is flipped or collapsed,
    by ``uv_metrics``'s rule: signed UV area, each chart scaled to its 3D area, at most 1e-14 times the 3D area."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64).reshape(-1, 3)
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 3, 2)
    chart = np.asarray(chart, dtype=np.int64).reshape(-1)
    p = V[F]
    area3 = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    signed = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    signed = np.where(np.isfinite(signed), signed, 0.0)
    used = (chart >= 0) & (area3 > 0.0)
    count = int(chart.max(initial=-1)) + 1
    chart3 = np.bincount(chart[used], weights=area3[used], minlength=count)
    chart2 = np.bincount(chart[used], weights=np.abs(signed[used]), minlength=count)
    scale2 = np.divide(chart3, chart2, out=np.ones(count), where=chart2 > 0.0)
    scaled = signed * scale2[np.maximum(chart, 0)]
    return used & ~(scaled > 1e-14 * area3)


STORAGE_FINDING = "folded_by_storage"
MEASURED_KEYS = ("triangles", "flipped", "degenerate", "quasi_conformal_mean", "quasi_conformal_max",
                 "symmetric_dirichlet", "l2_stretch", "area")


def measure_stored_uvs(result, V, F, stored_uv, polygon_of=None):
    """``genusmap.unwrap``'s ``result`` re-measured on the UVs as they were finally stored (after packing, at the
    stored precision, e.g. float32 in Blender): a new dict, the input left as it was.

    ``V`` (n, 3), ``F`` (m, 3) the mesh ``result`` was computed for; ``stored_uv`` (m, 3, 2) the stored UV of each
    corner (``loop_corner_uvs`` / ``polygon_corner_uvs``); ``polygon_of`` (m,) optional: the user's polygon of each
    triangle, to name it in the warning.

    ``metrics``: flipped (flipped or collapsed, as ``uv_metrics`` counts them) and the distortion terms measured
    with ``uv_metrics`` on the stored UVs; overlaps, charts, seam length and packing efficiency stay as computed.
    ``computed_metrics``: the metrics the computation returned (kept when ``result`` was measured before, so
    measuring again gives the same). Each chart's ``flipped`` is recounted on the stored
    UVs. Triangles that were fine as computed but are flipped or collapsed as stored add a ``folded_by_storage``
    warning ("N triangles flipped or collapsed by packing/float32 storage").
    """
    stored_uv = np.asarray(stored_uv, dtype=np.float64).reshape(-1, 3, 2)
    F = np.asarray(F, dtype=np.int32).reshape(-1, 3)
    if stored_uv.shape[0] != len(F):
        raise ValueError(f"stored UVs for {stored_uv.shape[0]} triangles, but the mesh has {len(F)}")
    if not np.isfinite(stored_uv).all():
        bad = int(np.flatnonzero(~np.isfinite(stored_uv).reshape(len(F), -1).all(axis=1))[0])
        raise ValueError(f"the stored UV of triangle {bad} is not finite")
    chart = np.asarray(result["chart"], dtype=np.int64).reshape(-1)
    computed_uv = np.asarray(result["uv"], dtype=np.float64).reshape(-1, 3, 2)
    orientation = _computed_orientation(result, V, F, computed_uv, chart)
    oriented, stored_oriented, computed_oriented = (_reversed_where(orientation, a)
                                                    for a in (F, stored_uv, computed_uv))
    mapped = chart >= 0

    measured = api.uv_metrics(V, oriented[mapped], stored_oriented[mapped], overlaps=False)
    folded_stored = folded_triangles(V, oriented, stored_oriented, chart)
    folded_computed = folded_triangles(V, oriented, computed_oriented, chart)
    computed = dict(result.get("computed_metrics", result.get("metrics", {})))  # measuring again: the same
    new = dict(result)
    new["computed_metrics"] = computed
    metrics = dict(computed)
    metrics.update((key, measured[key]) for key in MEASURED_KEYS)
    new["metrics"] = metrics
    per_chart = np.bincount(chart[folded_stored], minlength=len(result.get("charts", [])))
    new["charts"] = [dict(c, flipped=int(per_chart[c["index"]]) if 0 <= c["index"] < len(per_chart) else
                          c.get("flipped", 0)) for c in result.get("charts", [])]
    by_storage = np.flatnonzero(folded_stored & ~folded_computed)
    warnings = [w for w in result.get("warnings", []) if w.get("kind") != STORAGE_FINDING]
    if len(by_storage):
        first = int(by_storage[0])
        where = (f"polygon {int(np.asarray(polygon_of)[first])}" if polygon_of is not None else f"triangle {first}")
        count = len(by_storage)
        warnings.append({"kind": STORAGE_FINDING, "count": count, "example": first,
                         "message": f"{count} triangle{'' if count == 1 else 's'} flipped or collapsed by "
                                    f"packing/float32 storage; first: {where}"})
    new["warnings"] = warnings
    return new


def _reversed_where(mask, corners):
    """A copy of the per-triangle corner array ``corners`` (m, 3, ...) with the triangles of ``mask`` reversed."""
    out = np.array(corners, copy=True)
    out[mask] = out[mask][:, [0, 2, 1]]
    return out


def _computed_orientation(result, V, F, computed_uv, chart):
    """(m,) bool: the input triangles the computed map runs clockwise by design, so that measuring them reversed
    reproduces the computation's own flip count. The map is of the surface as the repair oriented it, so these are
    the triangles the repair reversed (misoriented faces); should that not reproduce the count (a surface cut along
    an orientation clash and oriented piece by piece), the computed map's own clockwise triangles."""
    clockwise = _signed_areas(computed_uv) < 0.0
    if not clockwise.any():
        return clockwise
    expected = int(result.get("computed_metrics", result.get("metrics", {})).get("flipped", 0))
    repaired = reversed_triangles(V, F)
    for orientation in (repaired, clockwise):
        folded = folded_triangles(V, _reversed_where(orientation, F), _reversed_where(orientation, computed_uv), chart)
        if int(folded.sum()) == expected:
            return orientation
    return repaired


def reversed_triangles(V, F):
    """(m,) bool: input triangles whose orientation the mesh repair reverses to orient each component consistently
    (``cut_open``'s ``face_flipped``; triangles the repair drops are False)."""
    opened = api.cut_open(V, F, np.zeros((0, 2), dtype=np.int32))
    flipped = np.zeros(len(F), dtype=bool)
    flipped[np.asarray(opened["face_origin"], dtype=np.int64)] = np.asarray(opened["face_flipped"]) != 0
    return flipped


def _signed_areas(uv):
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def read_obj_seams(path):
    """Seams stored in an OBJ file as ``l`` line elements (what ``genusmap cut`` writes): (k, 2) int32 0-based
    vertex pairs, one per consecutive pair of a line's vertices. Negative indices count back from the vertices
    read so far, as in the OBJ format. Raises ValueError naming the line of a malformed element."""
    pairs, vertex_count = [], 0
    with open(path, errors="replace") as stream:
        for number, text in enumerate(stream, start=1):
            fields = text.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertex_count += 1
            elif fields[0] == "l":
                try:
                    indices = [int(field.split("/")[0]) for field in fields[1:]]
                except ValueError:
                    raise ValueError(f"{path}: line {number}: 'l' element with a non-integer index") from None
                indices = [index - 1 if index > 0 else vertex_count + index for index in indices]
                if any(index < 0 or index >= vertex_count for index in indices):
                    raise ValueError(f"{path}: line {number}: 'l' element uses a vertex that is not defined before it")
                pairs.extend(zip(indices[:-1], indices[1:]))
    return np.asarray(pairs, dtype=np.int32).reshape(-1, 2)


def seams_text(mode):
    return {"existing": "existing seams", "automatic": "automatic cut"}.get(mode, mode)


def unwrap_summary_line(result, name=None, seams_mode=None):
    """One line for the info bar / command line, e.g.
    'eight: 1 chart, 0 flipped, quasi-conformal mean 1.12 (max 2.3), symmetric Dirichlet 4.21, 97 seam edges'."""
    metrics = result.get("metrics", {})
    charts = int(metrics.get("charts", len(result.get("charts", []))))
    methods = sorted({str(chart.get("method")) for chart in result.get("charts", []) if chart.get("method")})
    text = (f"{charts} chart{'' if charts == 1 else 's'}, {int(metrics.get('flipped', 0))} flipped, "
            f"quasi-conformal mean {_number(metrics.get('quasi_conformal_mean'))} "
            f"(max {_number(metrics.get('quasi_conformal_max'))}), "
            f"symmetric Dirichlet {_number(metrics.get('symmetric_dirichlet'))}, "
            f"{len(result.get('seams', ()))} seam edges")
    if seams_mode:
        text += f" ({seams_text(seams_mode)}"
        added = len(result.get("added_seams", ()))
        text += f", {added} added)" if seams_mode == "existing" else ")"
    cones = sum(int(chart.get("cones", 0)) for chart in result.get("charts", []))
    if cones:
        text += f"; {cones} cone{'' if cones == 1 else 's'} cut to the boundary"
    if methods:
        text += "; method " + ", ".join(methods)
    return f"{name}: {text}" if name else text


def unwrap_details(result, name):
    """[(level, text)] of Unwrap's own findings: flipped or overlapping charts and charts that are not disks."""
    details = []
    for chart in result.get("charts", []):
        where = f"{name}: chart {chart.get('index')}"
        if int(chart.get("flipped", 0)):
            details.append(("WARNING", f"{where}: {chart.get('flipped')} flipped triangle(s)"))
        if int(chart.get("overlaps", 0)):
            details.append(("WARNING", f"{where}: {chart.get('overlaps')} overlapping triangle pair(s)"))
        if not chart.get("disk", True):
            details.append(("WARNING", f"{where}: not cut open into a disk"))
    return details


def unwrap_report_lines(result, name, seams_mode=None):
    """The report of one unwrapped mesh (``core.report.report_lines``): the summary line, the chart findings, the
    repairs and warnings."""
    return reporting.report_lines(unwrap_summary_line(result, name=name, seams_mode=seams_mode), result, name,
                                  unwrap_details(result, name))


def unwrap_messages(result, name):
    """``unwrap_report_lines`` without the summary line: [(level, text)] of the findings only."""
    return unwrap_report_lines(result, name)[1:]


def _number(value):
    return "n/a" if value is None else f"{float(value):.4g}"


def unit_scaled_uvs(loop_uvs):
    """Per-loop UV arrays of charts that are packed together, divided by one common factor so that the largest
    |coordinate| among them is 1 (a new list; arrays without finite non-zero values are returned as they are).

    Unpacked charts are in the units of the mesh (UV area = 3D area); Blender stores UVs in float32 and its packer
    rescales them anyway, so a mesh of 1e80 or 1e-45 units would overflow or vanish in float32 before packing.
    One factor for all keeps the charts' relative sizes (one texel density)."""
    arrays = [np.asarray(uv, dtype=np.float64) for uv in loop_uvs]
    finite = [np.abs(uv[np.isfinite(uv)]) for uv in arrays]
    extent = max((float(values.max()) for values in finite if values.size), default=0.0)
    if not extent > 0.0 or not np.isfinite(extent):
        return arrays
    return [uv / extent for uv in arrays]
