# SPDX-License-Identifier: GPL-3.0-or-later
"""Spherical Embedding on Blender mesh objects: read, compute (never writes), then add the shape keys in one step.

``read_sphere`` reads the mesh with mesh_io (main thread); ``compute_sphere`` (bpy-free, any thread) runs
``genusmap.spherical_embedding`` and turns its positions into the shape key's float32 positions
(``core.sphere_keys``); ``write_all`` checks that no mesh changed since it was read, then adds (or refreshes) the
``Sphere`` shape key of every object, or raises having added none.
"""

from dataclasses import dataclass

import numpy as np

from ..core import api
from ..core import report as reporting
from ..core import sphere_keys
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


def read_sphere(obj, mode="conformal", holes="fill", iterations=None):
    """Read ``obj`` for a sphere map (main thread, writes nothing). Raises ValueError naming the object if it is in
    edit mode (shape keys are added in object mode), its mesh is linked from a library, or it has no faces."""
    mesh = mesh_io.writable_mesh(obj)
    if mesh.is_editmode:
        raise ValueError(f"'{obj.name}' is in edit mode: the Sphere shape key is added in object mode")
    arrays = mesh_io.read_object(obj)
    mesh_io.require_faces(obj, arrays, "map onto a sphere")
    return SpherePlan(obj=obj, name=obj.name, arrays=arrays, options=dict(mode=mode, holes=holes, iterations=iterations),
                      counts=(len(mesh.vertices), len(mesh.edges), len(mesh.polygons)))


def compute_sphere(plan, progress=None):
    """Run ``genusmap.spherical_embedding`` on a plan (bpy-free) and store the result and the shape key positions.
    Raises ValueError / RuntimeError naming the object (a genus-n or non-orientable mesh, a split vertex, a map
    that is not a certified bijection); ``api.Cancelled`` when ``progress`` returns False."""
    arrays = plan.arrays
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
        if plan.positions is None:
            raise RuntimeError(f"'{plan.name}': not computed yet")
    written = []
    try:
        for plan in plans:
            written.append(write_key(plan))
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


def report_lines(plan):
    """The report of one mapped object: the summary line, then the repairs and warnings."""
    details = []
    if plan.stored_flips:
        details.append(("WARNING", f"{plan.name}: {plan.stored_flips} triangle(s) of the stored float32 shape key "
                                   "are not positive (a part crowded below float32 precision; try the area-balanced "
                                   "mode)"))
    summary = sphere_keys.sphere_summary_line(plan.result, plan.name, plan.stored_flips)
    return reporting.report_lines(summary, plan.result, plan.name, details)
