# SPDX-License-Identifier: GPL-3.0-or-later
"""The "genusmap" tab of the 3D view sidebar (N panel): last topology report per object with a button to run it,
a Cut Handles button and an Unwrap (any genus) button."""

import bpy

from .. import compat, props
from ..ops.analyze_topology import GENUSMAP_OT_analyze_topology
from ..ops.cut_handles import GENUSMAP_OT_cut_handles
from ..ops.unwrap import GENUSMAP_OT_unwrap


def _yes_no(value):
    return "yes" if value else "no"


def _objects_to_show(context):
    objects = [obj for obj in context.selected_objects if obj.type == "MESH"]
    active = context.active_object
    if active is not None and active.type == "MESH" and active not in objects:
        objects.insert(0, active)
    return objects


class VIEW3D_PT_genusmap_topology(bpy.types.Panel):
    bl_label = "Topology"
    bl_idname = "VIEW3D_PT_genusmap_topology"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.genusmap
        column = layout.column(align=True)
        row = column.row(align=True)
        row.prop(settings, "use_modifiers", toggle=True)
        row.prop(settings, "weld", toggle=True)
        operator = column.operator(GENUSMAP_OT_analyze_topology.bl_idname, icon="MESH_TORUS")
        operator.use_modifiers = settings.use_modifiers
        operator.weld = settings.weld

        objects = _objects_to_show(context)
        if not objects:
            layout.label(text="Select a mesh object", icon="INFO")
            return
        for obj in objects:
            report = props.stored_report(context.scene, obj.name)
            box = layout.box()
            box.label(text=obj.name, icon="OBJECT_DATA")
            if report is None:
                box.label(text="Not analyzed yet")
                continue
            self.draw_report(box, report)

    @staticmethod
    def draw_report(layout, report):
        grid = layout.grid_flow(row_major=True, columns=2, even_columns=True, align=True)
        orientable = report.get("orientable")
        rows = (
            ("Genus", str(report.get("genus")) if orientable else f"{report.get('genus')} (orientable parts)"),
            ("Boundary loops", str(report.get("boundary_loops"))),
            ("Components", str(len(report.get("components", [])))),
            ("Orientable", _yes_no(orientable)),
            ("Closed", _yes_no(report.get("closed"))),
            ("Euler characteristic", str(report.get("euler_characteristic"))),
            ("Vertices / edges / faces", f"{report.get('vertices')} / {report.get('edges')} / {report.get('faces')}"),
        )
        for label, value in rows:
            grid.label(text=label)
            grid.label(text=value)
        source = report.get("source", "mesh")
        flags = [source] + (["welded"] if report.get("weld") else [])
        layout.label(text="Read from: " + ", ".join(flags))
        for repair in report.get("repairs", []):
            layout.label(text=f"Repaired: {repair.get('message', repair.get('kind'))}", icon="MODIFIER")
        for warning in report.get("warnings", []):
            layout.label(text=warning.get("message", warning.get("kind", "")), icon="ERROR")


class VIEW3D_PT_genusmap_components(bpy.types.Panel):
    bl_label = "Components"
    bl_idname = "VIEW3D_PT_genusmap_components"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"
    bl_parent_id = "VIEW3D_PT_genusmap_topology"
    bl_options = {"DEFAULT_CLOSED"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and props.stored_report(context.scene, obj.name) is not None

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        report = props.stored_report(context.scene, obj.name)
        preferences = compat.addon_preferences(context)
        limit = preferences.max_components_shown if preferences is not None else 10
        components = report.get("components", [])
        column = layout.column(align=True)
        for component in components[:limit]:
            if component.get("orientable"):
                kind = f"genus {component.get('genus')}"
            else:
                kind = f"non-orientable, {component.get('crosscaps')} crosscap(s)"
            column.label(
                text=f"#{component.get('index')}: {kind}, {component.get('boundary_loops')} boundary loop(s), "
                f"{component.get('faces')} faces"
            )
        if len(components) > limit:
            column.label(text=f"... and {len(components) - limit} more (see Preferences to show more)")


class VIEW3D_PT_genusmap_cut(bpy.types.Panel):
    bl_label = "Cut Handles"
    bl_idname = "VIEW3D_PT_genusmap_cut"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"

    def draw(self, context):
        layout = self.layout
        layout.operator(GENUSMAP_OT_cut_handles.bl_idname, icon="MOD_EDGESPLIT")
        layout.label(text="Marks seams; options in the Adjust Last Operation panel", icon="INFO")


class VIEW3D_PT_genusmap_unwrap(bpy.types.Panel):
    bl_label = "Unwrap"
    bl_idname = "VIEW3D_PT_genusmap_unwrap"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"

    def draw(self, context):
        layout = self.layout
        layout.operator(GENUSMAP_OT_unwrap.bl_idname, icon="UV")
        text = "Selected faces" if context.mode == "EDIT_MESH" else "Selected objects"
        layout.label(text=f"{text}; Esc cancels; options in the Adjust Last Operation panel", icon="INFO")
