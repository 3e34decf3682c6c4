# SPDX-License-Identifier: GPL-3.0-or-later
"""Read the mesh the user sees into numpy arrays, with ``foreach_get`` only (no per-element Python loops).

Nothing here writes to the user's mesh. Edit mode is read from a temporary copy of the edit BMesh (removed again
before returning), so the edit mesh is neither flushed to ``obj.data`` nor changed.

Index spaces: without modifiers, vertex/edge/loop/polygon indices are those of the user's mesh (in edit mode the
same as after leaving edit mode, and as the order of ``bm.verts`` / ``bm.edges`` of the edit BMesh). With
``use_modifiers`` they index the evaluated mesh (modifiers may add elements).
"""

import contextlib
from dataclasses import dataclass

import bmesh
import bpy
import numpy as np

from .. import compat


@dataclass
class MeshArrays:
    """One triangulated mesh as numpy arrays (the dtype contract of the native module)."""

    vertices: np.ndarray  # (n, 3) float64 positions in object space
    triangles: np.ndarray  # (m, 3) int32 vertex indices of the loop triangles
    tri_polygon: np.ndarray  # (m,) int32 polygon index of each triangle
    tri_loops: np.ndarray  # (m, 3) int32 loop (face corner) index of each triangle corner
    polygon_count: int  # number of polygons of the mesh
    source: str  # "mesh", "edit-mesh", "evaluated" or "edit-evaluated"
    edges: np.ndarray  # (e, 2) int32 vertex indices of the mesh's edges (edge index = row)
    use_seam: np.ndarray  # (e,) bool seam flag of each edge


def read_mesh_datablock(mesh, source="mesh"):
    """Arrays of a ``bpy.types.Mesh`` (object-mode data, a temporary copy or an evaluated mesh)."""
    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    compat.ensure_loop_triangles(mesh)
    m = len(mesh.loop_triangles)
    tri_vertices = np.empty(m * 3, dtype=np.int32)
    tri_polygon = np.empty(m, dtype=np.int32)
    tri_loops = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri_vertices)
    mesh.loop_triangles.foreach_get("polygon_index", tri_polygon)
    mesh.loop_triangles.foreach_get("loops", tri_loops)
    e = len(mesh.edges)
    edges = np.empty(e * 2, dtype=np.int32)
    use_seam = np.empty(e, dtype=bool)
    mesh.edges.foreach_get("vertices", edges)
    mesh.edges.foreach_get("use_seam", use_seam)
    return MeshArrays(
        vertices=co.reshape(n, 3).astype(np.float64),
        triangles=tri_vertices.reshape(m, 3),
        tri_polygon=tri_polygon,
        tri_loops=tri_loops.reshape(m, 3),
        polygon_count=len(mesh.polygons),
        source=source,
        edges=edges.reshape(e, 2),
        use_seam=use_seam,
    )


def writable_mesh(obj):
    """The mesh of ``obj`` after checking it may be changed. Raises ValueError naming the object when ``obj`` is no
    mesh or its mesh is linked from a library."""
    if obj.type != "MESH":
        raise ValueError(f"object '{obj.name}' is a {obj.type.lower()}, not a mesh")
    if obj.data.library is not None:
        raise ValueError(f"'{obj.name}': its mesh is linked from the library '{obj.data.library.filepath}' "
                         "and cannot be changed")
    return obj.data


def require_faces(obj, arrays, task):
    """Raises ValueError naming ``obj`` when its arrays have no triangles: there is nothing to ``task``."""
    if len(arrays.triangles) == 0:
        raise ValueError(f"'{obj.name}' has no faces to {task} ({len(arrays.vertices)} vertices, "
                         f"{arrays.polygon_count} faces)")


def read_object(obj, depsgraph=None, use_modifiers=False):
    """Arrays of the mesh object ``obj`` as the user sees it (object or edit mode).

    ``use_modifiers`` reads the evaluated mesh (modifier stack applied); it needs ``depsgraph``
    (``context.evaluated_depsgraph_get()``).
    """
    if obj.type != "MESH":
        raise ValueError(f"object '{obj.name}' is a {obj.type.lower()}, not a mesh")
    mesh = obj.data
    in_edit_mode = mesh.is_editmode
    if use_modifiers:
        if depsgraph is None:
            raise ValueError("use_modifiers needs a depsgraph")
        evaluated = obj.evaluated_get(depsgraph)
        temporary = evaluated.to_mesh()
        try:
            return read_mesh_datablock(temporary, "edit-evaluated" if in_edit_mode else "evaluated")
        finally:
            evaluated.to_mesh_clear()
    if in_edit_mode:
        with edit_mesh_copy(mesh) as temporary:
            return read_mesh_datablock(temporary, "edit-mesh")
    return read_mesh_datablock(mesh, "mesh")


@contextlib.contextmanager
def edit_mesh_copy(mesh):
    """``with edit_mesh_copy(mesh) as copy:`` a temporary mesh datablock holding the edit BMesh of ``mesh`` (in edit
    mode), removed again afterwards: edit-mode data read with ``foreach_get`` without flushing the edit mesh."""
    temporary = bpy.data.meshes.new(f".genusmap_read_{mesh.name}")
    try:
        bmesh.from_edit_mesh(mesh).to_mesh(temporary)
        yield temporary
    finally:
        bpy.data.meshes.remove(temporary)
