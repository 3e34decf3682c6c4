# SPDX-License-Identifier: GPL-3.0-or-later
"""Cut Handles: mark seams that cut every handle (and, by default, open each component into one disk)."""

import bpy

from .. import choices, seams
from ..blender import analysis, cutting
from ..core import api
from . import job


class GENUSMAP_OT_cut_handles(job.JobOperator, bpy.types.Operator):
    """Mark seams along loops that cut the handles of the selected / edited meshes, joined into a cut graph that \
opens each component into one disk (ready for unwrapping)"""

    bl_idname = "mesh.genusmap_cut_handles"
    bl_label = "Cut Handles"
    bl_options = {"REGISTER", "UNDO"}

    clear_seams: bpy.props.BoolProperty(
        name="Clear Seams",
        description="Clear the existing seams first (otherwise they are kept and the new seams are added)",
        default=True,
    )
    handles_only: bpy.props.BoolProperty(
        name="Handles Only",
        description="Cut only one loop per handle (genus g: g loops) instead of the full cut graph to a disk",
        default=False,
    )
    loop_style: bpy.props.EnumProperty(
        name="Loop Style",
        description="How the handle loops are found",
        items=choices.enum_items(api.CUT_MODES, choices.CUT_MODE_TEXT),
        default="LEE",
    )
    join: bpy.props.EnumProperty(
        name="Join Boundaries",
        description="How the cut loops and holes are linked into one boundary",
        items=choices.enum_items(api.JOIN_METHODS, choices.JOIN_METHOD_TEXT),
        default="GEODESIC",
    )
    prefer_tunnels: bpy.props.BoolProperty(
        name="Prefer Tunnel Loops",
        description="For each handle, try first the loops around the hole through the solid (a cap over such a loop "
                    "closes the hole) before the loops around the solid part",
        default=False,
    )
    smoothing: bpy.props.BoolProperty(
        name="Smoothing",
        description="Straighten the loops with a min-cut on a strip around them (shorter, smoother seams)",
        default=True,
    )
    select_seams: bpy.props.BoolProperty(
        name="Select Seams",
        description="Select the new seam edges and nothing else (edit mode switches to edge select mode)",
        default=False,
    )

    others_verb = "cut"

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def plan_run(self, context):
        objects = analysis.mesh_objects_in_context(context)
        options = dict(clear_seams=self.clear_seams, mode=self.loop_style.lower(), join=self.join.lower(),
                       handles_only=self.handles_only, smoothing=self.smoothing, prefer_tunnels=self.prefer_tunnels)
        return job.Planning.of_each(objects, lambda obj: cutting.read_cut(obj, **options))

    @staticmethod
    def compute_plan(plan, progress):
        cutting.compute_cut(plan, progress)

    def apply_plans(self, context, plans):
        for plan in plans:
            cutting.check_unchanged(plan)
        if self.select_seams and context.mode == "EDIT_MESH":
            # Edge select mode: in vertex mode every edge between two selected vertices would count as selected.
            context.tool_settings.mesh_select_mode = (False, True, False)
        cutting.write_all(plans, select=self.select_seams)

    def report_lines(self, plan):
        return seams.cut_report_lines(plan.result, plan.name, handles_only=self.handles_only)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "loop_style")
        layout.prop(self, "handles_only")
        row = layout.row()
        row.active = not self.handles_only  # only the full cut graph links the boundaries
        row.prop(self, "join")
        layout.prop(self, "prefer_tunnels")
        layout.prop(self, "smoothing")
        layout.prop(self, "clear_seams")
        layout.prop(self, "select_seams")
