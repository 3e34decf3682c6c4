# SPDX-License-Identifier: GPL-3.0-or-later
"""Unwrap (any genus): UVs for meshes of any genus, cut into disks along existing or automatic seams.

Interactive runs (menus, F3) compute in a thread while a modal handler shows the progress and listens for Esc;
scripts, background mode and the redo panel run ``execute`` synchronously. Either way everything is computed first
and written in one step at the end, so a cancelled or failed run leaves the meshes exactly as they were.
"""

import threading

import bpy

from .. import uvmaps
from ..blender import analysis, unwrapping
from ..core import api

PROGRESS_STEPS = 1000
# Events the modal handler lets through while the unwrap runs (view navigation); everything else is swallowed so
# the mesh cannot be edited under the computation.
PASS_THROUGH_EVENTS = {"MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE", "WHEELINMOUSE", "WHEELOUTMOUSE",
                       "TRACKPADPAN", "TRACKPADZOOM", "MOUSEROTATE", "MOUSEMOVE", "INBETWEEN_MOUSEMOVE",
                       "NDOF_MOTION", "WINDOW_DEACTIVATE"}


class GENUSMAP_OT_unwrap(bpy.types.Operator):
    """UV-unwrap meshes of any genus: cut the handles (or use the existing seams) so that every chart is a disk, \
map each chart flip-free with low distortion, mark the seams and pack the charts (edit mode: the selected faces)"""

    bl_idname = "mesh.genusmap_unwrap"
    bl_label = "Unwrap (any genus)"
    bl_options = {"REGISTER", "UNDO"}

    method: bpy.props.EnumProperty(
        name="Method",
        description="How each chart is mapped to the plane",
        items=(
            ("AUTO", "Automatic", "Free boundary, flip-free symmetric-Dirichlet refinement (lowest distortion)"),
            ("TUTTE", "Tutte", "Uniform weights, boundary fixed on a circle (always flip-free, more distortion)"),
            ("MVC", "Mean Value", "Floater's mean value coordinates, boundary fixed on a circle (flip-free)"),
            ("HARMONIC", "Harmonic", "Cotangent weights, boundary fixed on a circle"),
            ("CONFORMAL", "Conformal", "Spectral conformal map with a free boundary (the energy of Blender's "
             "Conformal, without pins; not guaranteed flip-free)"),
            ("BFF", "Boundary First", "Boundary first flattening: conformal, free boundary keeping its lengths (not "
             "guaranteed flip-free)"),
        ),
        default="AUTO",
    )
    seams: bpy.props.EnumProperty(
        name="Seams",
        description="Where the charts are cut",
        items=(
            ("AUTO", "Automatic", "Use the seams marked on the unwrapped faces if there are any, otherwise cut the "
             "handles automatically"),
            ("EXISTING", "Existing Seams", "The marked seams define the charts; handles are cut only inside charts "
             "that are not yet disks"),
            ("CUT", "Cut Automatically", "Ignore the marked seams (they are replaced when Mark Seams is on) and cut "
             "the handles automatically"),
        ),
        default="AUTO",
    )
    iterations: bpy.props.IntProperty(
        name="Iterations",
        description="Maximum refinement iterations of the Automatic method",
        default=30,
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
        description="With automatic seams, also cut from each chart's boundary to the points where a flattening "
        "would stretch it most (the tip of a nose, ears): more seam, far less distortion. Kept only where the "
        "result is verified flip-free",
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

    @classmethod
    def poll(cls, context):
        return analysis.poll_mesh_objects(cls, context)

    def _settings(self):
        return uvmaps.UnwrapSettings(method=self.method.lower(), iterations=self.iterations,
                                     keep_holes=self.keep_holes, angle_weight=self.angle_weight,
                                     cone_seams=self.cone_seams, max_stretch=self.max_stretch,
                                     target_distortion=self.target_distortion)

    # ------------------------------------------------------------------------------------------ synchronous

    def execute(self, context):
        plans = self._plan(context)
        if plans is None:
            return {"CANCELLED"}
        window_manager = context.window_manager
        window_manager.progress_begin(0, PROGRESS_STEPS)
        try:
            for number, plan in enumerate(plans):
                progress = _main_thread_progress(window_manager, number, len(plans))
                try:
                    unwrapping.compute(plan, self._settings(), progress=progress)
                except api.Cancelled:
                    self.report({"WARNING"}, "Unwrap cancelled; nothing was changed")
                    return {"CANCELLED"}
                except (ValueError, RuntimeError) as error:
                    return self._fail([str(error)], len(plans))
        finally:
            window_manager.progress_end()
        return self._write_and_report(context, plans)

    # ------------------------------------------------------------------------------------------ interactive

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        plans = self._plan(context)
        if plans is None:
            return {"CANCELLED"}
        self._plans = plans
        self._worker = uvmaps.UnwrapWorker(
            [plan.request(self._settings()) for plan in plans]
        )
        window_manager = context.window_manager
        self._timer = window_manager.event_timer_add(0.1, window=context.window)
        window_manager.progress_begin(0, PROGRESS_STEPS)
        window_manager.modal_handler_add(self)
        self._worker.start()
        self._show_status(context)
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        worker = self._worker
        if event.type == "ESC" and event.value == "PRESS" and not worker.cancel_requested:
            worker.cancel()
            self._show_status(context)
            return {"RUNNING_MODAL"}
        if event.type == "TIMER":
            context.window_manager.progress_update(int(worker.fraction * PROGRESS_STEPS))
            if worker.is_alive():
                self._show_status(context)
                return {"RUNNING_MODAL"}
            return self._finish(context)
        if event.type in PASS_THROUGH_EVENTS:
            return {"PASS_THROUGH"}
        return {"RUNNING_MODAL"}

    def cancel(self, context):
        """Blender ends the modal run (e.g. a file is loaded): stop the computation, write nothing."""
        worker = getattr(self, "_worker", None)
        if worker is not None:
            worker.cancel()
            worker.join(timeout=5.0)
        self._clean_up(context)

    def _finish(self, context):
        worker = self._worker
        worker.join()
        self._clean_up(context)
        plans = self._plans
        # Esc counts even if it came after the computation had ended but before this timer tick ("cancelling..."
        # was shown): nothing is written.
        if worker.cancelled or worker.cancel_requested:
            self.report({"WARNING"}, "Unwrap cancelled (Esc); nothing was changed")
            return {"CANCELLED"}
        if worker.error is not None:
            name = plans[worker.failed_index].name
            return self._fail([f"'{name}': {worker.error}"], len(plans))
        try:
            for plan, result in zip(plans, worker.results):
                unwrapping.apply_result(plan, result)
        except (ValueError, RuntimeError) as error:
            return self._fail([str(error)], len(plans))
        return self._write_and_report(context, plans)

    def _show_status(self, context):
        worker = self._worker
        if worker.cancel_requested:
            text = "Unwrap (any genus): cancelling..."
        else:
            stage = f" - {worker.stage}" if worker.stage else ""
            text = f"Unwrap (any genus): {worker.fraction * 100:.0f}%{stage}    Esc: cancel"
        if text == getattr(self, "_status_text", None):
            return  # unchanged: no redraw
        self._status_text = text
        if context.area is not None:
            context.area.header_text_set(text)
        if context.workspace is not None:
            context.workspace.status_text_set(text)

    def _clean_up(self, context):
        window_manager = context.window_manager
        timer = getattr(self, "_timer", None)
        if timer is not None:
            window_manager.event_timer_remove(timer)
            self._timer = None
        window_manager.progress_end()
        if context.area is not None:
            context.area.header_text_set(None)
        if context.workspace is not None:
            context.workspace.status_text_set(None)

    # ------------------------------------------------------------------------------------------ shared

    def _plan(self, context):
        """The plans of every object to unwrap, or None after reporting why there are none / what failed."""
        objects = analysis.mesh_objects_in_context(context)
        plans, failures, skipped = unwrapping.plan_objects(objects, seams_mode=self.seams.lower(),
                                                           uv_layer=self.uv_layer)
        if failures:
            self._fail(failures, len(objects))
            return None
        if not plans:
            for _, message in skipped:
                self.report({"ERROR"}, message)
            return None
        for name, _ in skipped:
            self.report({"INFO"}, f"'{name}': no faces selected, skipped")
        return plans

    def _fail(self, messages, object_count):
        for message in messages:
            self.report({"ERROR"}, message)
        if object_count > 1:
            self.report({"ERROR"}, "nothing was changed (the other meshes are unwrapped only when all can be)")
        return {"CANCELLED"}

    def _write_and_report(self, context, plans):
        try:
            unwrapping.write_plans(context, plans, margin=self.margin, mark_seams=self.mark_seams)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, f"{error}; nothing was changed")
            return {"CANCELLED"}
        for plan in plans:
            self.report({"INFO"}, uvmaps.unwrap_summary_line(plan.result, name=plan.name,
                                                             seams_mode=plan.seams_mode))
            for level, message in uvmaps.unwrap_messages(plan.result, plan.name):
                self.report({level}, message)
        return {"FINISHED"}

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
        row.active = self.seams != "EXISTING" and self.method in ("AUTO", "CONFORMAL", "BFF")
        row.prop(self, "cone_seams")
        row = layout.row()
        row.active = self.seams != "EXISTING" and self.method in ("AUTO", "CONFORMAL", "BFF") and self.cone_seams
        row.prop(self, "max_stretch")
        layout.prop(self, "mark_seams")
        layout.prop(self, "margin")
        layout.prop(self, "uv_layer", icon="GROUP_UVS")


def _main_thread_progress(window_manager, number, count):
    """Progress callback of the synchronous run: shows the progress bar (only from Blender's main thread) and
    never cancels."""
    def progress(fraction, stage):
        if threading.current_thread() is threading.main_thread():
            fraction = min(max(float(fraction), 0.0), 1.0)
            window_manager.progress_update(int((number + fraction) / count * PROGRESS_STEPS))
        return True
    return progress
