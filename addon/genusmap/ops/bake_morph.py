# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake Morph: the active mesh object (the source) morphs into the other selected one (the target) over a frame
range, genus n into genus m (Lee et al.): a collection with the morphing positive mesh, shape keys and keyframes, one
object per handle part and Boolean modifiers; optionally every frame as a PLY file and the pieces as a glTF file;
landmarks from vertex groups gm_feature_<name> on both objects.

Follows ``job.JobOperator`` (plan, compute in a worker thread with progress and Esc, write all or nothing, report).
"""

import bpy

from ..blender import morphs
from ..core import morph as morphing
from . import job

PATH_TEXT = {
    "linear": ("Straight", "Every vertex of the positive moves on a straight line"),
    "sphere": ("Through a Sphere", "The positive inflates into a round ball half-way and deflates into the target "
               "(for shapes far apart in pose or size, which a straight path would collapse in between)"),
}
EASING_TEXT = {
    "linear": ("Linear", "Every phase at a constant speed"),
    "ease": ("Ease In/Out", "Every phase starts and ends slowly (sine in/out)"),
}


def mesh_pair(context):
    """``(source, target, message)``: the active mesh object and the other selected one, or a message saying why the
    selection is not one pair of mesh objects."""
    selected = [obj for obj in context.selected_objects if obj.type == "MESH"]
    active = context.active_object
    if len(selected) != 2:
        return None, None, (f"Bake Morph needs exactly two selected mesh objects (the active one is the source, the "
                            f"other the target); {len(selected)} selected")
    if active not in selected:
        return None, None, "Bake Morph: make the source the active object (click it last)"
    target = selected[1] if selected[0] == active else selected[0]
    return active, target, None


class GENUSMAP_OT_bake_morph(job.JobOperator, bpy.types.Operator):
    """Morph the active mesh (source) into the other selected mesh (target) over the frame range, any genus into any \
genus: a collection '<source> → <target> morph' with a positive mesh whose 'Target' shape key is keyframed, one \
part per handle that closes or opens, and Exact Boolean modifiers switched on and off with them"""

    bl_idname = "object.genusmap_bake_morph"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}

    use_scene_range: bpy.props.BoolProperty(
        name="Scene Frame Range",
        description="Morph over the scene's frame range (off: the start and end frames below)",
        default=True,
    )
    frame_start: bpy.props.IntProperty(name="Start Frame", description="The frame the morph starts at (the source)",
                                       default=1)
    frame_end: bpy.props.IntProperty(name="End Frame", description="The frame the morph ends at (the target)",
                                     default=250)
    easing: bpy.props.EnumProperty(
        name="Easing",
        description="Speed over each phase of the morph",
        items=[(name.upper(), *EASING_TEXT[name]) for name in morphing.EASINGS],
        default="LINEAR",
    )
    path: bpy.props.EnumProperty(
        name="Path",
        description="The way the positive takes from the source's shape to the target's",
        items=[(name.upper(), *PATH_TEXT[name]) for name in morphing.PATHS],
        default="LINEAR",
    )
    resolution: bpy.props.FloatProperty(
        name="Resolution",
        description="How far the morph's end may stray from the target, as a fraction of the target's bounding-box "
        "diagonal (smaller: a finer common mesh)",
        default=0.001,
        min=morphing.RESOLUTION_MIN,
        max=0.1,
        precision=4,
        step=0.01,
    )
    sequence_folder: bpy.props.StringProperty(
        name="Mesh Sequence",
        description="Bake to a mesh sequence too: a folder for frame_NNNN.ply, one file per frame of the range, the "
        "Booleans applied (empty: no sequence)",
        subtype="DIR_PATH",
        default="",
    )
    gltf_path: bpy.props.StringProperty(
        name="glTF File",
        description="Also export the morph for game engines: a .glb or .gltf file with the pieces' shape keys as "
        "morph targets and their animation (empty: none). glTF cannot express Booleans: the parts are separate "
        "meshes and the positives are not switched, so the file holds the pieces, not the frames",
        subtype="FILE_PATH",
        default="",
    )
    use_landmarks: bpy.props.BoolProperty(
        name="Use Landmarks",
        description="Match vertex groups gm_feature_<name> of the same name on both objects (each group's vertex "
        "of highest weight)",
        default=True,
    )

    pairing: bpy.props.EnumProperty(
        name="Pair Handles",
        description="Which handles of the source become which of the target (the rest close or open)",
        items=[("AUTO", "Automatic", "Pair handles that lie at corresponding places after alignment"),
               ("GROUPS", "By Vertex Groups", "Pair the handles nearest vertex groups gm_hole_<name> of the same "
                "name on both objects"),
               ("NONE", "None", "Every handle of the source closes, every handle of the target opens")],
        default="AUTO",
    )

    run_name = "Bake Morph"

    @classmethod
    def poll(cls, context):
        if context.mode != "OBJECT":
            cls.poll_message_set("Needs object mode")
            return False
        _, _, message = mesh_pair(context)
        if message is not None:
            cls.poll_message_set(message)
            return False
        return True

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "use_scene_range")
        column = layout.column(align=True)
        column.enabled = not self.use_scene_range
        column.prop(self, "frame_start")
        column.prop(self, "frame_end")
        layout.prop(self, "easing")
        layout.prop(self, "path")
        layout.prop(self, "resolution")
        layout.prop(self, "use_landmarks")
        layout.prop(self, "pairing")
        layout.prop(self, "sequence_folder")
        layout.prop(self, "gltf_path")

    def frame_range(self, context):
        if self.use_scene_range:
            return context.scene.frame_start, context.scene.frame_end
        return self.frame_start, self.frame_end

    def plan_run(self, context):
        source, target, message = mesh_pair(context)
        if message is not None:
            return job.Planning(plans=[], failures=[message], objects=1)
        # a '//' path of an unsaved .blend stays relative, which read_morph refuses with the reason
        paths = {key: bpy.path.abspath(text) if text.strip() else None
                 for key, text in (("sequence", self.sequence_folder), ("gltf", self.gltf_path))}
        start, end = self.frame_range(context)
        return job.Planning.of_each([(source, target)], lambda pair: morphs.read_morph(
            *pair, start, end, easing=self.easing.lower(), path=self.path.lower(), resolution=self.resolution,
            use_landmarks=self.use_landmarks, pairing=self.pairing.lower(), **paths))

    @staticmethod
    def compute_plan(plan, progress):
        morphs.compute_morph(plan, progress)

    def apply_plans(self, context, plans):
        morphs.write_all(plans, context.scene)

    def report_lines(self, plan):
        return morphs.report_lines(plan)
