# SPDX-License-Identifier: GPL-3.0-or-later
"""The one operator pattern (plan -> compute in a worker -> apply all or nothing -> report) as every genusmap
operator follows it, driven through its interactive (modal) path headless, and the one writer of new meshes,
objects and shape keys."""

import types
import unittest

import bpy
import numpy as np

from support import (
    OPTIONS,
    as_pairs,
    cut_open_topology,
    grab_array,
    library_cut,
    open_sample,
    open_selected_in_mode,
    operator_stub,
    seam_pairs,
    snapshot,
)

ESC = types.SimpleNamespace(type="ESC", value="PRESS")
TICK = types.SimpleNamespace(type="TIMER", value="NOTHING")


def module(name):
    import importlib

    return importlib.import_module(OPTIONS.module + name)


def operator_class(name):
    """The operator class of each tool by its short name."""
    return {
        "analyze": module(".ops.analyze_topology").GENUSMAP_OT_analyze_topology,
        "cut": module(".ops.cut_handles").GENUSMAP_OT_cut_handles,
        "unwrap": module(".ops.unwrap").GENUSMAP_OT_unwrap,
        "sphere": module(".ops.spherical_embedding").GENUSMAP_OT_spherical_embedding,
    }[name]


def computed_modal_run(test, stub, context):
    """Start the stub's interactive run as ``invoke`` would (plan, then the worker thread) and wait until the
    computation has ended, before the next timer tick. Returns the worker."""
    stub._plans = stub._begin(context)
    test.assertIsNotNone(stub._plans, stub.reports)
    stub._worker = stub._new_worker(stub._plans)
    stub._worker.start()
    stub._worker.join(timeout=300)
    test.assertFalse(stub._worker.is_alive(), "the computation did not end within 300 s")
    return stub._worker


def add_broken_copy(obj, name="broken"):
    """A selected copy ``name`` of ``obj`` with its own mesh whose vertex 17 is NaN: planning accepts it, the
    computation refuses it."""
    broken = obj.copy()
    broken.data = obj.data.copy()
    broken.name = broken.data.name = name
    co = grab_array(broken.data.vertices, "co", np.float32, 3)
    co[17, 0] = np.nan
    broken.data.vertices.foreach_set("co", co.reshape(-1))
    broken.data.update()
    bpy.context.scene.collection.objects.link(broken)
    broken.select_set(True)
    return broken


