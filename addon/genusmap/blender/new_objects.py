# SPDX-License-Identifier: GPL-3.0-or-later
"""Write computed meshes into Blender as new objects (never into the user's existing meshes).

Blender stores positions and UVs in float32. A mesh far from the origin (a scan in survey coordinates, a part placed
at 1e6 units) would lose its shape in float32, so each new object keeps its bounding-box centre in its location
and its vertices relative to it; positions whose size float32 cannot hold are refused with a message.
"""

import bpy
import numpy as np

from .. import seams

FLOAT32_MAX = float(np.finfo(np.float32).max)


def local_frame(V, name):
    """``(centre, local)``: the bounding-box centre of ``V`` (n, 3) and the positions relative to it. Raises
    ValueError if a position relative to the centre is beyond float32 (Blender could not store it)."""
    V = np.asarray(V, dtype=np.float64).reshape(-1, 3)
    if len(V) == 0:
        return np.zeros(3), V
    centre = 0.5 * V.min(axis=0) + 0.5 * V.max(axis=0)  # halves first: no overflow near float64's limit
    local = V - centre
    if not np.isfinite(local).all() or np.abs(local).max() >= FLOAT32_MAX:
        raise ValueError(f"{name}: the mesh is {np.abs(local).max():.3g} units across, beyond what Blender's float32 "
                         "positions can hold; scale it down first (or write an OBJ)")
    if np.abs(centre).max() >= FLOAT32_MAX:
        raise ValueError(f"{name}: the mesh lies {np.abs(centre).max():.3g} units from the origin, beyond what "
                         "Blender's float32 object location can hold; move it first (or write an OBJ)")
    return centre, local


def new_mesh_object(scene, name, V, loop_vertices, polygon_sizes, seam_pairs=None, loop_uv=None, uv_name="UVMap"):
    """A new object ``name`` linked to ``scene``'s collection: polygons ``loop_vertices`` / ``polygon_sizes`` over
    positions ``V`` (kept relative to the object's location, see ``local_frame``), optional seams (vertex pairs,
    edges of the polygons) and per-loop UVs. Returns the object. Raises ValueError for positions Blender cannot
    hold or seams that are not edges."""
    centre, local = local_frame(V, name)
    sizes = np.asarray(polygon_sizes, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    flat = np.asarray(loop_vertices).tolist()
    mesh = bpy.data.meshes.new(name)
    try:
        mesh.from_pydata(local.tolist(), [], [flat[s:s + k] for s, k in zip(starts.tolist(), sizes.tolist())])
        if seam_pairs is not None:
            edges = np.empty(len(mesh.edges) * 2, dtype=np.int32)
            mesh.edges.foreach_get("vertices", edges)
            indices = seams.seam_edge_indices(edges.reshape(-1, 2), seam_pairs, len(mesh.vertices))
            mesh.edges.foreach_set("use_seam", seams.seam_mask(len(mesh.edges), indices))
        if loop_uv is not None:
            mesh.uv_layers.new(name=uv_name).data.foreach_set("uv", np.asarray(loop_uv, dtype=np.float32).reshape(-1))
        mesh.update()
    except BaseException:
        bpy.data.meshes.remove(mesh)
        raise
    obj = bpy.data.objects.new(name, mesh)
    obj.location = centre.tolist()
    scene.collection.objects.link(obj)
    return obj
