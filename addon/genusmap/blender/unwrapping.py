# SPDX-License-Identifier: GPL-3.0-or-later
"""Unwrap (any genus) on Blender mesh objects, in three steps so that nothing is written before everything worked:

1. ``plan_unwrap`` (main thread, reads only): the mesh as arrays, the faces to unwrap (edit mode: the selected
   ones; object mode: all), the existing seams among them, the UV layer to write.
2. ``UnwrapPlan.request`` -> ``genusmap.unwrap(**request)`` (bpy-free: may run in a thread, see
   ``uvmaps.UnwrapWorker``), then ``apply_result`` turns its per-corner UVs and seam pairs into per-loop UVs and
   ``use_seam`` flags, still without writing.
3. ``write_plans``: packs the charts with Blender's own ``uv.pack_islands`` and writes UVs and seams. Object mode
   packs a temporary copy of the polygons first, so the user's mesh is written once at the very end; edit mode
   writes through the edit BMesh (so edit-mode undo records it like any edit), packs the unwrapped faces in place
   and puts the previous UVs back if packing fails. Face and UV selection and the active UV layer are restored.

``unwrap_objects`` runs all three synchronously (scripts, background mode, the command line, redo).
"""

from dataclasses import dataclass

import bmesh
import bpy
import numpy as np

from .. import choices, seams, uvmaps
from ..core import api
from ..core import report as reporting
from . import mesh_io, new_objects

SEAMS_MODES = choices.SEAMS_MODES
DEFAULT_LAYER = "UVMap"
MAX_UV_LAYERS = 8  # Blender's limit of UV maps per mesh


class NothingSelected(ValueError):
    """Edit mode: the object has no selected (visible) face to unwrap."""


@dataclass
class MeshData:
    """What Unwrap reads from a mesh besides mesh_io's arrays."""

    arrays: mesh_io.MeshArrays
    polygon_select: np.ndarray  # (P,) bool
    polygon_hide: np.ndarray  # (P,) bool
    loop_vertex: np.ndarray  # (L,) int32
    loop_start: np.ndarray  # (P,) int32
    loop_total: np.ndarray  # (P,) int32
    layer_names: list  # UV layer names, in order
    active_layer: str  # name of the active UV layer, "" if none
    counts: tuple  # (vertices, edges, loops, polygons)


@dataclass
class UnwrapPlan:
    obj: object  # the bpy.types.Object
    name: str  # the object's name (messages name it; the computation never touches obj)
    edit_mode: bool  # the mesh is in edit mode (write through the edit BMesh)
    data: MeshData
    region: uvmaps.Region  # the triangles to unwrap
    polygon_mask: np.ndarray  # (P,) bool: polygons that are unwrapped
    loop_mask: np.ndarray  # (L,) bool: their loops
    tri_loops: np.ndarray  # (m', 3) int64 loop of each corner of the region's triangles
    interior: np.ndarray  # (E,) bool: edges whose seam flag belongs to the unwrap
    seams_mode: str  # "existing" or "automatic" (what "auto" resolved to)
    seams: object  # (k, 2) int32 local vertex pairs of the existing seams, or None to cut automatically
    layer_name: str  # the UV layer written (created if missing)
    layer_exists: bool
    previous_uv: np.ndarray  # (L, 2) float32 UVs of that layer before (zeros for a new layer)
    result: dict = None  # the genusmap.unwrap result
    loop_uv: np.ndarray = None  # (L, 2) float32 UVs to write (unpacked until write_plans packs them)
    use_seam: np.ndarray = None  # (E,) bool seam flags to write
    settings: object = None  # uvmaps.UnwrapSettings of the computation (None: the defaults)

    @property
    def polygon_of(self):
        """(m',) int32: the mesh polygon of each of the region's triangles (messages name these)."""
        return np.ascontiguousarray(self.data.arrays.tri_polygon[self.region.triangle_of], dtype=np.int32)

    def request(self, settings=None):
        """Keyword arguments of ``genusmap.unwrap`` for this plan (everything but ``progress``) with
        ``settings`` (a ``uvmaps.UnwrapSettings``; None: the defaults)."""
        region = self.region
        options = (settings or uvmaps.UnwrapSettings()).api_options()
        return dict(V=region.vertices, F=region.triangles, seams=self.seams, tri_polygon=self.polygon_of,
                    pack=False, **options)


