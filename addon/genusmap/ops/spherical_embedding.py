# SPDX-License-Identifier: GPL-3.0-or-later
"""Spherical Embedding: a ``Sphere`` shape key that morphs each selected genus-0 mesh into its bijective sphere map;
for a genus-n mesh, a collection of its positive mesh and n negative meshes, each with its own ``Sphere`` key, and
Boolean modifiers on the positive that make the mesh again.

Follows ``job.JobOperator`` (plan, compute in a worker thread with progress and Esc, write all or nothing, report).
"""

import bpy

from .. import choices
from ..blender import analysis, spheres
from ..core import api
from . import job


class GENUSMAP_OT_spherical_embedding(job.JobOperator, bpy.types.Operator):
    """Map each selected mesh onto spheres without folds: a genus-0 mesh gets the shape key 'Sphere' (centred on the \
object, radius its RMS distance from the centre); a closed genus-n mesh gets a collection '<object> spheres' with its \
handles removed: a positive mesh and one negative mesh per handle, each with its own 'Sphere' key, and Boolean \
modifiers on the positive that make the object again"""

    bl_idname = "object.genusmap_spherical_embedding"
    bl_label = "Spherical Embedding"
    bl_options = {"REGISTER", "UNDO"}

    mode: bpy.props.EnumProperty(
        name="Mode",
        description="What the map keeps",
        items=choices.enum_items(api.SPHERE_MODES, choices.SPHERE_MODE_TEXT),
        default="CONFORMAL",
    )
    fill_holes: bpy.props.BoolProperty(
        name="Fill Holes",
        description="Close the mesh's holes for the map (the mesh itself keeps them); off: meshes with holes are "
        "refused",
        default=True,
    )
    iterations: bpy.props.IntProperty(
        name="Iterations",
        description="Refinement sweeps over the vertices (0: the mode's default, 10 conformal, 300 area-balanced)",
        default=0,
        min=0,
        max=100000,
    )

    run_name = "Spherical Embedding"
    others_verb = "given their spheres"

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            cls.poll_message_set("Needs object mode (shape keys are added in object mode)")
            return False
        return analysis.poll_mesh_objects(cls, context)

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "mode")
        layout.prop(self, "fill_holes")
        layout.prop(self, "iterations")

    def plan_run(self, context):
        objects = analysis.mesh_objects_in_context(context)
        options = dict(mode=self.mode.lower(), holes="fill" if self.fill_holes else "refuse",
                       iterations=self.iterations or None)
        return job.Planning.of_each(objects, lambda obj: spheres.read_sphere(obj, **options))

    @staticmethod
    def compute_plan(plan, progress):
        spheres.compute_sphere(plan, progress)

    def apply_plans(self, context, plans):
        spheres.write_all(plans)

    def report_lines(self, plan):
        return spheres.report_lines(plan)
