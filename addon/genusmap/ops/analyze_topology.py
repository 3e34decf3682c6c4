# SPDX-License-Identifier: GPL-3.0-or-later
"""Analyze Topology: genus, boundary loops, components and orientability of the selected / edited meshes."""

import bpy

from .. import props
from ..blender import analysis
from ..core import report as reporting
from . import job


class GENUSMAP_OT_analyze_topology(job.JobOperator, bpy.types.Operator):
    """Report genus, boundary loops, components and orientability of the selected meshes (the mesh is not changed)"""

    bl_idname = "mesh.genusmap_analyze_topology"
    bl_label = "Analyze Topology"
    bl_options = {"REGISTER", "UNDO"}

    use_modifiers: bpy.props.BoolProperty(
        name="Use Modifiers",
        description="Analyze the mesh with its modifier stack applied (indices then refer to the evaluated mesh)",
        default=False,
    )
    weld: bpy.props.BoolProperty(
        name="Weld",
        description="Merge coincident vertices before the analysis (only inside the analysis; the mesh is unchanged)",
        default=False,
    )

    all_or_nothing = False  # nothing is written to the meshes: every mesh that can be analyzed is reported

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def plan_run(self, context):
        objects = analysis.mesh_objects_in_context(context)
        depsgraph = context.evaluated_depsgraph_get() if self.use_modifiers else None
        return job.Planning.of_each(objects, lambda obj: analysis.plan_analysis(
            obj, depsgraph=depsgraph, use_modifiers=self.use_modifiers, weld=self.weld))

    @staticmethod
    def compute_plan(plan, progress):
        analysis.compute_analysis(plan, progress)

    def apply_plans(self, context, plans):
        props.store_reports(context.scene, {plan.name: plan.report for plan in plans})

    def report_lines(self, plan):
        return reporting.analyze_report_lines(plan.report, plan.name)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "use_modifiers")
        layout.prop(self, "weld")