class OperatorProtocolTest(unittest.TestCase):
    """Every operator through the same modal machinery: Esc after the computation writes nothing, the next timer
    tick without Esc writes and reports, a worker failure and a mesh edited during the run write nothing."""

    def test_every_operator_is_one_job_subclass(self):
        job = module(".ops.job")
        for name in ("analyze", "cut", "unwrap", "sphere"):
            with self.subTest(operator=name):
                cls = operator_class(name)
                self.assertTrue(issubclass(cls, job.JobOperator))
                for method in ("execute", "invoke", "modal", "cancel"):  # all from the mixin, none written again
                    self.assertIs(getattr(cls, method), getattr(job.JobOperator, method), method)

    def test_escape_writes_nothing_and_the_tick_writes_everything(self):
        for name in ("cut", "unwrap", "analyze"):
            for mode in ("OBJECT", "EDIT"):
                for escape in (True, False):
                    with self.subTest(operator=name, mode=mode, escape=escape):
                        obj, before = open_selected_in_mode("eight", mode)
                        stored_before = bpy.context.scene.genusmap.last_report_json
                        stub = operator_stub(operator_class(name), **({"seams": "CUT"} if name == "unwrap" else {}))
                        worker = computed_modal_run(self, stub, bpy.context)
                        self.assertFalse(worker.cancelled)
                        self.assertEqual(worker.failures, [])
                        if escape:
                            self.assertEqual(stub.modal(bpy.context, ESC), {"RUNNING_MODAL"})
                        outcome = stub.modal(bpy.context, TICK)
                        bpy.ops.object.mode_set(mode="OBJECT")
                        if escape:
                            self.assertEqual(outcome, {"CANCELLED"})
                            label = "Unwrap" if name == "unwrap" else stub.bl_label
                            self.assertIn(({"WARNING"}, f"{label} cancelled (Esc); nothing was changed"),
                                          stub.reports)
                            self.assertEqual(snapshot(obj.data, selection=True), before)
                            if name == "analyze":
                                self.assertEqual(bpy.context.scene.genusmap.last_report_json, stored_before)
                            continue
                        self.assertEqual(outcome, {"FINISHED"}, stub.reports)
                        summary = [text for level, text in stub.reports if level == {"INFO"}]
                        self.assertTrue(summary and summary[0].startswith("eight: "), stub.reports)
                        if name == "cut":
                            self.assertIn("genus 2", summary[0])
                            self.assertEqual(seam_pairs(obj.data), as_pairs(library_cut(obj.data)["seams"]))
                            self.assertEqual(cut_open_topology(obj.data), [(1, 1)])
                        elif name == "unwrap":
                            self.assertIn("0 flipped", summary[0])
                            self.assertEqual(cut_open_topology(obj.data), [(1, 1)])
                        else:
                            self.assertTrue(summary[0].startswith("eight: genus 2, 0 boundary loops, 1 component"))
                            self.assertEqual(snapshot(obj.data, selection=True), before)
                            stored = module(".props").stored_report(bpy.context.scene, "eight")
                            self.assertEqual((stored["genus"], stored["boundary_loops"]), (2, 0))

    def test_a_failing_object_cancels_the_run_and_every_mesh_is_kept(self):
        """eight computes, a copy with a NaN vertex fails in the worker: Cut Handles and Unwrap write neither and
        say why; Analyze (which writes no mesh) reports eight and the failure."""
        for name in ("cut", "unwrap", "analyze"):
            with self.subTest(operator=name):
                obj = open_sample("eight")
                broken = add_broken_copy(obj)
                before = (snapshot(obj.data), snapshot(broken.data))
                stub = operator_stub(operator_class(name), **({"seams": "CUT"} if name == "unwrap" else {}))
                worker = computed_modal_run(self, stub, bpy.context)
                self.assertEqual([stub._plans[index].name for index, _ in worker.failures], ["broken"])
                outcome = stub.modal(bpy.context, TICK)
                self.assertEqual((snapshot(obj.data), snapshot(broken.data)), before)
                errors = [text for level, text in stub.reports if level == {"ERROR"}]
                self.assertTrue(errors and errors[0].startswith("'broken': ") and "17" in errors[0], stub.reports)
                if name == "analyze":
                    self.assertEqual(outcome, {"FINISHED"})
                    self.assertEqual(len(errors), 1, stub.reports)
                    stored = module(".props").stored_report(bpy.context.scene, "eight")
                    self.assertEqual(stored["genus"], 2)
                    self.assertIsNone(module(".props").stored_report(bpy.context.scene, "broken"))
                    continue
                self.assertEqual(outcome, {"CANCELLED"})
                verb = {"cut": "cut", "unwrap": "unwrapped"}[name]
                self.assertEqual(errors[-1], f"nothing was changed (the other meshes are {verb} only when all can be)")
                self.assertFalse([text for level, text in stub.reports if level == {"INFO"}], stub.reports)

    def test_a_mesh_edited_during_the_run_is_not_written(self):
        for name in ("cut", "unwrap"):
            with self.subTest(operator=name):
                obj = open_sample("eight")
                stub = operator_stub(operator_class(name), **({"seams": "CUT"} if name == "unwrap" else {}))
                computed_modal_run(self, stub, bpy.context)
                obj.data.vertices.add(1)  # the user (or a script) changed the mesh under the computation
                obj.data.update()
                before = snapshot(obj.data)
                self.assertEqual(stub.modal(bpy.context, TICK), {"CANCELLED"})
                self.assertEqual(snapshot(obj.data), before)
                self.assertTrue(any(level == {"ERROR"} and "the mesh changed while" in text and
                                    text.endswith("; nothing was changed") for level, text in stub.reports),
                                stub.reports)

    def test_refused_before_computing(self):
        """Planning refuses an object it cannot work on before any computation: no worker, nothing written."""
        for name in ("cut", "unwrap", "analyze"):
            with self.subTest(operator=name):
                bpy.ops.wm.read_homefile(use_empty=True)
                mesh = bpy.data.meshes.new("Wire")
                mesh.from_pydata([(0, 0, 0), (1, 0, 0)], [(0, 1)], [])
                obj = bpy.data.objects.new("Wire", mesh)
                bpy.context.scene.collection.objects.link(obj)
                obj.select_set(True)
                stub = operator_stub(operator_class(name))
                self.assertIsNone(stub._begin(bpy.context))
                self.assertTrue(any(level == {"ERROR"} and text.startswith("'Wire' has no faces to")
                                    for level, text in stub.reports), stub.reports)
                self.assertFalse(hasattr(stub, "_worker"))


