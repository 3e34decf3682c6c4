# SPDX-License-Identifier: GPL-3.0-or-later
"""The "genusmap" tab of the 3D view sidebar (N panel): last topology report per object with a button to run it,
a Cut Handles button, an Unwrap (any genus) button, Spherical Embedding and Bake Morph."""

import bpy

from .. import compat, props
from ..core import report as reporting
from ..ops.analyze_topology import GENUSMAP_OT_analyze_topology
from ..ops.bake_morph import GENUSMAP_OT_bake_morph
from ..ops.cut_handles import GENUSMAP_OT_cut_handles
from ..ops.spherical_embedding import GENUSMAP_OT_spherical_embedding
from ..ops.unwrap import GENUSMAP_OT_unwrap


LABEL_WIDTH = 44  # characters per label line when the sidebar's width is not known


def _yes_no(value):
    return "yes" if value else "no"


def label_width(context):
    """Characters that fit in one label of the sidebar region (its width over an average glyph width)."""
    region = getattr(context, "region", None)
    if region is None or region.width <= 0:
        return LABEL_WIDTH
    scale = context.preferences.system.ui_scale if context.preferences is not None else 1.0
    return max(20, int(region.width / (7.0 * scale)) - 6)


def draw_wrapped(layout, text, icon, width=LABEL_WIDTH):
    """``text`` as several labels of at most ``width`` characters (Blender cuts a long label off), the icon on the
    first, the others indented to match."""
    column = layout.column(align=True)
    for number, line in enumerate(reporting.wrap_text(text, width)):
        column.label(text=line, icon=icon if number == 0 else "BLANK1")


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
            self.draw_report(box, report, label_width(context))

    @staticmethod
    def draw_report(layout, report, width=LABEL_WIDTH):
        """The report as label pairs (counts of the user's polygons and edges) and wrapped messages of at most
        ``width`` characters per line."""
        grid = layout.grid_flow(row_major=True, columns=2, even_columns=True, align=True)
        components = report.get("components", [])
        non_orientable = [c for c in components if not c.get("orientable")]
        vertices, edges, faces, face_word = reporting.user_counts(report)
        rows = []
        if len(non_orientable) < len(components):  # a genus only where there are orientable components
            rows.append(("Genus", str(report.get("genus")) + (" (orientable parts)" if non_orientable else "")))
        if non_orientable:
            rows.append(("Crosscaps", " + ".join(str(c.get("crosscaps")) for c in non_orientable)))
        rows += [
            ("Boundary loops", str(report.get("boundary_loops"))),
            ("Components", str(len(components))),
            ("Orientable", _yes_no(report.get("orientable"))),
            ("Closed", _yes_no(report.get("closed"))),
            ("Euler characteristic", str(report.get("euler_characteristic"))),
            (f"Vertices / edges / {face_word}", f"{vertices} / {edges} / {faces}"),
        ]
        if face_word == "polygons":
            rows.append(("Triangles", str(report.get("faces"))))
        for label, value in rows:
            grid.label(text=label)
            grid.label(text=value)
        source = report.get("source", "mesh")
        flags = [source] + (["welded"] if report.get("weld") else [])
        layout.label(text="Read from: " + ", ".join(flags))
        for repair in report.get("repairs", []):
            draw_wrapped(layout, f"Repaired: {repair.get('message', repair.get('kind'))}", "MODIFIER", width)
        for warning in report.get("warnings", []):
            draw_wrapped(layout, warning.get("message", warning.get("kind", "")), "ERROR", width)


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
        width = label_width(context)
        for component in components[:limit]:
            if component.get("orientable"):
                kind = f"genus {component.get('genus')}"
            else:
                kind = f"non-orientable, {reporting.plural(component.get('crosscaps'), 'crosscap')}"
            vertices, edges, faces, face_word = reporting.user_counts(component)
            loops = reporting.plural(component.get("boundary_loops"), "boundary loop")
            text = f"#{component.get('index')}: {kind}, {loops}, {reporting.plural(faces, face_word[:-1], face_word)}"
            for number, line in enumerate(reporting.wrap_text(text, width)):
                column.label(text=line if number == 0 else "    " + line)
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
        draw_wrapped(layout, "Marks seams; options in the Adjust Last Operation panel", "INFO", label_width(context))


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
        draw_wrapped(layout, f"{text}; Esc cancels; options in the Adjust Last Operation panel", "INFO",
                     label_width(context))


class VIEW3D_PT_genusmap_sphere(bpy.types.Panel):
    bl_label = "Spherical Embedding"
    bl_idname = "VIEW3D_PT_genusmap_sphere"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"

    def draw(self, context):
        layout = self.layout
        layout.operator(GENUSMAP_OT_spherical_embedding.bl_idname, icon="SPHERE")
        draw_wrapped(layout, "Genus 0: adds the shape key 'Sphere'. Genus n: a collection of n + 1 pieces with "
                     "their spheres and Boolean modifiers; Esc cancels", "INFO",
                     label_width(context))


class VIEW3D_PT_genusmap_morph(bpy.types.Panel):
    bl_label = "Bake Morph"
    bl_idname = "VIEW3D_PT_genusmap_morph"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "genusmap"

    def draw(self, context):
        layout = self.layout
        layout.operator(GENUSMAP_OT_bake_morph.bl_idname, icon="SHAPEKEY_DATA")
        draw_wrapped(layout, "Select the target, then the source (active): a collection that morphs one into the "
                     "other over the frame range, any genus; Esc cancels", "INFO", label_width(context))
