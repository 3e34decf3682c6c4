# SPDX-License-Identifier: GPL-3.0-or-later
"""Spherical Embedding on Blender mesh objects: read, compute (never writes), then add the results in one step.

``read_sphere`` reads the mesh with mesh_io (main thread); ``compute_sphere`` (bpy-free, any thread) runs
``genusmap.spherical_embedding`` on a genus-0 mesh and turns its positions into the shape key's float32 positions
(``core.sphere_keys``), or, for a genus-n mesh, removes its handles and maps the positive mesh and every negative mesh
onto its own sphere (``core.sphere_pieces``); ``write_all`` checks that no mesh changed since it was read, then adds
(or refreshes) the ``Sphere`` shape key of every genus-0 object and the collection of pieces of every genus-n one,
or raises having added nothing.

A genus-n object gets a collection ``<object> spheres``: the positive mesh ``<object> positive`` and the negatives
``<object> negative <i>`` (in the sub-collections ``<object> difference parts`` and ``<object> union parts``, drawn as
wire, hidden in renders), every piece with its own ``Sphere`` shape key and the object's transform, and Boolean
modifiers on the positive (Union with the union parts, then Difference with the difference parts, Exact solver; where
parts overlap earlier ones, one modifier per run of parts in reverse order of removal, see ``modifier_runs``), so
that at shape key value 0 the evaluated positive is the object again.
"""

from dataclasses import dataclass

import bpy
import numpy as np

from ..core import api
from ..core import report as reporting
from ..core import sphere_keys, sphere_pieces
from . import mesh_io, new_objects

SHAPE_KEY = "Sphere"


@dataclass
class SpherePlan:
    obj: object  # the bpy.types.Object
    name: str
    arrays: mesh_io.MeshArrays
    options: dict  # genusmap.spherical_embedding options (mode, holes, iterations)
    counts: tuple  # (vertices, edges, polygons) when read: the write checks the mesh still has them
    result: dict = None  # the genusmap.spherical_embedding result, once computed
    positions: np.ndarray = None  # (n,3) float32 shape key positions
    stored_flips: int = 0  # triangles not positive in those float32 positions
    pieces: list = None  # a genus-n mesh: its sphere_pieces.Piece list (positive first) instead of positions


def read_sphere(obj, mode="conformal", holes="fill", iterations=None):
    """Read ``obj`` for a sphere map (main thread, writes nothing). Raises ValueError naming the object if it is in
    edit mode (shape keys are added in object mode), its mesh is linked from a library, or it has no faces."""
    mesh = mesh_io.writable_mesh(obj)
    if mesh.is_editmode:
        raise ValueError(f"'{obj.name}' is in edit mode: the Sphere shape key is added in object mode")
    arrays = mesh_io.read_object(obj)
    mesh_io.require_faces(obj, arrays, "map onto a sphere")
    options = dict(mode=mode, holes=holes, iterations=iterations)
    return SpherePlan(obj=obj, name=obj.name, arrays=arrays, options=options,
                      counts=(len(mesh.vertices), len(mesh.edges), len(mesh.polygons)))


def compute_sphere(plan, progress=None):
    """Run ``genusmap.spherical_embedding`` on a plan (bpy-free) and store the result and the shape key positions.
    Raises ValueError / RuntimeError naming the object (a genus-n or non-orientable mesh, a split vertex, a map
    that is not a certified bijection); ``api.Cancelled`` when ``progress`` returns False."""
    arrays = plan.arrays
    if sphere_pieces.genus(arrays.vertices, arrays.triangles) > 0:
        plan.result, plan.pieces = sphere_pieces.genus_n_pieces(arrays.vertices, arrays.triangles, plan.name,
                                                                progress=progress, **plan.options)
        plan.stored_flips = sum(p.stored_flips for p in plan.pieces)
        return plan.result
    try:
        result = api.spherical_embedding(arrays.vertices, arrays.triangles, progress=progress, **plan.options)
        result = reporting.polygon_findings(result, arrays.tri_polygon)
    except ValueError as error:
        raise ValueError(f"'{plan.name}': {reporting.polygon_message(error, arrays.tri_polygon)}") from error
    if not result["bijective"]:
        bad = [w["message"] for w in result["warnings"] if w["kind"] == "sphere_not_bijective"]
        raise RuntimeError(f"'{plan.name}': " + (bad[0] if bad else "the sphere map is not a certified bijection"))
    plan.positions, plan.stored_flips = sphere_keys.sphere_key_positions(arrays.vertices, result, plan.name)
    plan.result = result
    return result


def check_unchanged(plan):
    """RuntimeError if the object or its mesh changed since it was read (e.g. during a modal computation)."""
    try:
        mesh = plan.obj.data
    except ReferenceError:
        raise RuntimeError(f"'{plan.name}' was deleted while mapping") from None
    if mesh.is_editmode:
        raise RuntimeError(f"'{plan.name}': edit mode was entered while mapping")
    if (len(mesh.vertices), len(mesh.edges), len(mesh.polygons)) != plan.counts:
        raise RuntimeError(f"'{plan.name}': the mesh changed while mapping")


