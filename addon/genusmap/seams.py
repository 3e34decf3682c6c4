# SPDX-License-Identifier: GPL-3.0-or-later
"""bpy-free helpers for seams: vertex pairs from ``genusmap.cut_handles`` -> edge indices, and OBJ output
(with UVs for ``genusmap unwrap``).

Numpy only (no per-edge Python loops), so the Blender operator and the command line share them and plain Python
can test them.
"""

import numpy as np

from .core import report as reporting


def edge_keys(pairs, vertex_count):
    """One int64 key per undirected vertex pair: ``min * vertex_count + max``. ``pairs`` is (k, 2)."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    low = pairs.min(axis=1)
    high = pairs.max(axis=1)
    return low * np.int64(vertex_count) + high


def seam_edge_indices(edge_vertices, seams, vertex_count):
    """Indices into ``edge_vertices`` ((E, 2) vertex pairs of the mesh's edges) of the seam pairs ``seams`` (k, 2).

    Raises ValueError naming the first seam pair that is not an edge of the mesh (seams from ``cut_handles`` with
    ``tri_polygon`` always are; anything else means the seams and the mesh do not belong together).
    """
    seams = np.asarray(seams).reshape(-1, 2)
    if len(seams) == 0:
        return np.zeros(0, dtype=np.int64)
    if seams.min() < 0 or seams.max() >= vertex_count:
        bad = int(np.flatnonzero((seams < 0).any(axis=1) | (seams >= vertex_count).any(axis=1))[0])
        raise ValueError(f"seam {bad} ({seams[bad, 0]}, {seams[bad, 1]}) uses a vertex outside the mesh's "
                         f"{vertex_count} vertices")
    keys = edge_keys(edge_vertices, vertex_count)
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    wanted = edge_keys(seams, vertex_count)
    position = np.minimum(np.searchsorted(sorted_keys, wanted), len(sorted_keys) - 1)
    found = sorted_keys[position] == wanted if len(sorted_keys) else np.zeros(len(wanted), dtype=bool)
    if not found.all():
        bad = int(np.flatnonzero(~found)[0])
        raise ValueError(f"seam ({seams[bad, 0]}, {seams[bad, 1]}) is not an edge of the mesh")
    return np.unique(order[position])


def seam_mask(edge_count, seam_indices, keep=None):
    """Boolean (E,) ``use_seam`` array: the seam edges, or'ed with ``keep`` (the existing seams) when given."""
    mask = np.zeros(edge_count, dtype=bool) if keep is None else np.asarray(keep, dtype=bool).copy()
    mask[np.asarray(seam_indices, dtype=np.int64)] = True
    return mask


def write_obj(stream, parts):
    """Write meshes with seams (and optionally UVs) as Wavefront OBJ.

    ``parts`` is a list of ``(name, V, loop_vertices, polygon_sizes, seam_pairs)`` or
    ``(name, V, loop_vertices, polygon_sizes, seam_pairs, loop_uv)``: positions (n, 3), the polygons' vertex indices
    one after another, polygon sizes, seams as (k, 2) vertex pairs (0-based, local to the part) and UVs (L, 2), one per
    polygon corner (same order as ``loop_vertices``). Each part becomes an ``o`` group with its ``v`` lines, one
    ``vt`` line per corner when it has UVs, ``f`` lines (``f v/vt ...`` with UVs), and one ``l`` line element per seam
    edge (``l a b``, 1-based, global indices like ``f``): OBJ's polyline element, which most importers read as loose
    edges; genusmap's own reader ignores ``l`` lines.
    """
    with_uvs = any(len(part) > 5 and part[5] is not None for part in parts)
    stream.write("# genusmap " + ("unwrap: UVs per face corner ('vt', 'f v/vt'); " if with_uvs else "cut: ")
                 + "seams are written as 'l' line elements (one per seam edge)\n")
    offset = uv_offset = 0
    for part in parts:
        name, V, loop_vertices, polygon_sizes, seam_pairs = part[:5]
        loop_uv = part[5] if len(part) > 5 else None
        V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
        loop_vertices = np.asarray(loop_vertices, dtype=np.int64) + offset + 1
        polygon_sizes = np.asarray(polygon_sizes, dtype=np.int64)
        seam_pairs = np.asarray(seam_pairs, dtype=np.int64).reshape(-1, 2) + offset + 1
        stream.write(f"o {_obj_name(name)}\n")
        if len(V):
            stream.write("\n".join("v " + " ".join(repr(float(c)) for c in row) for row in V.tolist()) + "\n")
        corners = [str(index) for index in loop_vertices.tolist()]
        if loop_uv is not None:
            loop_uv = np.asarray(loop_uv, dtype=np.float64).reshape(-1, 2)
            if len(loop_uv) != len(loop_vertices):
                raise ValueError(f"{name}: {len(loop_uv)} UVs for {len(loop_vertices)} polygon corners")
            if len(loop_uv):
                stream.write("\n".join(f"vt {u!r} {v!r}" for u, v in loop_uv.tolist()) + "\n")
            texture = range(uv_offset + 1, uv_offset + 1 + len(loop_uv))
            corners = [f"{vertex}/{uv}" for vertex, uv in zip(corners, texture)]
            uv_offset += len(loop_uv)
        if len(polygon_sizes):
            starts = np.concatenate([[0], np.cumsum(polygon_sizes)[:-1]])
            lines = ("f " + " ".join(corners[s:s + k]) for s, k in zip(starts.tolist(), polygon_sizes.tolist()))
            stream.write("\n".join(lines) + "\n")
        if len(seam_pairs):
            stream.write("\n".join(f"l {a} {b}" for a, b in seam_pairs.tolist()) + "\n")
        offset += len(V)


def _obj_name(name):
    return "_".join(str(name).split()) or "mesh"


FALLBACK_METHODS = {"tree-cotree", "reeb+tree-cotree"}  # the Reeb-graph loops were not (all) used


def require_every_component_cut(result):
    """Raise ValueError if ``cut_handles`` skipped a component (e.g. a non-orientable one): marking seams on only
    some components would leave a mesh that cannot be unwrapped as promised, so the caller changes nothing."""
    for component in result.get("components", []):
        if component.get("method") == "skipped":
            reason = component.get("reason") or "no reason given"
            raise ValueError(f"component {component.get('index')} cannot be cut: {reason}")


def cut_genus(result):
    """Sum of the genus of the cut components (non-orientable ones never reach a result)."""
    return sum(int(component.get("genus") or 0) for component in result.get("components", []))


def cut_summary_line(result, name=None):
    """One line for the info bar / command line, e.g.
    'eight: genus 2, 4 loops (2 handle, 2 tunnel), 97 seam edges, seam length 3.21; component 0: reeb'."""
    loops = result.get("loops", [])
    kinds = {}
    for loop in loops:
        kinds[loop.get("kind", "unknown")] = kinds.get(loop.get("kind", "unknown"), 0) + 1
    kind_text = ", ".join(f"{count} {kind}" for kind, count in sorted(kinds.items()))
    text = f"genus {cut_genus(result)}, {len(loops)} loop(s)" + (f" ({kind_text})" if kind_text else "")
    text += f", {len(result.get('seams', ()))} seam edge(s), seam length {float(result.get('seam_length', 0.0)):.4g}"
    methods = "; ".join(f"component {c.get('index')}: {c.get('method')}" for c in result.get("components", []))
    if methods:
        text += "; " + methods
    return f"{name}: {text}" if name else text


def cut_details(result, name, handles_only=False):
    """[(level, text)] of Cut Handles' own findings: fallbacks and cuts that are not one disk."""
    details = []
    for component in result.get("components", []):
        where = f"{name}: component {component.get('index')}"
        reason = component.get("reason")
        suffix = f" ({reason})" if reason else ""
        method = component.get("method")
        if method in FALLBACK_METHODS:
            details.append(("WARNING", f"{where}: fell back to {method} loops{suffix}"))
        elif not handles_only and not component.get("disk", False):
            details.append(("WARNING", f"{where}: the cut-open component is not one disk{suffix}"))
    return details


def cut_report_lines(result, name, handles_only=False):
    """The report of one cut mesh (``core.report.report_lines``): the summary line, the fallbacks and cuts that are
    not one disk, the repairs and warnings of the mesh stage."""
    return reporting.report_lines(cut_summary_line(result, name=name), result, name,
                                  cut_details(result, name, handles_only=handles_only))