class NewObjectsTest(unittest.TestCase):
    """blender/new_objects.py: new meshes, objects and shape keys, and nothing left behind when one is refused."""

    def setUp(self):
        bpy.ops.wm.read_homefile(use_empty=True)
        self.new_objects = module(".blender.new_objects")
        self.V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]], dtype=np.float64) + 1e6
        self.loops = np.array([0, 1, 2, 3, 1, 4, 2], dtype=np.int32)
        self.sizes = np.array([4, 3], dtype=np.int32)

    def test_new_mesh_object_holds_the_polygons_seams_and_uvs(self):
        uv = np.arange(14, dtype=np.float64).reshape(7, 2) / 14.0
        obj = self.new_objects.new_mesh_object(bpy.context.scene, "part", self.V, self.loops, self.sizes,
                                               seam_pairs=[[2, 1]], loop_uv=uv, uv_name="UVs")
        mesh = obj.data
        self.assertEqual(grab_array(mesh.polygons, "loop_total", np.int32).tolist(), [4, 3])
        self.assertEqual(grab_array(mesh.loops, "vertex_index", np.int32).tolist(), self.loops.tolist())
        world = grab_array(mesh.vertices, "co", np.float32, 3).astype(np.float64) + np.array(obj.location)
        self.assertTrue(np.allclose(world, self.V, atol=1e-9), "far positions must keep their shape")
        self.assertEqual(seam_pairs(mesh), {(1, 2)})
        self.assertTrue(np.allclose(grab_array(mesh.uv_layers["UVs"].data, "uv", np.float32, 2), uv))
        self.assertIn(obj.name, bpy.context.scene.collection.objects)

    def test_bad_seams_leave_no_mesh_behind(self):
        with self.assertRaisesRegex(ValueError, r"seam \(0, 2\) is not an edge of the mesh"):
            self.new_objects.new_mesh_object(bpy.context.scene, "part", self.V, self.loops, self.sizes,
                                             seam_pairs=[[0, 2]])
        with self.assertRaisesRegex(ValueError, "7 polygon corners in the sizes, but 6 loop vertices"):
            self.new_objects.new_mesh(".x", self.V, self.loops[:6], self.sizes)
        self.assertEqual((len(bpy.data.meshes), len(bpy.data.objects)), (0, 0))

    def test_add_shape_key_adds_basis_and_positions(self):
        obj = self.new_objects.new_mesh_object(bpy.context.scene, "part", self.V, self.loops, self.sizes)
        rest = grab_array(obj.data.vertices, "co", np.float32, 3)
        target = rest * 2.0 + [0.0, 0.0, 1.0]
        key = self.new_objects.add_shape_key(obj, "Morph", target)
        blocks = obj.data.shape_keys.key_blocks
        self.assertEqual([block.name for block in blocks], ["Basis", "Morph"])
        self.assertEqual(key.name, "Morph")
        self.assertTrue(np.array_equal(grab_array(blocks["Basis"].data, "co", np.float32, 3), rest))
        self.assertTrue(np.allclose(grab_array(key.data, "co", np.float32, 3), target))
        self.assertTrue(np.array_equal(grab_array(obj.data.vertices, "co", np.float32, 3), rest), "mesh moved")
        second = self.new_objects.add_shape_key(obj, "Second", rest)  # the Basis is made once
        self.assertEqual([block.name for block in blocks], ["Basis", "Morph", "Second"])
        self.assertEqual(second.relative_key.name, "Basis")

    def test_add_shape_key_refuses_and_changes_nothing(self):
        obj = self.new_objects.new_mesh_object(bpy.context.scene, "part", self.V, self.loops, self.sizes)
        bad = np.zeros((5, 3))
        bad[3, 1] = np.nan
        far = np.zeros((5, 3))
        far[4, 0] = 1e39
        for positions, message in ((np.zeros((4, 3)), r"needs \(5, 3\) positions \(one per vertex\), got \(4, 3\)"),
                                   (np.zeros((5, 2)), r"got \(5, 2\)"),
                                   (bad, "vertex 3 has a position Blender's float32 cannot hold"),
                                   (far, "vertex 4 has a position"),
                                   ("abc", "positions must be an")):
            with self.subTest(message=message):
                with self.assertRaisesRegex(ValueError, f"'part'.*{message}"):
                    self.new_objects.add_shape_key(obj, "Morph", positions)
                self.assertIsNone(obj.data.shape_keys, "a refused shape key must not leave a Basis behind")
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="EDIT")
        try:
            with self.assertRaisesRegex(ValueError, "'part' is in edit mode"):
                self.new_objects.add_shape_key(obj, "Morph", np.zeros((5, 3)))
        finally:
            bpy.ops.object.mode_set(mode="OBJECT")
        self.assertIsNone(obj.data.shape_keys)
