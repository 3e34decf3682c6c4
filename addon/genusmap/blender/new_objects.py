# SPDX-License-Identifier: GPL-3.0-or-later
"""Write computed meshes into Blender: new meshes, new objects and shape keys (never into the user's existing
geometry). Every place of the add-on that makes a mesh, an object or a shape key goes through here.

Blender stores positions and UVs in float32. A mesh far from the origin (a scan in survey coordinates, a part placed
at 1e6 units) would lose its shape in float32, so each new object keeps its bounding-box centre in its location
and its vertices relative to it; positions whose size float32 cannot hold are refused with a message.
"""

import bpy
import numpy as np

from .. import seams
from . import mesh_io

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


def polygon_lists(loop_vertices, polygon_sizes):
    """The polygons as Python lists of vertex indices (what ``Mesh.from_pydata`` takes) from the loop vertices one
    polygon after another and the polygon sizes."""
    sizes = np.asarray(polygon_sizes, dtype=np.int64)
    if sizes.sum() != len(np.asarray(loop_vertices).reshape(-1)):
        raise ValueError(f"{int(sizes.sum())} polygon corners in the sizes, but {np.asarray(loop_vertices).size} "
                         "loop vertices")
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
    flat = np.asarray(loop_vertices).reshape(-1).tolist()
    return [flat[s:s + k] for s, k in zip(starts.tolist(), sizes.tolist())]


def new_mesh(name, V, loop_vertices, polygon_sizes, seam_pairs=None, loop_uv=None, uv_name="UVMap"):
    """A new mesh datablock ``name`` (no object): polygons ``loop_vertices`` / ``polygon_sizes`` over positions
    ``V`` (n, 3), stored as they are (float32), optional seams (vertex pairs, edges of the polygons) and per-loop
    UVs (L, 2) in a UV map ``uv_name``. Raises ValueError for seams that are not edges; nothing is left behind on
    failure."""
    polygons = polygon_lists(loop_vertices, polygon_sizes)
    mesh = bpy.data.meshes.new(name)
    try:
        mesh.from_pydata(np.asarray(V, dtype=np.float64).reshape(-1, 3).tolist(), [], polygons)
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
    return mesh


def new_object(scene, name, mesh, location=(0.0, 0.0, 0.0)):
    """A new object ``name`` showing ``mesh`` at ``location``, linked to ``scene``'s collection."""
    obj = bpy.data.objects.new(name, mesh)
    obj.location = tuple(float(c) for c in location)
    scene.collection.objects.link(obj)
    return obj


def remove_object(obj):
    """Remove ``obj`` and its mesh (a temporary made with ``new_object``; the mesh must have no other user)."""
    mesh = obj.data
    bpy.data.objects.remove(obj)
    if mesh is not None and mesh.users == 0:
        bpy.data.meshes.remove(mesh)


def new_mesh_object(scene, name, V, loop_vertices, polygon_sizes, seam_pairs=None, loop_uv=None, uv_name="UVMap"):
    """A new object ``name`` linked to ``scene``'s collection: polygons ``loop_vertices`` / ``polygon_sizes`` over
    positions ``V`` (kept relative to the object's location, see ``local_frame``), optional seams (vertex pairs,
    edges of the polygons) and per-loop UVs. Returns the object. Raises ValueError for positions Blender cannot
    hold or seams that are not edges."""
    centre, local = local_frame(V, name)
    mesh = new_mesh(name, local, loop_vertices, polygon_sizes, seam_pairs=seam_pairs, loop_uv=loop_uv,
                    uv_name=uv_name)
    return new_object(scene, name, mesh, location=centre)


def add_shape_key(obj, name, positions):
    """Add the shape key ``name`` to the mesh object ``obj`` with ``positions`` (n, 3), one per vertex, in the
    mesh's own coordinates (those of ``obj.data.vertices``); a mesh without shape keys first gets its "Basis" (the
    current positions). Returns the new ``bpy.types.ShapeKey``.

    Raises ValueError, with the object unchanged, when ``obj`` is no mesh, is in edit mode (leaving it would drop
    the key), its mesh is linked from a library, or ``positions`` has another shape or values float32 cannot hold.
    """
    mesh = mesh_io.writable_mesh(obj)
    if mesh.is_editmode:
        raise ValueError(f"'{obj.name}' is in edit mode: shape keys are added in object mode")
    try:
        positions = np.asarray(positions, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"'{obj.name}': shape key '{name}': positions must be an (n,3) array of numbers: "
                         f"{error}") from None
    if positions.shape != (len(mesh.vertices), 3):
        raise ValueError(f"'{obj.name}': shape key '{name}' needs ({len(mesh.vertices)}, 3) positions (one per "
                         f"vertex), got {positions.shape}")
    finite = np.isfinite(positions).all(axis=1) & (np.abs(positions) < FLOAT32_MAX).all(axis=1)
    if not finite.all():
        bad = int(np.flatnonzero(~finite)[0])
        raise ValueError(f"'{obj.name}': shape key '{name}': vertex {bad} has a position Blender's float32 cannot "
                         f"hold ({', '.join(repr(float(c)) for c in positions[bad])})")
    created = []
    try:
        if mesh.shape_keys is None:
            created.append(obj.shape_key_add(name="Basis", from_mix=False))
        key = obj.shape_key_add(name=str(name), from_mix=False)
        created.append(key)
        key.data.foreach_set("co", positions.astype(np.float32).reshape(-1))
        mesh.update()
    except BaseException:
        for added in reversed(created):
            obj.shape_key_remove(added)
        raise
    return key
