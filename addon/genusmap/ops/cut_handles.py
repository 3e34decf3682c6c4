# SPDX-License-Identifier: GPL-3.0-or-later
"""Cut Handles: mark seams that cut every handle (and, by default, open each component into one disk)."""

import bpy

from .. import seams
from ..blender import analysis, cutting


class GENUSMAP_OT_cut_handles(bpy.types.Operator):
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
        items=(
            ("LEE", "Lee", "Reeb graph of a harmonic field between far-apart seeds, cut paths smoothed by "
             "min-cut (Lee et al. 2006)"),
            ("PARAGRAPH", "Para-Graph", "Meridians (iso-contours of a harmonic field with a minimum and equal maxima at "
             "the protrusion tips) around each handle, smoothed by min-cut (Patanè et al.)"),
        ),
        default="LEE",
    )
    join: bpy.props.EnumProperty(
        name="Join Boundaries",
        description="How the cut loops and holes are linked into one boundary",
        items=(
            ("GEODESIC", "Shortest Paths", "Link each boundary to the nearest one by a shortest path on the surface"),
            ("PARAMETER", "Parameter Domain", "Para-Graph: straight cuts in a disk map of the surface, mapped back "
             "(independent of the mesh's irregularities, usually longer)"),
        ),
        default="GEODESIC",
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

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def execute(self, context):
        objects = analysis.mesh_objects_in_context(context)
        options = dict(clear_seams=self.clear_seams, mode=self.loop_style.lower(), join=self.join.lower(),
                       handles_only=self.handles_only, smoothing=self.smoothing)
        # Everything is computed before anything is written: one failure cancels the whole run.
        plans, failures = [], []
        window_manager = context.window_manager
        window_manager.progress_begin(0, len(objects))
        try:
            for number, obj in enumerate(objects):
                try:
                    plans.append(cutting.plan_cut(obj, **options))
                except (ValueError, RuntimeError) as error:
                    failures.append(str(error))
                window_manager.progress_update(number + 1)
        finally:
            window_manager.progress_end()
        if failures:
            for message in failures:
                self.report({"ERROR"}, message)
            if plans:
                self.report({"ERROR"}, "nothing was changed (the other meshes are cut only when all can be)")
            return {"CANCELLED"}

        if self.select_seams and context.mode == "EDIT_MESH":
            # Edge select mode: in vertex mode every edge between two selected vertices would count as selected.
            context.tool_settings.mesh_select_mode = (False, True, False)
        for plan in plans:
            cutting.write_seams(plan, select=self.select_seams)

        for plan in plans:
            name = plan.obj.name
            self.report({"INFO"}, seams.cut_summary_line(plan.result, name=name))
            for level, message in seams.cut_messages(plan.result, name, handles_only=self.handles_only):
                self.report({level}, message)
        return {"FINISHED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "loop_style")
        layout.prop(self, "handles_only")
        row = layout.row()
        row.active = not self.handles_only  # only the full cut graph links the boundaries
        row.prop(self, "join")
        layout.prop(self, "smoothing")
        layout.prop(self, "clear_seams")
        layout.prop(self, "select_seams")
