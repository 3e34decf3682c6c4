# SPDX-License-Identifier: GPL-3.0-or-later
"""Analyze Topology: genus, boundary loops, components and orientability of the selected / edited meshes."""

import bpy

from .. import props
from ..blender import analysis
from ..core import api


class GENUSMAP_OT_analyze_topology(bpy.types.Operator):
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

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def execute(self, context):
        objects = analysis.mesh_objects_in_context(context)
        depsgraph = context.evaluated_depsgraph_get() if self.use_modifiers else None
        reports, failures = {}, []
        for obj in objects:
            try:
                reports[obj.name] = analysis.analyze_object(
                    obj, depsgraph=depsgraph, use_modifiers=self.use_modifiers, weld=self.weld
                )
            except (ValueError, RuntimeError) as error:
                failures.append(str(error))

        for message in failures:
            self.report({"ERROR"}, message)
        if not reports:
            return {"CANCELLED"}

        props.store_reports(context.scene, reports)
        for name, report in reports.items():
            self.report({"INFO"}, api.summary_line(report, name=name))
            for repair in report.get("repairs", []):
                self.report({"INFO"}, f"{name}: repaired in the analysis only: {repair.get('message', repair)}")
            for warning in report.get("warnings", []):
                self.report({"WARNING"}, f"{name}: {warning.get('message', warning)}")
        return {"FINISHED"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "use_modifiers")
        layout.prop(self, "weld")
