# SPDX-License-Identifier: GPL-3.0-or-later
"""The compute step of the operators: tasks run one after another, in a thread or on the caller's thread.

A task is a callable ``task(progress) -> result``; ``progress(fraction, stage)`` returns False once ``cancel()`` was
called, which makes the native code stop with ``genusmap.Cancelled``. Tasks must not touch Blender data (they get
everything they need from the plan made on the main thread), so nothing here imports bpy and plain Python can test
it.
"""

import threading

from .core import api


class Worker(threading.Thread):
    """Runs ``tasks`` in order: ``start()`` in a thread (the modal operator polls ``fraction`` / ``stage``) or
    ``run()`` on the caller's thread (scripts, background mode, redo).

    After it ran: ``results[i]`` of each task, ``errors[i]`` the exception a task raised (None if it did not; the
    other tasks still run, so every failure can be reported), ``cancelled`` True if a task stopped with
    ``genusmap.Cancelled`` or ``cancel()`` came before a task began (the remaining tasks are not run).
    ``on_progress(fraction, stage)``, if given, is called on every progress report (from the thread reporting).
    """

    def __init__(self, tasks, name="genusmap-worker", on_progress=None):
        super().__init__(name=name, daemon=True)
        self.tasks = list(tasks)
        self.results = [None] * len(self.tasks)
        self.errors = [None] * len(self.tasks)
        self.cancelled = False
        self.fraction = 0.0  # over all tasks, in [0, 1]
        self.stage = ""  # the running task's last stage name
        self.on_progress = on_progress
        self._cancel = threading.Event()
        self._index = 0

    def cancel(self):
        """Ask the running task to stop (its next progress call returns False) and skip the others."""
        self._cancel.set()

    @property
    def cancel_requested(self):
        return self._cancel.is_set()

    @property
    def failures(self):
        """[(task index, exception)] of the tasks that raised, in task order."""
        return [(index, error) for index, error in enumerate(self.errors) if error is not None]

    def progress(self, fraction, stage):
        """The progress callback handed to the running task: records how far it got; False once cancelled."""
        count = max(len(self.tasks), 1)
        fraction = min(max(float(fraction), 0.0), 1.0)
        self.fraction = (self._index + fraction) / count
        self.stage = str(stage)
        if self.on_progress is not None:
            self.on_progress(self.fraction, self.stage)
        return not self._cancel.is_set()

    def run(self):
        for index, task in enumerate(self.tasks):
            self._index = index
            if self._cancel.is_set():
                self.cancelled = True
                return
            self.progress(0.0, "")
            try:
                self.results[index] = task(self.progress)
            except api.Cancelled:
                self.cancelled = True
                return
            except Exception as error:  # noqa: BLE001 (handed to the main thread, which reports it)
                self.errors[index] = error
        self.fraction = 1.0
