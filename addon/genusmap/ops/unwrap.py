# SPDX-License-Identifier: GPL-3.0-or-later
"""Unwrap (any genus): UVs for meshes of any genus, cut into disks along existing or automatic seams.

Follows ``job.JobOperator``: interactive runs (menus, F3) compute in a thread while a modal handler shows the
progress and listens for Esc; scripts, background mode and the redo panel compute synchronously. Either way
everything is computed first and written in one step at the end, so a cancelled or failed run leaves the meshes
exactly as they were.
"""

import bpy

from .. import choices, uvmaps
from ..blender import analysis, unwrapping
from ..core import api
from . import job


class GENUSMAP_OT_unwrap(job.JobOperator, bpy.types.Operator):
    """UV-unwrap meshes of any genus: cut the handles (or use the existing seams) so that every chart is a disk, \
map each chart flip-free with low distortion, mark the seams and pack the charts (edit mode: the selected faces)"""

    bl_idname = "mesh.genusmap_unwrap"
    bl_label = "Unwrap (any genus)"
    bl_options = {"REGISTER", "UNDO"}

    method: bpy.props.EnumProperty(
        name="Method",
        description="How each chart is mapped to the plane",
        items=choices.enum_items(api.UNWRAP_METHODS, choices.UNWRAP_METHOD_TEXT),
        default="AUTO",
    )
    seams: bpy.props.EnumProperty(
        name="Seams",
        description="Where the charts are cut",
        items=choices.enum_items(choices.SEAMS_MODES, choices.SEAMS_MODE_TEXT),
        default="AUTO",
    )
    iterations: bpy.props.IntProperty(
        name="Iterations",
        description="Maximum refinement iterations of the Automatic method",
        default=api.ITERATIONS_DEFAULT,
        min=0,
        max=10000,
    )
    margin: bpy.props.FloatProperty(
        name="Margin",
        description="Space between the packed charts (Blender's Pack Islands margin)",
        default=0.01,
        min=0.0,
        max=1.0,
        precision=3,
        step=0.1,
    )
    uv_layer: bpy.props.StringProperty(
        name="UV Map",
        description="UV map to write (empty: the active one, or a new 'UVMap' if the mesh has none; a name that "
        "does not exist yet is created)",
        default="",
    )
    keep_holes: bpy.props.BoolProperty(
        name="Keep Holes",
        description="With automatic seams, leave the mesh's holes as holes inside the charts instead of cutting "
        "seams to reach them (fewer seams, usually less distortion)",
        default=True,
    )
    angle_weight: bpy.props.FloatProperty(
        name="Angle Preservation",
        description="Automatic method: weight of the conformal (angle) energy added to the symmetric Dirichlet "
        "energy; 0 balances area and angles, larger values keep angles better at the cost of area (try 10-1000)",
        default=0.0,
        min=0.0,
        soft_max=1000.0,
    )
    cone_seams: bpy.props.BoolProperty(
        name="Cone Seams",
        description="Also cut from each chart's boundary to the points where a flattening would stretch it most "
        "(the tip of a nose, ears), with automatic seams and on top of existing ones (off: the charts are exactly "
        "your seams): more seam, far less distortion. Kept only where the result is verified flip-free",
        default=True,
    )
    max_stretch: bpy.props.FloatProperty(
        name="Max Stretch",
        description="Cone Seams: add cones until no part of a chart is predicted to be scaled by more than this "
        "factor (or its inverse) in length; smaller means more seams and less area distortion",
        default=4.0,
        min=1.1,
        soft_max=16.0,
    )
    target_distortion: bpy.props.FloatProperty(
        name="Target Distortion",
        description="Automatic method: refine a chart only until its symmetric Dirichlet energy is at most this "
        "(4 is distortion-free; the default 4.4 is within 10%). 0 refines until it stops improving",
        default=4.4,
        min=0.0,
        soft_max=10.0,
    )
    mark_seams: bpy.props.BoolProperty(
        name="Mark Seams",
        description="Mark the seams the charts were cut along (and clear other seams inside the unwrapped faces)",
        default=True,
    )

    run_name = "Unwrap"
    others_verb = "unwrapped"

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def _settings(self):
        return uvmaps.UnwrapSettings(method=self.method.lower(), iterations=self.iterations,
                                     keep_holes=self.keep_holes, angle_weight=self.angle_weight,
                                     cone_seams=self.cone_seams, max_stretch=self.max_stretch,
                                     target_distortion=self.target_distortion)

    def plan_run(self, context):
        objects = analysis.mesh_objects_in_context(context)
        plans, failures, skipped = unwrapping.plan_objects(objects, seams_mode=self.seams.lower(),
                                                           uv_layer=self.uv_layer)
        if not plans and not failures:  # every object was skipped: nothing to unwrap
            failures = [message for _, message in skipped]
        settings = self._settings()
        for plan in plans:
            plan.settings = settings
        notes = [("INFO", f"'{name}': no faces selected, skipped") for name, _ in skipped] if plans else []
        return job.Planning(plans=plans, failures=failures, notes=notes, objects=len(objects))

    @staticmethod
    def compute_plan(plan, progress):
        unwrapping.compute(plan, progress=progress)

    def apply_plans(self, context, plans):
        unwrapping.write_plans(context, plans, margin=self.margin, mark_seams=self.mark_seams)

    def report_lines(self, plan):
        return uvmaps.unwrap_report_lines(plan.result, plan.name, seams_mode=plan.seams_mode)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "method")
        row = layout.row()
        row.active = self.method == "AUTO"
        row.prop(self, "iterations")
        row = layout.row()
        row.active = self.method == "AUTO"
        row.prop(self, "angle_weight")
        row = layout.row()
        row.active = self.method == "AUTO"
        row.prop(self, "target_distortion")
        layout.prop(self, "seams")
        row = layout.row()
        row.active = self.seams != "EXISTING"
        row.prop(self, "keep_holes")
        row = layout.row()
        row.active = self.method in ("AUTO", "CONFORMAL", "BFF")
        row.prop(self, "cone_seams")
        row = layout.row()
        row.active = self.method in ("AUTO", "CONFORMAL", "BFF") and self.cone_seams
        row.prop(self, "max_stretch")
        layout.prop(self, "mark_seams")
        layout.prop(self, "margin")
        layout.prop(self, "uv_layer", icon="GROUP_UVS")

