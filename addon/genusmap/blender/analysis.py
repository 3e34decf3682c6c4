# SPDX-License-Identifier: GPL-3.0-or-later
"""Analyze Blender mesh objects: read with mesh_io (``plan_analysis``, main thread), run the bpy-free core
(``compute_analysis``, any thread), return its report. Never writes."""

from dataclasses import dataclass

from ..core import api
from ..core import report as reporting
from . import mesh_io


@dataclass
class AnalysisPlan:
    name: str  # the object's name (messages and the stored report use it)
    arrays: mesh_io.MeshArrays  # the mesh as the analysis reads it
    use_modifiers: bool
    weld: bool
    report: dict = None  # the genusmap.analyze report, once computed


def plan_analysis(obj, depsgraph=None, use_modifiers=False, weld=False):
    """Read ``obj`` for the analysis (main thread). Raises ValueError naming the object if it has no faces."""
    arrays = mesh_io.read_object(obj, depsgraph=depsgraph, use_modifiers=use_modifiers)
    mesh_io.require_faces(obj, arrays, "analyze")
    return AnalysisPlan(name=obj.name, arrays=arrays, use_modifiers=bool(use_modifiers), weld=bool(weld))


def compute_analysis(plan, progress=None):
    """Run ``genusmap.analyze`` on a plan (bpy-free) and store the report, plus ``source``, ``name``,
    ``use_modifiers`` and ``weld`` keys, in ``plan.report``. ``progress`` is not called (the analysis is one step).
    Raises ValueError / RuntimeError naming the object."""
    arrays = plan.arrays
    try:
        report = api.analyze(arrays.vertices, arrays.triangles, weld=plan.weld, tri_polygon=arrays.tri_polygon)
    except ValueError as error:  # the native analysis names polygons; the array checks before it name triangles
        raise ValueError(f"'{plan.name}': {reporting.polygon_message(error, arrays.tri_polygon)}") from error
    except RuntimeError as error:
        raise RuntimeError(f"'{plan.name}': {error}") from error
    report = dict(report)
    report["name"] = plan.name
    report["source"] = arrays.source
    report["use_modifiers"] = plan.use_modifiers
    report["weld"] = plan.weld
    plan.report = report
    return report


def analyze_object(obj, depsgraph=None, use_modifiers=False, weld=False):
    """Topology report (``genusmap.analyze`` dict) of mesh object ``obj``, plus ``source`` and ``name`` keys:
    ``plan_analysis`` and ``compute_analysis`` in one call.

    Raises ValueError (bad or empty mesh) or RuntimeError (native module missing) with a message naming the object.
    """
    return compute_analysis(plan_analysis(obj, depsgraph=depsgraph, use_modifiers=use_modifiers, weld=weld))


def mesh_objects_in_context(context):
    """The mesh objects an operator works on, one object per mesh datablock (instances share their mesh).

    Edit mode: every mesh object in edit mode. Object mode: every selected mesh object.
    """
    if context.mode == "EDIT_MESH":
        candidates = [obj for obj in context.view_layer.objects if obj.type == "MESH" and obj.mode == "EDIT"]
    else:
        candidates = [obj for obj in context.selected_objects if obj.type == "MESH"]
    seen, result = set(), []
    for obj in candidates:
        if obj.data.name_full not in seen:
            seen.add(obj.data.name_full)
            result.append(obj)
    return result


def poll_mesh_objects(operator_class, context):
    """The shared poll of the mesh operators: object or mesh edit mode, and at least one mesh to work on."""
    if context.mode not in {"OBJECT", "EDIT_MESH"}:
        operator_class.poll_message_set("Needs object mode or mesh edit mode")
        return False
    if not mesh_objects_in_context(context):
        operator_class.poll_message_set("Select at least one mesh object")
        return False
    return True