def write_all(plans):
    """Add every plan's ``Sphere`` shape key (an existing key of that name gets the new positions), after checking
    that none of the meshes changed since it was read; if one fails, the keys added so far are removed again."""
    for plan in plans:
        check_unchanged(plan)
        if plan.positions is None and plan.pieces is None:
            raise RuntimeError(f"'{plan.name}': not computed yet")
    written = []
    try:
        for plan in plans:
            written.append(write_pieces(plan, bpy.context.scene) if plan.pieces is not None else write_key(plan))
    except BaseException:
        for undo in reversed(written):
            undo()
        raise


def write_key(plan):
    """Write one plan's shape key; returns a function that takes the write back."""
    obj, mesh = plan.obj, plan.obj.data
    keys = mesh.shape_keys.key_blocks if mesh.shape_keys is not None else None
    if keys is not None and SHAPE_KEY in keys:
        key = keys[SHAPE_KEY]
        before = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
        key.data.foreach_get("co", before)
        key.data.foreach_set("co", plan.positions.reshape(-1))
        mesh.update()

        def restore():
            key.data.foreach_set("co", before)
            mesh.update()

        return restore
    had_keys = keys is not None
    key = new_objects.add_shape_key(obj, SHAPE_KEY, plan.positions)

    def remove():
        obj.shape_key_remove(key)
        if not had_keys and mesh.shape_keys is not None:
            obj.shape_key_clear()

    return remove


def modifier_runs(plan):
    """The negatives (piece indices) grouped for the positive's Boolean modifiers, in the order they apply: the
    removal's Boolean order (all union parts, then all difference parts, when the parts do not overlap; otherwise
    the parts undone in reverse order of removal), consecutive parts of one kind sharing a modifier."""
    pieces = plan.pieces
    runs = []
    for index in (int(k) + 1 for k in plan.result["removal"]["boolean_order"]):
        if runs and pieces[runs[-1][0]].role == pieces[index].role:
            runs[-1].append(index)
        else:
            runs.append([index])
    return runs


def write_pieces(plan, scene):
    """Write one genus-n plan's collection of pieces (see the module's description); returns a function that
    removes everything it added."""
    added_objects, added_collections = [], []

    def remove():
        for obj in reversed(added_objects):
            new_objects.remove_object(obj)
        for collection in reversed(added_collections):
            bpy.data.collections.remove(collection)

    try:
        top = bpy.data.collections.new(f"{plan.name} spheres")
        added_collections.append(top)
        scene.collection.children.link(top)
        groups = []  # (collection, operation) in the order the positive's modifiers apply them
        group_of = {}  # piece index -> its collection
        for run in modifier_runs(plan):
            role = plan.pieces[run[0]].role
            label = f"{plan.name} {role} parts" + (f" {len(groups) + 1}" if plan.result["removal"]["overlapping"]
                                                    else "")
            collection = bpy.data.collections.new(label)
            added_collections.append(collection)
            top.children.link(collection)
            groups.append((collection, "UNION" if role == "union" else "DIFFERENCE"))
            group_of.update((index, collection) for index in run)
        objects = []
        for index, piece in enumerate(plan.pieces):
            label = f"{plan.name} positive" if index == 0 else f"{plan.name} negative {index}"
            mesh = new_objects.new_mesh(label, piece.vertices, piece.faces.reshape(-1), np.full(len(piece.faces), 3))
            obj = bpy.data.objects.new(label, mesh)
            added_objects.append(obj)
            obj.matrix_world = plan.obj.matrix_world.copy()
            (top if index == 0 else group_of[index]).objects.link(obj)
            new_objects.add_shape_key(obj, SHAPE_KEY, piece.key)
            if index > 0:
                obj.display_type = "WIRE"
                obj.hide_render = True
            objects.append(obj)
        for collection, operation in groups:
            modifier = objects[0].modifiers.new(collection.name, "BOOLEAN")
            modifier.operation = operation
            modifier.operand_type = "COLLECTION"
            modifier.collection = collection
            modifier.solver = "EXACT"
    except BaseException:
        remove()
        raise
    return remove


def report_lines(plan):
    """The report of one mapped object: the summary line, then the repairs and warnings."""
    if plan.pieces is not None:
        details = []
        if plan.stored_flips:
            details.append(("WARNING", f"{plan.name}: {plan.stored_flips} triangle(s) of the stored float32 shape "
                                       "keys are not positive"))
        summary = sphere_pieces.pieces_summary_line(plan.result, plan.pieces, plan.name)
        return reporting.report_lines(summary, plan.result["removal"], plan.name, details)
    details = []
    if plan.stored_flips:
        details.append(("WARNING", f"{plan.name}: {plan.stored_flips} triangle(s) of the stored float32 shape key "
                                   "are not positive (a part crowded below float32 precision; try the area-balanced "
                                   "mode)"))
    summary = sphere_keys.sphere_summary_line(plan.result, plan.name, plan.stored_flips)
    return reporting.report_lines(summary, plan.result, plan.name, details)
