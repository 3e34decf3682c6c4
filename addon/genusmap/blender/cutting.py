# SPDX-License-Identifier: GPL-3.0-or-later
"""Cut Handles on Blender mesh objects: read, compute (never writes), then write the seams in one step.

``read_cut`` reads the mesh with mesh_io (main thread); ``compute_cut`` (bpy-free, any thread) runs
``genusmap.cut_handles`` with the triangle -> polygon map (so the seams are polygon edges, i.e. real Blender edges)
and maps the seam vertex pairs to edge indices; ``plan_cut`` does both. ``write_seams``
applies a plan: one ``foreach_set`` of ``use_seam`` in object mode, the changed edges of the edit BMesh in edit
mode (so edit-mode undo records it like any edit).
"""

from dataclasses import dataclass

import bmesh
import numpy as np

from .. import seams
from ..core import api
from ..core import report as reporting
from . import mesh_io


@dataclass
class CutPlan:
    obj: object  # the bpy.types.Object
    name: str  # the object's name (messages name it; the computation never touches obj)
    arrays: mesh_io.MeshArrays  # the mesh as read
    options: dict  # genusmap.cut_handles options (mode, join, handles_only, smoothing, weld, prefer_tunnels)
    clear_seams: bool  # replace the existing seams (else add to them)
    previous: np.ndarray  # (e,) bool use_seam before the cut
    edit_mode: bool  # the mesh is in edit mode (write through the edit BMesh)
    counts: tuple  # (vertices, edges, polygons) when read: the write checks the mesh still has them
    result: dict = None  # the genusmap.cut_handles result, once computed
    seam_edges: np.ndarray = None  # (k,) int64 indices of the mesh edges the cut marks
    use_seam: np.ndarray = None  # (e,) bool use_seam after the cut


def read_cut(obj, clear_seams=True, mode="lee", join="geodesic", handles_only=False, smoothing=True, weld=False,
             prefer_tunnels=False):
    """Read ``obj`` for a cut (main thread, writes nothing). Raises ValueError naming the object if its mesh is
    linked from a library or has no faces."""
    mesh_io.writable_mesh(obj)
    arrays = mesh_io.read_object(obj)
    mesh_io.require_faces(obj, arrays, "cut")
    return CutPlan(
        obj=obj,
        name=obj.name,
        arrays=arrays,
        options=dict(mode=mode, join=join, handles_only=handles_only, smoothing=smoothing, weld=weld,
                     prefer_tunnels=prefer_tunnels),
        clear_seams=bool(clear_seams),
        previous=arrays.use_seam,
        edit_mode=arrays.source == "edit-mesh",
        counts=(len(arrays.vertices), len(arrays.edges), arrays.polygon_count),
    )


def compute_cut(plan, progress=None):
    """Run ``genusmap.cut_handles`` on a plan (bpy-free) and store the result, the seam edge indices and the
    ``use_seam`` flags to write in the plan. ``progress`` is not called (the cut reports no stages). Raises
    ValueError / RuntimeError naming the object."""
    arrays = plan.arrays
    try:
        result = api.cut_handles(arrays.vertices, arrays.triangles, tri_polygon=arrays.tri_polygon, **plan.options)
        result = reporting.polygon_findings(result, arrays.tri_polygon)
        seams.require_every_component_cut(result)
        seam_edges = seams.seam_edge_indices(arrays.edges, result["seams"], len(arrays.vertices))
    except ValueError as error:
        raise ValueError(f"'{plan.name}': {reporting.polygon_message(error, arrays.tri_polygon)}") from error
    except RuntimeError as error:
        raise RuntimeError(f"'{plan.name}': {reporting.polygon_message(error, arrays.tri_polygon)}") from error
    plan.result = result
    plan.seam_edges = seam_edges
    plan.use_seam = seams.seam_mask(len(arrays.edges), seam_edges, keep=None if plan.clear_seams else arrays.use_seam)
    return result


def plan_cut(obj, clear_seams=True, mode="lee", join="geodesic", handles_only=False, smoothing=True, weld=False,
             prefer_tunnels=False):
    """Compute the seams of ``obj`` without writing anything (``read_cut`` and ``compute_cut`` in one call). Raises
    ValueError / RuntimeError naming the object."""
    plan = read_cut(obj, clear_seams=clear_seams, mode=mode, join=join, handles_only=handles_only,
                    smoothing=smoothing, weld=weld, prefer_tunnels=prefer_tunnels)
    compute_cut(plan)
    return plan


def check_unchanged(plan):
    """RuntimeError if the object or its mesh changed since it was read (e.g. during a modal cut)."""
    try:
        mesh = plan.obj.data
    except ReferenceError:
        raise RuntimeError(f"'{plan.name}' was deleted while cutting") from None
    if mesh.is_editmode != plan.edit_mode:
        raise RuntimeError(f"'{plan.name}': edit mode was entered or left while cutting")
    if plan.edit_mode:
        edit = bmesh.from_edit_mesh(mesh)
        counts = (len(edit.verts), len(edit.edges), len(edit.faces))
    else:
        counts = (len(mesh.vertices), len(mesh.edges), len(mesh.polygons))
    if counts != plan.counts:
        raise RuntimeError(f"'{plan.name}': the mesh changed while cutting")


def write_all(plans, select=False):
    """Write every computed plan (``write_seams``), after checking that none of the meshes changed since it was
    read, so that either all are written or none (RuntimeError)."""
    for plan in plans:
        check_unchanged(plan)
        if plan.use_seam is None:
            raise RuntimeError(f"'{plan.name}': not computed yet")
    for plan in plans:
        write_seams(plan, select=select)


def write_seams(plan, select=False):
    """Write the plan's ``use_seam`` to its mesh; with ``select`` the cut's seam edges become the selection."""
    mesh = plan.obj.data
    if plan.edit_mode:
        edit = bmesh.from_edit_mesh(mesh)
        edit.edges.ensure_lookup_table()
        if len(edit.edges) != len(plan.use_seam):
            raise RuntimeError(f"'{plan.name}': the edit mesh changed while cutting")
        for index in np.flatnonzero(plan.use_seam != plan.previous).tolist():
            edit.edges[index].seam = bool(plan.use_seam[index])
        if select:
            _select_edit_edges(edit, plan.seam_edges)
        bmesh.update_edit_mesh(mesh, loop_triangles=False, destructive=False)
        return
    mesh.edges.foreach_set("use_seam", plan.use_seam)
    if select:
        _select_mesh_edges(mesh, plan.seam_edges)
    mesh.update()


def _select_mesh_edges(mesh, edge_indices):
    edge_select = seams.seam_mask(len(mesh.edges), edge_indices)
    edge_vertices = np.empty(len(mesh.edges) * 2, dtype=np.int32)
    mesh.edges.foreach_get("vertices", edge_vertices)
    vertex_select = np.zeros(len(mesh.vertices), dtype=bool)
    vertex_select[edge_vertices.reshape(-1, 2)[edge_select].ravel()] = True
    mesh.vertices.foreach_set("select", vertex_select)
    mesh.edges.foreach_set("select", edge_select)
    mesh.polygons.foreach_set("select", np.zeros(len(mesh.polygons), dtype=bool))


def _select_edit_edges(edit, edge_indices):
    edit.select_mode = {"EDGE"}
    for face in edit.faces:
        face.select = False
    for edge in edit.edges:
        edge.select = False
    for vertex in edit.verts:
        vertex.select = False
    for index in np.asarray(edge_indices).tolist():
        edit.edges[index].select_set(True)
    edit.select_flush_mode()
