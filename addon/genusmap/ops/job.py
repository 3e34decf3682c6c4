# SPDX-License-Identifier: GPL-3.0-or-later
"""The one pattern every genusmap operator follows: plan -> compute -> apply -> report.

1. ``plan_run(context)`` (main thread): read and validate the user's data; returns a ``Planning``. Objects that
   cannot be worked on are refused there with a message, before anything changes.
2. ``compute_plan(plan, progress)`` (a static method, bpy-free): the computation of one plan, in a worker thread
   when the operator was invoked interactively (progress bar, status text, Esc cancels), on the main thread from
   scripts, background mode and the redo panel. It stores its result in the plan.
3. ``apply_plans(context, plans)`` (main thread): writes everything, or raises ValueError / RuntimeError having
   written nothing.
4. ``report_lines(plan)``: ``[(level, text)]`` for the info bar (``core.report.report_lines``).

An operator is ``class GENUSMAP_OT_x(JobOperator, bpy.types.Operator)`` with its properties and these four hooks;
``JobOperator`` supplies ``execute``, ``invoke``, ``modal`` and ``cancel``.
"""

import functools
import threading
from dataclasses import dataclass, field

import bpy

from .. import worker as workers

PROGRESS_STEPS = 1000
# Events the modal handler lets through while the computation runs (view navigation); everything else is swallowed
# so the mesh cannot be edited under the computation.
PASS_THROUGH_EVENTS = {"MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE", "WHEELINMOUSE", "WHEELOUTMOUSE",
                       "TRACKPADPAN", "TRACKPADZOOM", "MOUSEROTATE", "MOUSEMOVE", "INBETWEEN_MOUSEMOVE",
                       "NDOF_MOTION", "WINDOW_DEACTIVATE"}


@dataclass
class Planning:
    """What ``plan_run`` found: the plans to compute (each with a ``name``, the object it names in messages), the
    messages of objects that cannot be worked on, notes reported when the run goes on, and how many objects were
    looked at."""

    plans: list
    failures: list = field(default_factory=list)
    notes: list = field(default_factory=list)  # (level, text)
    objects: int = 0

    @classmethod
    def of_each(cls, objects, plan_one):
        """The plans of ``plan_one(obj)`` for every object; an object it refuses (ValueError or RuntimeError) adds its
        message to the failures instead."""
        planning = cls(plans=[], objects=len(objects))
        for obj in objects:
            try:
                planning.plans.append(plan_one(obj))
            except (ValueError, RuntimeError) as error:
                planning.failures.append(str(error))
        return planning


class JobOperator:
    """Mixin of the genusmap operators (listed before ``bpy.types.Operator``). See the module docstring."""

    run_name = ""  # the run in "<run_name> cancelled ..." (default: bl_label)
    all_or_nothing = True  # one failing object cancels the run (operators that change meshes)
    others_verb = "changed"  # "nothing was changed (the other meshes are <verb> only when all can be)"

    # ------------------------------------------------------------------------------------------ hooks

    def plan_run(self, context):
        raise NotImplementedError

    @staticmethod
    def compute_plan(plan, progress):
        raise NotImplementedError

    def apply_plans(self, context, plans):
        raise NotImplementedError

    def report_lines(self, plan):
        raise NotImplementedError

    # ------------------------------------------------------------------------------------------ synchronous

    def execute(self, context):
        plans = self._begin(context)
        if plans is None:
            return {"CANCELLED"}
        window_manager = context.window_manager

        def show(fraction, stage):  # the native code may report from its own threads: draw only from the main one
            if threading.current_thread() is threading.main_thread():
                window_manager.progress_update(int(fraction * PROGRESS_STEPS))

        worker = self._new_worker(plans, on_progress=show)
        window_manager.progress_begin(0, PROGRESS_STEPS)
        try:
            worker.run()
        finally:
            window_manager.progress_end()
        return self._conclude(context, plans, worker, escaped=False)

    # ------------------------------------------------------------------------------------------ interactive

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        plans = self._begin(context)
        if plans is None:
            return {"CANCELLED"}
        self._plans = plans
        self._worker = self._new_worker(plans)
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
        self._worker.join()
        self._clean_up(context)
        return self._conclude(context, self._plans, self._worker, escaped=True)

    def _show_status(self, context):
        worker = self._worker
        if worker.cancel_requested:
            text = f"{self.bl_label}: cancelling..."
        else:
            stage = f" - {worker.stage}" if worker.stage else ""
            text = f"{self.bl_label}: {worker.fraction * 100:.0f}%{stage}    Esc: cancel"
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

    def _begin(self, context):
        """The plans to compute, or None after reporting why there are none."""
        planning = self.plan_run(context)
        self._object_count = max(planning.objects, len(planning.plans) + len(planning.failures))
        if planning.failures and (self.all_or_nothing or not planning.plans):
            self._refuse(planning.failures)
            return None
        if not planning.plans:
            return None
        for message in planning.failures:
            self.report({"ERROR"}, message)
        for level, text in planning.notes:
            self.report({level}, text)
        return planning.plans

    def _new_worker(self, plans, on_progress=None):
        compute = self.compute_plan  # looked up here, on the main thread: the worker never touches the operator
        return workers.Worker([functools.partial(compute, plan) for plan in plans],
                              name=f"genusmap-{self.bl_idname}", on_progress=on_progress)

    def _refuse(self, messages):
        for message in messages:
            self.report({"ERROR"}, message)
        if self.all_or_nothing and len(messages) < self._object_count:
            self.report({"ERROR"}, f"nothing was changed (the other meshes are {self.others_verb} only when all "
                                   "can be)")
        return {"CANCELLED"}

    def _conclude(self, context, plans, worker, escaped):
        """Apply and report a finished computation, or report why nothing was written."""
        # Esc counts even if it came after the computation had ended but before this timer tick ("cancelling..."
        # was shown): nothing is written.
        if worker.cancelled or worker.cancel_requested:
            how = " (Esc)" if escaped else ""
            self.report({"WARNING"}, f"{self.run_name or self.bl_label} cancelled{how}; nothing was changed")
            return {"CANCELLED"}
        failures = worker.failures
        if failures:
            messages = [_failure_message(plans[index], error) for index, error in failures]
            if self.all_or_nothing or len(failures) == len(plans):
                return self._refuse(messages)
            for message in messages:
                self.report({"ERROR"}, message)
            failed = {index for index, _ in failures}
            plans = [plan for index, plan in enumerate(plans) if index not in failed]
        try:
            self.apply_plans(context, plans)
        except (ValueError, RuntimeError) as error:
            self.report({"ERROR"}, f"{error}; nothing was changed")
            return {"CANCELLED"}
        for plan in plans:
            for level, text in self.report_lines(plan):
                self.report({level}, text)
        return {"FINISHED"}


def _failure_message(plan, error):
    """The message of a failed computation: the error's own (it names the object) for the expected kinds, else the
    object, the kind and the text (a bug, reported rather than lost in the worker thread)."""
    if isinstance(error, (ValueError, RuntimeError)):
        return str(error)
    return f"'{plan.name}': {type(error).__name__}: {error}"