def _grab(collection, attribute, dtype, per_item=1):
    buffer = np.empty(len(collection) * per_item, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer.reshape(-1, per_item) if per_item > 1 else buffer


def _read_datablock(mesh, source, layer_name):
    """MeshData of a mesh datablock plus the UVs (L, 2) of ``layer_name`` (None if there is no such layer)."""
    arrays = mesh_io.read_mesh_datablock(mesh, source)
    active = mesh.uv_layers.active
    layer = mesh.uv_layers.get(layer_name) if layer_name else active
    uv = _grab(layer.data, "uv", np.float32, 2) if layer is not None else None
    data = MeshData(
        arrays=arrays,
        polygon_select=_grab(mesh.polygons, "select", bool),
        polygon_hide=_grab(mesh.polygons, "hide", bool),
        loop_vertex=_grab(mesh.loops, "vertex_index", np.int32),
        loop_start=_grab(mesh.polygons, "loop_start", np.int32),
        loop_total=_grab(mesh.polygons, "loop_total", np.int32),
        layer_names=[layer.name for layer in mesh.uv_layers],
        active_layer=active.name if active is not None else "",
        counts=(len(mesh.vertices), len(mesh.edges), len(mesh.loops), len(mesh.polygons)),
    )
    return data, uv


def read_mesh_data(obj, layer_name=""):
    """(MeshData, UVs of the layer) of ``obj`` as the user sees it; edit mode is read from a temporary copy of the
    edit BMesh (removed again), so nothing is flushed or changed. ``layer_name`` "" means the active layer."""
    mesh = obj.data
    if mesh.is_editmode:
        with mesh_io.edit_mesh_copy(mesh) as temporary:
            return _read_datablock(temporary, "edit-mesh", layer_name)
    return _read_datablock(mesh, "mesh", layer_name)


def plan_unwrap(obj, seams_mode="auto", uv_layer="", selected_only=None):
    """Read ``obj`` and decide what to unwrap, without writing anything.

    ``seams_mode``: "existing" (the seams marked among the unwrapped faces define the charts; handle cuts are
    added only where a chart is not a disk), "cut" (ignore them and cut automatically) or "auto" (existing seams if
    there are any, else cut). ``uv_layer``: the UV layer to write ("" = the active one, or a new "UVMap").
    ``selected_only`` (default: in edit mode) unwraps only the selected, visible faces.
    Raises ValueError naming the object (NothingSelected when no face is selected).
    """
    if seams_mode not in SEAMS_MODES:
        raise ValueError(f"seams mode must be one of {', '.join(SEAMS_MODES)}, got '{seams_mode}'")
    edit_mode = mesh_io.writable_mesh(obj).is_editmode
    data, previous_uv = read_mesh_data(obj, uv_layer)
    arrays = data.arrays
    mesh_io.require_faces(obj, arrays, "unwrap")
    if selected_only is None:
        selected_only = edit_mode
    if selected_only:
        polygon_mask = data.polygon_select & ~data.polygon_hide
        if not polygon_mask.any():
            raise NothingSelected(f"'{obj.name}': no faces selected (select the faces to unwrap)")
    else:
        polygon_mask = np.ones(arrays.polygon_count, dtype=bool)

    layer_name = uv_layer or data.active_layer or DEFAULT_LAYER
    layer_exists = layer_name in data.layer_names
    if not layer_exists and len(data.layer_names) >= MAX_UV_LAYERS:
        raise ValueError(f"'{obj.name}': has no UV map '{layer_name}' and already {len(data.layer_names)} UV maps, "
                         f"Blender's maximum (choose an existing UV map or remove one)")
    if previous_uv is None:
        previous_uv = np.zeros((len(data.loop_vertex), 2), dtype=np.float32)

    vertex_count = len(arrays.vertices)
    triangle_mask = polygon_mask[arrays.tri_polygon]
    region = uvmaps.select_region(arrays.vertices, arrays.triangles, arrays.tri_polygon, polygon_mask)
    interior = uvmaps.interior_edges(arrays.edges, arrays.triangles, vertex_count, triangle_mask)
    existing = arrays.use_seam & interior
    resolved = {"existing": "existing", "cut": "automatic"}.get(seams_mode)
    if resolved is None:
        resolved = "existing" if existing.any() else "automatic"
    try:
        seam_pairs = region.local_pairs(arrays.edges[existing], vertex_count) if resolved == "existing" else None
    except ValueError as error:
        raise ValueError(f"'{obj.name}': {error}") from error
    return UnwrapPlan(
        obj=obj,
        name=obj.name,
        edit_mode=edit_mode,
        data=data,
        region=region,
        polygon_mask=polygon_mask,
        loop_mask=np.repeat(polygon_mask, data.loop_total),
        tri_loops=arrays.tri_loops[region.triangle_of].astype(np.int64),
        interior=interior,
        seams_mode=resolved,
        seams=seam_pairs,
        layer_name=layer_name,
        layer_exists=layer_exists,
        previous_uv=previous_uv,
    )


def apply_result(plan, result):
    """Store ``genusmap.unwrap``'s result in the plan as per-loop UVs and seam flags (nothing is written)."""
    arrays = plan.data.arrays
    uv = np.asarray(result["uv"], dtype=np.float64)
    expected = (len(plan.region.triangles), 3, 2)
    if uv.shape != expected:
        raise RuntimeError(f"'{plan.name}': the unwrap returned UVs of shape {uv.shape}, expected {expected}")
    if not np.isfinite(uv).all():
        bad = int(np.flatnonzero(~np.isfinite(uv).reshape(len(uv), -1).all(axis=1))[0])
        raise RuntimeError(f"'{plan.name}': the unwrap returned a non-finite UV (triangle {bad} of the faces "
                           "being unwrapped)")
    try:
        seams.require_every_component_cut({"components": result.get("cut", [])})
        seam_edges = seams.seam_edge_indices(arrays.edges, plan.region.mesh_pairs(result["seams"]),
                                             len(arrays.vertices))
    except ValueError as error:
        raise ValueError(f"'{plan.name}': {error}") from error
    plan.result = reporting.polygon_findings(result, plan.polygon_of)
    plan.loop_uv = uvmaps.scatter_loop_uvs(plan.previous_uv, plan.tri_loops, uv)
    plan.use_seam = uvmaps.seam_flags(arrays.use_seam, plan.interior, seam_edges)


def compute(plan, settings=None, progress=None):
    """Run ``genusmap.unwrap`` for one plan with ``settings`` (``uvmaps.UnwrapSettings``; None: the plan's own, else
    the defaults) and apply its result. bpy-free (the modal operator runs it in a thread). Raises
    ``genusmap.Cancelled`` when ``progress`` returns False, ValueError / RuntimeError naming the object on failure."""
    try:
        result = api.unwrap(**plan.request(settings or plan.settings), progress=progress)
    except ValueError as error:
        raise ValueError(f"'{plan.name}': {reporting.polygon_message(error, plan.polygon_of)}") from error
    except RuntimeError as error:
        raise RuntimeError(f"'{plan.name}': {reporting.polygon_message(error, plan.polygon_of)}") from error
    apply_result(plan, result)
    return plan.result


# ----------------------------------------------------------------------------------------------- writing

def check_unchanged(plan):
    """RuntimeError if the object or its mesh changed since it was planned (e.g. during a modal unwrap)."""
    try:
        mesh = plan.obj.data
    except ReferenceError:
        raise RuntimeError("an object was deleted while unwrapping") from None
    if mesh.is_editmode != plan.edit_mode:
        raise RuntimeError(f"'{plan.name}': edit mode was entered or left while unwrapping")
    if plan.edit_mode:
        edit = bmesh.from_edit_mesh(mesh)
        counts = (len(edit.verts), len(edit.edges), sum(len(face.verts) for face in edit.faces), len(edit.faces))
    else:
        counts = (len(mesh.vertices), len(mesh.edges), len(mesh.loops), len(mesh.polygons))
    if counts != plan.data.counts:
        raise RuntimeError(f"'{plan.name}': the mesh changed while unwrapping")


def write_plans(context, plans, margin=0.01, mark_seams=True):
    """Pack and write every plan (object-mode and edit-mode ones). Raises RuntimeError, with every mesh unchanged,
    if an object changed since it was planned or packing failed."""
    for plan in plans:
        check_unchanged(plan)
        if plan.loop_uv is None:
            raise RuntimeError(f"'{plan.name}': not computed yet")
    for plan, uv in zip(plans, uvmaps.unit_scaled_uvs([plan.loop_uv[plan.loop_mask] for plan in plans])):
        plan.loop_uv[plan.loop_mask] = uv
    object_plans = [plan for plan in plans if not plan.edit_mode]
    edit_plans = [plan for plan in plans if plan.edit_mode]
    if object_plans:
        _write_object_mode(context, object_plans, margin, mark_seams)
    if edit_plans:
        _write_edit_mode(edit_plans, margin, mark_seams)
    for plan in plans:
        measure_stored(plan, stored_loop_uvs(plan))


def stored_loop_uvs(plan):
    """(L, 2) float32: the UVs of the plan's UV layer as Blender stores them (read back with ``foreach_get``; edit
    mode from a temporary copy of the edit BMesh, removed again)."""
    mesh = plan.obj.data
    if not plan.edit_mode:
        return _grab(mesh.uv_layers[plan.layer_name].data, "uv", np.float32, 2)
    with mesh_io.edit_mesh_copy(mesh) as temporary:
        return _grab(temporary.uv_layers[plan.layer_name].data, "uv", np.float32, 2)


def measure_stored(plan, loop_uv):
    """Update the plan's result in place (so every holder of it sees the change) with its measurement on
    ``loop_uv`` (L, 2), the per-loop UVs as finally stored (packed, in Blender's float32): metrics, per-chart
    flips and a warning for triangles that packing or float32 storage flipped or collapsed
    (``uvmaps.measure_stored_uvs``). The info bar and the command line report plan.result."""
    region = plan.region
    plan.result.update(uvmaps.measure_stored_uvs(plan.result, region.vertices, region.triangles,
                                                 uvmaps.loop_corner_uvs(plan.tri_loops, loop_uv),
                                                 polygon_of=plan.polygon_of))


def _write_object_mode(context, plans, margin, mark_seams):
    packed = pack_with_blender(context, [pack_part(plan) for plan in plans], margin)
    for plan, uv in zip(plans, packed):
        plan.loop_uv[plan.loop_mask] = uv
    for plan in plans:
        mesh = plan.obj.data
        if mesh.uv_layers.get(plan.layer_name) is None and len(mesh.uv_layers) >= MAX_UV_LAYERS:
            raise RuntimeError(f"'{plan.name}': cannot add the UV map '{plan.layer_name}' (Blender's maximum of "
                               f"{MAX_UV_LAYERS} UV maps)")
    for plan in plans:
        mesh = plan.obj.data
        layer = mesh.uv_layers.get(plan.layer_name)
        if layer is None:
            layer = mesh.uv_layers.new(name=plan.layer_name)
            plan.layer_name = layer.name
        layer.data.foreach_set("uv", plan.loop_uv.reshape(-1))
        if mark_seams:
            mesh.edges.foreach_set("use_seam", plan.use_seam)
        mesh.update()


def pack_part(plan):
    """The PackPart of a computed plan: its unwrapped polygons with their (unpacked) UVs."""
    data = plan.data
    return PackPart(
        vertices=data.arrays.vertices,
        loop_vertex=data.loop_vertex[plan.loop_mask],
        polygon_sizes=data.loop_total[plan.polygon_mask],
        loop_uv=plan.loop_uv[plan.loop_mask],
    )


@dataclass
class PackPart:
    """Polygons with UVs to pack: positions (n, 3), loop vertex indices (L,), polygon sizes (P,), UVs (L, 2)."""

    vertices: np.ndarray
    loop_vertex: np.ndarray
    polygon_sizes: np.ndarray
    loop_uv: np.ndarray


def pack_with_blender(context, parts, margin=0.01):
    """Pack the UV islands of ``parts`` (PackPart) together with Blender's ``uv.pack_islands``; returns the packed
    UVs (L, 2) float32 of each part. Works on temporary objects (removed again; selection and active object are
    restored), so no user mesh is touched. Needs object mode."""
    if context.mode != "OBJECT":
        raise RuntimeError(f"packing a copy needs object mode (the context is in {context.mode})")
    if not parts:
        return []
    view_layer = context.view_layer
    selected = [obj for obj in view_layer.objects if obj.select_get()]
    active = view_layer.objects.active
    temporaries = []
    try:
        for part in parts:
            temporaries.append(new_objects.new_object(context.scene, ".genusmap_pack", _packing_mesh(part)))
        for obj in selected:
            obj.select_set(False)
        for obj in temporaries:
            obj.select_set(True)
        view_layer.objects.active = temporaries[0]
        bpy.ops.object.mode_set(mode="EDIT")
        try:
            bpy.ops.mesh.select_all(action="SELECT")
            bpy.ops.uv.select_all(action="SELECT")
            outcome = bpy.ops.uv.pack_islands(margin=margin)
        finally:
            bpy.ops.object.mode_set(mode="OBJECT")
        if outcome != {"FINISHED"}:
            raise RuntimeError(f"Blender's Pack Islands did not run ({', '.join(sorted(outcome))})")
        return [_grab(obj.data.uv_layers[0].data, "uv", np.float32, 2) for obj in temporaries]
    finally:
        for obj in temporaries:
            new_objects.remove_object(obj)
        for obj in selected:
            obj.select_set(True)
        view_layer.objects.active = active


def _packing_mesh(part):
    """The packer's temporary mesh of a PackPart. The packer reads only UVs: positions go in a unit frame, so that
    float32 can hold any mesh's."""
    V = np.asarray(part.vertices, dtype=np.float64).reshape(-1, 3)
    if len(V):
        low, high = V.min(axis=0), V.max(axis=0)
        half = 0.5 * high - 0.5 * low
        V = (V - (0.5 * low + 0.5 * high)) / max(float(half.max()), np.finfo(np.float64).tiny)
    return new_objects.new_mesh(".genusmap_pack", V, part.loop_vertex, part.polygon_sizes, loop_uv=part.loop_uv,
                                uv_name="pack")


def _write_edit_mode(plans, margin, mark_seams):
    """Write UVs through the edit BMesh, pack the unwrapped faces in place, restore the UV selection and the
    active UV layer; on failure the previous UVs come back (and a UV layer created here is removed)."""
    states = []
    try:
        for plan in plans:
            _write_edit_uvs(plan, states)
        outcome = bpy.ops.uv.pack_islands(margin=margin)
        if outcome != {"FINISHED"}:
            raise RuntimeError(f"Blender's Pack Islands did not run ({', '.join(sorted(outcome))})")
    except BaseException:
        for plan, state in zip(plans, states):
            _restore_edit_uvs(plan, state, undo=True)
        raise
    for plan, state in zip(plans, states):
        _restore_edit_uvs(plan, state, undo=False)
        mesh = plan.obj.data
        edit = bmesh.from_edit_mesh(mesh)
        if mark_seams:
            edit.edges.ensure_lookup_table()
            for index in np.flatnonzero(plan.use_seam != plan.data.arrays.use_seam).tolist():
                edit.edges[index].seam = bool(plan.use_seam[index])
        bmesh.update_edit_mesh(mesh, loop_triangles=False, destructive=False)


@dataclass
class _EditState:
    created: bool  # the UV layer was created here
    active_layer: str  # the active UV layer before
    select: list  # UV select flag of each written loop before


def _write_edit_uvs(plan, states):
    """Write the plan's UVs of the unwrapped faces and UV-select them; the state to restore is appended to
    ``states`` before anything changes, so a failure half-way can be undone."""
    mesh = plan.obj.data
    created = mesh.uv_layers.get(plan.layer_name) is None
    if created and len(mesh.uv_layers) >= MAX_UV_LAYERS:
        raise RuntimeError(f"'{plan.name}': cannot add the UV map '{plan.layer_name}' (Blender's maximum of "
                           f"{MAX_UV_LAYERS} UV maps)")
    state = _EditState(created=created, active_layer=plan.data.active_layer, select=[])
    states.append(state)
    if created:
        layer = mesh.uv_layers.new(name=plan.layer_name)
        if layer is None:
            raise RuntimeError(f"'{plan.name}': cannot add the UV map '{plan.layer_name}'")
        plan.layer_name = layer.name
    edit = bmesh.from_edit_mesh(mesh)
    uv_layer = edit.loops.layers.uv[plan.layer_name]
    edit.faces.ensure_lookup_table()
    values = plan.loop_uv.tolist()
    starts = plan.data.loop_start.tolist()
    select = state.select
    for index in np.flatnonzero(plan.polygon_mask).tolist():
        start = starts[index]
        for offset, loop in enumerate(edit.faces[index].loops):
            corner = loop[uv_layer]
            corner.uv = values[start + offset]
            select.append(corner.select)
            corner.select = True
    mesh.uv_layers.active = mesh.uv_layers[plan.layer_name]  # Pack Islands works on the active UV map


def _restore_edit_uvs(plan, state, undo):
    """Put back the UV selection and the active UV layer; with ``undo`` also the previous UVs."""
    mesh = plan.obj.data
    edit = bmesh.from_edit_mesh(mesh)
    if undo and state.created:
        layer = mesh.uv_layers.get(plan.layer_name)
        if layer is not None:
            mesh.uv_layers.remove(layer)
    else:
        uv_layer = edit.loops.layers.uv[plan.layer_name]
        edit.faces.ensure_lookup_table()
        values = plan.previous_uv.tolist() if undo else None
        starts = plan.data.loop_start.tolist()
        flags = iter(state.select)
        for index in np.flatnonzero(plan.polygon_mask).tolist():
            start = starts[index]
            for offset, loop in enumerate(edit.faces[index].loops):
                corner = loop[uv_layer]
                flag = next(flags, None)
                if flag is None:  # the write stopped before this loop
                    break
                corner.select = flag
                if undo:
                    corner.uv = values[start + offset]
    if state.active_layer and mesh.uv_layers.get(state.active_layer) is not None:
        mesh.uv_layers.active = mesh.uv_layers[state.active_layer]
    bmesh.update_edit_mesh(mesh, loop_triangles=False, destructive=False)


# ----------------------------------------------------------------------------------------------- all at once

def plan_objects(objects, seams_mode="auto", uv_layer=""):
    """(plans, failures, skipped): one plan per object; ``failures`` error messages; ``skipped`` the names of
    edit-mode objects without selected faces."""
    plans, failures, skipped = [], [], []
    for obj in objects:
        try:
            plans.append(plan_unwrap(obj, seams_mode=seams_mode, uv_layer=uv_layer))
        except NothingSelected as error:
            skipped.append((obj.name, str(error)))
        except (ValueError, RuntimeError) as error:
            failures.append(str(error))
    return plans, failures, skipped


def unwrap_objects(context, objects, seams_mode="auto", uv_layer="", settings=None, margin=0.01, mark_seams=True,
                   progress=None):
    """Unwrap ``objects`` synchronously: plan all, compute all, then pack and write all. Returns the plans.

    ``progress(fraction, stage) -> bool|None`` is called now and then (fraction over all objects); returning False
    cancels (``genusmap.Cancelled`` is raised). Any failure raises before anything is written: the meshes are then
    exactly as before.
    """
    plans, failures, skipped = plan_objects(objects, seams_mode=seams_mode, uv_layer=uv_layer)
    if failures:
        raise ValueError("; ".join(failures))
    if not plans:
        raise ValueError("; ".join(message for _, message in skipped) or "no mesh objects to unwrap")
    for number, plan in enumerate(plans):
        step = None
        if progress is not None:
            def step(fraction, stage, number=number):
                return progress((number + min(max(float(fraction), 0.0), 1.0)) / len(plans), stage)
        compute(plan, settings, progress=step)
    write_plans(context, plans, margin=margin, mark_seams=mark_seams)
    return plans
