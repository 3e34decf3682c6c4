# SPDX-License-Identifier: GPL-3.0-or-later
"""Unwrap (any genus): the operator, its options, packing, cancelling and failures, and the unwrap command line."""

import json
import os
import tempfile
import types
import unittest

import bpy
import numpy as np

from support import (
    MockLayout,
    OPTIONS,
    UNWRAP_SAMPLES,
    as_pairs,
    cut_open_topology,
    decorate,
    genusmap_cli,
    genusmap_cli_report,
    grab_array,
    library_cut,
    open_sample,
    open_selected_in_mode,
    operator_stub,
    read_obj,
    seam_pairs,
    snapshot,
)


def run_unwrap(**kwargs):
    return bpy.ops.mesh.genusmap_unwrap(**kwargs)


def module(name):
    import importlib

    return importlib.import_module(OPTIONS.module + name)


def without_uvs_and_seams(data):
    return {key: value for key, value in data.items() if key != "use_seam" and not key.startswith("uv")}


def polygon_arrays(mesh):
    return (grab_array(mesh.loops, "vertex_index", np.int32), grab_array(mesh.polygons, "loop_start", np.int32),
            grab_array(mesh.polygons, "loop_total", np.int32))


def triangle_uv_areas(mesh, uv):
    """Signed UV area of every loop triangle (Blender's own triangulation of each polygon), with its polygon."""
    mesh.calc_loop_triangles()
    loops = grab_array(mesh.loop_triangles, "loops", np.int32, 3)
    a, b, c = uv[loops[:, 0]], uv[loops[:, 1]], uv[loops[:, 2]]
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    return area, grab_array(mesh.loop_triangles, "polygon_index", np.int32)


def uv_split_and_interior(mesh, uv, polygon_mask=None):
    """(split, interior) sets of sorted vertex pairs over the edges with exactly two polygons, both in
    ``polygon_mask`` (default: all): ``split`` are those whose two polygons' UVs differ at either end."""
    loop_vertex, loop_start, loop_total = polygon_arrays(mesh)
    following = np.arange(len(loop_vertex)) + 1
    following[loop_start + loop_total - 1] = loop_start
    polygon_of = np.repeat(np.arange(len(loop_start)), loop_total)
    if polygon_mask is None:
        polygon_mask = np.ones(len(loop_start), dtype=bool)
    sides = {}
    for loop, (start, end) in enumerate(zip(loop_vertex.tolist(), loop_vertex[following].tolist())):
        sides.setdefault(tuple(sorted((start, end))), []).append(loop)
    split, interior = set(), set()
    for key, group in sides.items():
        if len(group) != 2 or not polygon_mask[polygon_of[group]].all():
            continue
        interior.add(key)
        at = []
        for loop in group:  # the UV of each end vertex on this side
            at.append({int(loop_vertex[loop]): tuple(uv[loop]),
                       int(loop_vertex[following[loop]]): tuple(uv[following[loop]])})
        if at[0] != at[1]:
            split.add(key)
    return split, interior


def layer_uvs(mesh, name=None):
    layer = mesh.uv_layers[name] if name else mesh.uv_layers.active
    return grab_array(layer.data, "uv", np.float32, 2)


def library_uv_metrics(mesh, uv):
    """genusmap.uv_metrics of the per-loop UVs ``uv`` on the mesh's loop triangles."""
    package = module("")
    mesh.calc_loop_triangles()
    V = grab_array(mesh.vertices, "co", np.float32, 3).astype(np.float64)
    F = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
    loops = grab_array(mesh.loop_triangles, "loops", np.int32, 3)
    return package.uv_metrics(V, F, uv[loops].astype(np.float64))


def clear_seams(mesh):
    mesh.edges.foreach_set("use_seam", np.zeros(len(mesh.edges), dtype=bool))
    mesh.update()


class UnwrapTest(unittest.TestCase):
    """Unwrap writes one finite, flip-free, packed UV per loop, marks exactly the chart boundaries as seams (each
    chart a disk) and changes nothing else; cancelled or failed runs change nothing at all."""

    def check_unwrap(self, name, obj, before, layer=None, polygon_mask=None):
        mesh = obj.data
        self.assertEqual(without_uvs_and_seams(snapshot(mesh, selection="select" in before)),
                         without_uvs_and_seams(before),
                         f"{name}: more than UVs and seams changed")
        uv = layer_uvs(mesh, layer)
        self.assertEqual(len(uv), len(mesh.loops), f"{name}: one UV per loop")
        self.assertTrue(np.isfinite(uv).all(), f"{name}: non-finite UVs")
        area, polygon_of_triangle = triangle_uv_areas(mesh, uv.astype(np.float64))
        chosen = np.ones(len(area), dtype=bool) if polygon_mask is None else polygon_mask[polygon_of_triangle]
        self.assertEqual(int((area[chosen] <= 0).sum()), 0, f"{name}: flipped or degenerate UV triangles")
        loops = np.ones(len(uv), dtype=bool) if polygon_mask is None else np.repeat(polygon_mask,
                                                                                    polygon_arrays(mesh)[2])
        self.assertGreaterEqual(float(uv[loops].min()), -1e-4, f"{name}: UVs not packed into the unit square")
        self.assertLessEqual(float(uv[loops].max()), 1 + 1e-4, f"{name}: UVs not packed into the unit square")
        split, interior = uv_split_and_interior(mesh, uv, polygon_mask)
        self.assertEqual(split, seam_pairs(mesh) & interior, f"{name}: seams differ from the UV chart boundaries")
        if polygon_mask is None:
            metrics = library_uv_metrics(mesh, uv)
            self.assertEqual(metrics["flipped"], 0, f"{name}: genusmap.uv_metrics sees flipped triangles")
            topology = cut_open_topology(mesh)
            self.assertEqual(topology, [(1, 1)] * len(topology), f"{name}: a chart is not a disk")
            self.assertEqual(metrics["charts"], len(topology), f"{name}: UV charts != pieces cut along the seams")
        return uv

    def test_keep_holes_and_angle_preservation(self):
        """Keep Holes leaves holes.blend's 7 holes as holes (no seam needed: the chart is the disk around its longest
        hole); off, seams link them. Angle Preservation lowers the quasi-conformal distortion. All flip-free."""
        results = {}
        for keep in (True, False):
            obj = open_sample("holes")
            clear_seams(obj.data)
            self.assertEqual(run_unwrap(seams="CUT", keep_holes=keep), {"FINISHED"})
            uv = layer_uvs(obj.data, None)
            area, _ = triangle_uv_areas(obj.data, uv.astype(np.float64))
            self.assertEqual(int((area <= 0).sum()), 0, f"keep_holes={keep}: flipped UV triangles")
            results[keep] = len(seam_pairs(obj.data))
        self.assertEqual(results[True], 0)
        self.assertGreater(results[False], 0)
        distortion = {}
        for weight in (0.0, 100.0):
            obj = open_sample("eight")
            clear_seams(obj.data)
            self.assertEqual(run_unwrap(seams="CUT", angle_weight=weight), {"FINISHED"})
            metrics = library_uv_metrics(obj.data, layer_uvs(obj.data, None))
            self.assertEqual(metrics["flipped"], 0)
            distortion[weight] = metrics["quasi_conformal_mean"]
        self.assertLess(distortion[100.0], distortion[0.0])

    def test_cone_seams(self):
        """Cone Seams cut from the boundary to Spot's horns, ears and muzzle: more seam, less distortion, each chart
        still one flip-free disk whose boundary is exactly the marked seams."""
        measured = {}
        for cones in (False, True):
            obj = open_sample("spot")
            clear_seams(obj.data)
            before = snapshot(obj.data)
            self.assertEqual(run_unwrap(seams="CUT", cone_seams=cones), {"FINISHED"})
            self.check_unwrap(f"spot, cone_seams={cones}", obj, before)
            metrics = library_uv_metrics(obj.data, layer_uvs(obj.data, None))
            measured[cones] = (len(seam_pairs(obj.data)), metrics["symmetric_dirichlet"],
                               metrics["quasi_conformal_mean"])
        self.assertGreater(measured[True][0], measured[False][0])
        self.assertLess(measured[True][1], measured[False][1])
        self.assertLess(measured[True][2], measured[False][2])

    def test_registered(self):
        self.assertTrue(hasattr(bpy.types, "MESH_OT_genusmap_unwrap"))
        self.assertEqual(bpy.types.MESH_OT_genusmap_unwrap.bl_options, {"REGISTER", "UNDO"})
        self.assertTrue(hasattr(bpy.types, "VIEW3D_PT_genusmap_unwrap"))
        bpy.ops.wm.read_homefile(use_empty=True)
        self.assertFalse(bpy.ops.mesh.genusmap_unwrap.poll())

    def test_object_mode_cut_automatically(self):
        for name in UNWRAP_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                decorate(obj.data)  # a UV layer (written) and seams every 7th edge (replaced)
                before = snapshot(obj.data)
                self.assertEqual(run_unwrap(seams="CUT"), {"FINISHED"})
                self.check_unwrap(name, obj, before, layer="GenusmapTestUV")
                self.assertEqual([layer.name for layer in obj.data.uv_layers], ["GenusmapTestUV"])
                self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")
                self.assertEqual(len(bpy.data.objects), 1, "temporary object left behind")
                self.assertEqual(bpy.context.view_layer.objects.active, obj)
                self.assertEqual(list(bpy.context.selected_objects), [obj])

    def test_no_uv_map_creates_uvmap(self):
        obj = open_sample("eight")
        while obj.data.uv_layers:
            obj.data.uv_layers.remove(obj.data.uv_layers[0])
        clear_seams(obj.data)
        before = snapshot(obj.data)
        self.assertEqual(run_unwrap(), {"FINISHED"})  # no seams: AUTO cuts automatically
        self.assertEqual([layer.name for layer in obj.data.uv_layers], ["UVMap"])
        self.assertEqual(obj.data.uv_layers.active.name, "UVMap")
        self.check_unwrap("eight", obj, before)
        self.assertTrue(seam_pairs(obj.data), "the automatic cut must mark seams")

    def test_auto_uses_existing_seams(self):
        """Seams that already cut the surface into a disk are used as they are (no seam added or removed)."""
        obj = open_sample("eight")
        existing = as_pairs(library_cut(obj.data)["seams"])
        edges = grab_array(obj.data.edges, "vertices", np.int32, 2)
        obj.data.edges.foreach_set("use_seam", np.array([tuple(sorted(e)) in existing for e in edges.tolist()]))
        before = snapshot(obj.data)
        self.assertEqual(run_unwrap(), {"FINISHED"})
        self.assertEqual(seam_pairs(obj.data), existing)
        self.check_unwrap("eight", obj, before)

    def test_named_uv_map(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("eight")
                decorate(obj.data)
                clear_seams(obj.data)
                original = layer_uvs(obj.data, "GenusmapTestUV").copy()
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode=mode)
                if mode == "EDIT":
                    bpy.ops.mesh.select_all(action="SELECT")
                self.assertEqual(run_unwrap(uv_layer="Genus UVs", mark_seams=False), {"FINISHED"})
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual([layer.name for layer in obj.data.uv_layers], ["GenusmapTestUV", "Genus UVs"])
                self.assertEqual(obj.data.uv_layers.active.name, "GenusmapTestUV",
                                 "the active UV map must stay active")
                self.assertEqual(layer_uvs(obj.data, "GenusmapTestUV").tobytes(), original.tobytes())
                self.assertEqual(snapshot(obj.data)["use_seam"], before["use_seam"], "Mark Seams off: seams unchanged")
                uv = layer_uvs(obj.data, "Genus UVs")
                self.assertTrue(np.isfinite(uv).all())
                area, _ = triangle_uv_areas(obj.data, uv.astype(np.float64))
                self.assertEqual(int((area <= 0).sum()), 0)
                self.assertEqual(library_uv_metrics(obj.data, uv)["flipped"], 0)

    def test_edit_mode_partial_selection(self):
        obj = open_sample("eight")
        mesh = obj.data
        decorate(mesh)
        centers = grab_array(mesh.polygons, "center", np.float32, 3)
        selected = centers[:, 0] < np.median(centers[:, 0])
        mesh.polygons.foreach_set("select", selected)
        loop_vertex, loop_start, loop_total = polygon_arrays(mesh)
        selected_loops = np.repeat(selected, loop_total)
        vertex_select = np.zeros(len(mesh.vertices), dtype=bool)
        vertex_select[loop_vertex[selected_loops]] = True
        mesh.vertices.foreach_set("select", vertex_select)
        edge_select = np.zeros(len(mesh.edges), dtype=bool)
        edge_select[grab_array(mesh.loops, "edge_index", np.int32)[selected_loops]] = True
        mesh.edges.foreach_set("select", edge_select)
        mesh.update()
        bpy.ops.object.mode_set(mode="EDIT")  # the selection as edit mode sees it, in face select mode
        bpy.context.tool_settings.mesh_select_mode = (False, False, True)
        bpy.ops.object.mode_set(mode="OBJECT")
        selected = grab_array(mesh.polygons, "select", bool)
        self.assertTrue(0 < selected.sum() < len(selected))
        before = snapshot(mesh)
        old_uv = layer_uvs(mesh).copy()
        old_uv_select = grab_array(mesh.uv_layers.active.data, "select", bool)
        old_seams = grab_array(mesh.edges, "use_seam", bool)
        bpy.ops.object.mode_set(mode="EDIT")
        self.assertEqual(run_unwrap(seams="CUT"), {"FINISHED"})
        bpy.ops.object.mode_set(mode="OBJECT")
        self.assertEqual(grab_array(mesh.polygons, "select", bool).tolist(), selected.tolist(),
                         "face selection changed")
        self.assertEqual(grab_array(mesh.uv_layers.active.data, "select", bool).tolist(), old_uv_select.tolist(),
                         "UV selection changed")
        self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")
        uv = self.check_unwrap("eight", obj, before, polygon_mask=selected)
        unselected_loops = ~np.repeat(selected, loop_total)
        self.assertEqual(uv[unselected_loops].tobytes(), old_uv[unselected_loops].tobytes(),
                         "UVs of unselected faces changed")
        self.assertFalse(np.array_equal(uv[~unselected_loops], old_uv[~unselected_loops]))
        _, interior = uv_split_and_interior(mesh, uv, selected)
        edges = grab_array(mesh.edges, "vertices", np.int32, 2)
        changed = grab_array(mesh.edges, "use_seam", bool) != old_seams
        self.assertTrue(changed.any())
        self.assertTrue(all(tuple(sorted(pair)) in interior for pair in edges[changed].tolist()),
                        "a seam outside the selected faces changed")

    def test_quads_keep_their_polygons(self):
        bpy.ops.wm.read_homefile(use_empty=True)
        bpy.ops.mesh.primitive_torus_add(major_segments=24, minor_segments=12)
        obj = bpy.context.active_object
        clear_seams(obj.data)
        before = snapshot(obj.data)
        self.assertEqual(set(grab_array(obj.data.polygons, "loop_total", np.int32).tolist()), {4})
        self.assertEqual(run_unwrap(), {"FINISHED"})
        self.assertEqual(set(grab_array(obj.data.polygons, "loop_total", np.int32).tolist()), {4})
        self.assertEqual(len(obj.data.polygons), 24 * 12)
        self.check_unwrap("torus", obj, before)
        self.assertTrue(seam_pairs(obj.data), "a torus needs seams")

    def test_multiple_objects(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("eight")
                with bpy.data.libraries.load(os.path.join(OPTIONS.samples, "bob_small.blend")) as (source, target):
                    target.objects = ["bob_small"]
                bob = target.objects[0]
                bpy.context.scene.collection.objects.link(bob)
                bob.select_set(True)
                befores = {candidate.name: snapshot(candidate.data) for candidate in (obj, bob)}
                bpy.ops.object.mode_set(mode=mode)  # edit mode: both objects (multi-object editing)
                if mode == "EDIT":
                    self.assertTrue(bob.data.is_editmode)
                    bpy.ops.mesh.select_all(action="SELECT")
                self.assertEqual(run_unwrap(seams="CUT"), {"FINISHED"})
                bpy.ops.object.mode_set(mode="OBJECT")
                for candidate in (obj, bob):
                    self.check_unwrap(candidate.name, candidate, befores[candidate.name])

    def test_existing_seams_mode_without_seams_cuts_handles(self):
        obj = open_sample("eight")
        clear_seams(obj.data)
        before = snapshot(obj.data)
        self.assertEqual(run_unwrap(seams="EXISTING"), {"FINISHED"})
        self.check_unwrap("eight", obj, before)
        self.assertTrue(seam_pairs(obj.data), "the handles must be cut inside the chart")

    def test_cancel_leaves_mesh_unchanged(self):
        unwrapping = module(".blender.unwrapping")
        package = module("")
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj, before = open_selected_in_mode("eight", mode)
                calls = []

                def esc_pressed(fraction, stage):
                    calls.append(stage)
                    return False

                with self.assertRaises(package.Cancelled):
                    unwrapping.unwrap_objects(bpy.context, [obj], seams_mode="cut", progress=esc_pressed)
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertTrue(calls, "the progress callback was never called")
                self.assertEqual(snapshot(obj.data, selection=True), before,
                                 "a cancelled unwrap must leave the mesh byte-identical")
                self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")

    def test_worker_thread_cancels(self):
        """The modal operator's worker: Esc (cancel()) while the native code runs ends it with Cancelled and no
        result; without Esc it computes the plan."""
        unwrapping = module(".blender.unwrapping")
        workers = module(".worker")
        obj = open_sample("eight")
        plan = unwrapping.plan_unwrap(obj, seams_mode="cut")

        def unwrap_after_esc(progress):
            worker.cancel()  # as if Esc was pressed right after the computation started
            return unwrapping.compute(plan, progress=progress)

        worker = workers.Worker([unwrap_after_esc])
        worker.start()
        worker.join(timeout=300)
        self.assertFalse(worker.is_alive())
        self.assertTrue(worker.cancelled)
        self.assertEqual(worker.failures, [])
        self.assertIsNone(plan.result)

        finished = workers.Worker([lambda progress: unwrapping.compute(plan, progress=progress)])
        finished.start()
        finished.join(timeout=300)
        self.assertFalse(finished.cancelled)
        self.assertEqual(finished.failures, [])
        self.assertEqual(finished.fraction, 1.0)
        self.assertEqual(finished.results[0]["uv"].shape, (len(plan.region.triangles), 3, 2))
        self.assertEqual(plan.loop_uv.shape, (len(obj.data.loops), 2))

    def test_failure_leaves_mesh_unchanged(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                def break_vertex_17(mesh):
                    co = grab_array(mesh.vertices, "co", np.float32, 3)
                    co[17, 0] = np.nan
                    mesh.vertices.foreach_set("co", co.reshape(-1))
                    mesh.update()

                obj, before = open_selected_in_mode("bob_small", mode, prepare=break_vertex_17)
                with self.assertRaises(RuntimeError) as caught:  # bpy.ops turns the ERROR report into RuntimeError
                    run_unwrap(seams="CUT")
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertIn("bob_small", str(caught.exception))
                self.assertIn("17", str(caught.exception))
                self.assertEqual(snapshot(obj.data, selection=True), before,
                                 "a failed unwrap must leave the mesh byte-identical")
                self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")

    def operator_stub(self, **properties):
        return operator_stub(module(".ops.unwrap").GENUSMAP_OT_unwrap, **properties)

    def test_modal_run_writes_at_the_end_unless_escaped(self):
        """The interactive path (worker thread, then modal timer ticks): Esc pressed after the computation ended but
        before the next tick still writes nothing; without Esc the tick writes the UVs and reports the result."""
        for mode in ("OBJECT", "EDIT"):
            for escape in (True, False):
                with self.subTest(mode=mode, escape=escape):
                    obj, before = open_selected_in_mode("eight", mode)
                    stub = self.operator_stub(seams="CUT")
                    stub._plans = stub._begin(bpy.context)
                    self.assertIsNotNone(stub._plans, stub.reports)
                    stub._worker = stub._new_worker(stub._plans)
                    stub._worker.start()
                    stub._worker.join(timeout=300)  # computed; the next timer tick has not come yet
                    self.assertFalse(stub._worker.is_alive(), "the computation did not end within 300 s")
                    self.assertFalse(stub._worker.cancelled)
                    if escape:
                        esc = types.SimpleNamespace(type="ESC", value="PRESS")
                        self.assertEqual(stub.modal(bpy.context, esc), {"RUNNING_MODAL"})
                    outcome = stub.modal(bpy.context, types.SimpleNamespace(type="TIMER", value="NOTHING"))
                    bpy.ops.object.mode_set(mode="OBJECT")
                    if escape:
                        self.assertEqual(outcome, {"CANCELLED"})
                        self.assertTrue(any("cancelled" in text for _, text in stub.reports), stub.reports)
                        self.assertEqual(snapshot(obj.data, selection=True), before,
                                         "Esc must leave the mesh byte-identical")
                        continue
                    self.assertEqual(outcome, {"FINISHED"}, stub.reports)
                    summary = [text for level, text in stub.reports if "INFO" in level and text.startswith("eight:")]
                    self.assertTrue(summary and "0 flipped" in summary[0] and "symmetric Dirichlet" in summary[0],
                                    stub.reports)
                    self.check_unwrap("eight", obj, before, layer="GenusmapTestUV")

    def test_pack_failure_leaves_mesh_unchanged(self):
        """Blender's Pack Islands failing (edit mode has already written the UVs into the edit mesh then): the
        previous UVs, UV selection and active UV map come back, a UV map created for the run is removed."""
        unwrapping = module(".blender.unwrapping")
        real_bpy = unwrapping.bpy

        class FailingUV:
            def pack_islands(self, **_):
                return {"CANCELLED"}

            def __getattr__(self, name):
                return getattr(real_bpy.ops.uv, name)

        class Ops:
            uv = FailingUV()

            def __getattr__(self, name):
                return getattr(real_bpy.ops, name)

        class Bpy:
            ops = Ops()

            def __getattr__(self, name):
                return getattr(real_bpy, name)

        for mode in ("OBJECT", "EDIT"):
            for layer in ("", "Fresh UVs"):
                with self.subTest(mode=mode, layer=layer):
                    obj, before = open_selected_in_mode("eight", mode)
                    unwrapping.bpy = Bpy()
                    try:
                        with self.assertRaises(RuntimeError) as caught:
                            run_unwrap(seams="CUT", uv_layer=layer)
                    finally:
                        unwrapping.bpy = real_bpy
                    bpy.ops.object.mode_set(mode="OBJECT")
                    self.assertIn("Pack Islands", str(caught.exception))
                    self.assertEqual(snapshot(obj.data, selection=True), before,
                                     "a failed pack must leave the mesh byte-identical")
                    self.assertEqual((len(bpy.data.meshes), len(bpy.data.objects)), (1, 1), "temporaries left")

    def test_redo_panel_shows_every_option(self):
        stub = self.operator_stub()
        stub.layout = MockLayout()
        stub.draw(bpy.context)
        drawn = [name for data, name in stub.layout.props if data is stub]
        properties = [prop.identifier for prop in bpy.ops.mesh.genusmap_unwrap.get_rna_type().properties
                      if prop.identifier != "rna_type"]
        self.assertEqual(sorted(drawn), sorted(properties))
        for name in ("method", "seams", "iterations", "margin", "uv_layer"):  # what the issue asks for
            self.assertIn(name, drawn)

    def test_method_iterations_and_margin_take_effect(self):
        """The redo panel's choices reach the computation: Tutte and Mean Value (circle boundary) are flip-free with
        more distortion than Automatic, no refinement leaves more, a wider margin packs the same chart smaller
        (Blender 3.4's Pack Islands scales the margin with the islands: 0.2 shrinks eight's one chart by about 4%)."""
        measured = {}
        for options in ((), (("method", "TUTTE"),), (("method", "MVC"),), (("iterations", 0),),
                        (("margin", 0.2),)):
            obj = open_sample("eight")
            clear_seams(obj.data)
            before = snapshot(obj.data)
            # no target: the default refines until it stops improving, so "iterations 0" differs by more than luck
            self.assertEqual(run_unwrap(seams="CUT", target_distortion=0.0, **dict(options)), {"FINISHED"})
            uv = self.check_unwrap(f"eight {dict(options)}", obj, before)
            area, _ = triangle_uv_areas(obj.data, uv.astype(np.float64))
            measured[options] = (library_uv_metrics(obj.data, uv)["symmetric_dirichlet"], float(area.sum()))
        automatic = measured[()]
        for options in ((("method", "TUTTE"),), (("method", "MVC"),), (("iterations", 0),)):
            self.assertGreater(measured[options][0], automatic[0] * 1.01, options)
        self.assertLess(abs(measured[(("margin", 0.2),)][0] - automatic[0]), 1e-4 * automatic[0])
        self.assertLess(measured[(("margin", 0.2),)][1], 0.99 * automatic[1])

    def test_ngons_keep_their_polygons(self):
        """A cylinder with 16-gon caps: the caps stay 16-gons and each of their corners gets its own flip-free UV."""
        bpy.ops.wm.read_homefile(use_empty=True)
        bpy.ops.mesh.primitive_cylinder_add(vertices=16, end_fill_type="NGON")
        obj = bpy.context.active_object
        clear_seams(obj.data)
        sizes = grab_array(obj.data.polygons, "loop_total", np.int32).tolist()
        self.assertEqual(sorted(set(sizes)), [4, 16])
        before = snapshot(obj.data)
        self.assertEqual(run_unwrap(), {"FINISHED"})
        self.assertEqual(grab_array(obj.data.polygons, "loop_total", np.int32).tolist(), sizes)
        self.check_unwrap("cylinder", obj, before)
        self.assertTrue(seam_pairs(obj.data), "a closed cylinder needs a seam")

    def test_non_orientable_strip(self):
        """The Moebius strip is opened where its orientation clashes: one flip-free chart, seams marked there."""
        obj = open_sample("moebius")
        clear_seams(obj.data)
        before = snapshot(obj.data)
        self.assertEqual(run_unwrap(), {"FINISHED"})
        self.check_unwrap("moebius", obj, before)
        self.assertTrue(seam_pairs(obj.data), "the strip must be cut where its orientation clashes")

    def test_edit_mode_without_selection_is_cancelled(self):
        open_sample("eight")
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_all(action="DESELECT")
        with self.assertRaises(RuntimeError) as caught:
            run_unwrap()
        bpy.ops.object.mode_set(mode="OBJECT")
        self.assertIn("no faces selected", str(caught.exception))

    def test_sidebar_and_menus(self):
        panels = module(".ui.view3d_pt_genusmap")
        open_sample("eight")
        layout = MockLayout()
        panels.VIEW3D_PT_genusmap_unwrap.draw(types.SimpleNamespace(layout=layout), bpy.context)
        self.assertEqual([op.idname for op in layout.operators], ["mesh.genusmap_unwrap"])
        for menu in ("view3d_mt_uv_map", "view3d_mt_object"):
            layout = MockLayout()
            module(".ui." + menu).draw(types.SimpleNamespace(layout=layout), bpy.context)
            self.assertIn("mesh.genusmap_unwrap", [op.idname for op in layout.operators], menu)


class UnwrapCommandLineTest(unittest.TestCase):
    def test_unwrap_link_holes_and_angle_weight(self):
        seams = {}
        with tempfile.TemporaryDirectory() as folder:
            for flags in ((), ("--link-holes",), ("--angle-weight", "100")):
                out = os.path.join(folder, "holes.obj")
                report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "holes.off"), "--out", out,
                                             "--json", *flags)
                self.assertEqual(report["metrics"]["flipped"], 0, flags)
                self.assertEqual(int((read_obj(out).uv_areas() <= 0).sum()), 0, flags)
                seams[flags] = report["seam_edges"]
            bad = genusmap_cli("unwrap", os.path.join(OPTIONS.meshes, "holes.off"), "--out",
                               os.path.join(folder, "x.obj"), "--angle-weight", "-1")
            self.assertNotEqual(bad.returncode, 0)
        self.assertEqual(seams[()], 0, "kept holes need no seam on holes.off")
        self.assertGreater(seams[("--link-holes",)], 0)

    def test_unwrap_cone_seams_and_target(self):
        """spot.obj: cone seams by default (more seam edges than --no-cone-seams, lower distortion); a target of 0
        refines further; a stretch limit below 1 is refused."""
        reports = {}
        with tempfile.TemporaryDirectory() as folder:
            for flags in ((), ("--no-cone-seams",), ("--target-distortion", "0"), ("--max-stretch", "2")):
                out = os.path.join(folder, "spot.obj")
                reports[flags] = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "spot.obj"), "--out",
                                                     out, "--json", *flags)
                self.assertEqual(reports[flags]["metrics"]["flipped"], 0, flags)
                self.assertEqual(int((read_obj(out).uv_areas() <= 0).sum()), 0, flags)
            bad = genusmap_cli("unwrap", os.path.join(OPTIONS.meshes, "spot.obj"), "--out",
                               os.path.join(folder, "x.obj"), "--max-stretch", "0.5")
            self.assertNotEqual(bad.returncode, 0)
        default, plain = reports[()], reports[("--no-cone-seams",)]
        self.assertGreater(default["seam_edges"], plain["seam_edges"])
        self.assertLess(default["metrics"]["symmetric_dirichlet"], plain["metrics"]["symmetric_dirichlet"])
        self.assertLessEqual(reports[("--target-distortion", "0")]["metrics"]["symmetric_dirichlet"],
                             default["metrics"]["symmetric_dirichlet"])
        self.assertLess(reports[("--max-stretch", "2")]["metrics"]["symmetric_dirichlet"],
                        plain["metrics"]["symmetric_dirichlet"])

    def test_unwrap_mesh_file_to_obj(self):
        package = module("")
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "eight.obj")
            report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out", out,
                                         "--json")
            written = read_obj(out)
            V, VT, faces = written.v, written.vt, written.f
            V2, F2 = package.read_mesh(out)  # genusmap's own reader reads 'f v/vt' faces
        self.assertEqual(report["name"], "eight.off")
        self.assertEqual(report["output"], out)
        self.assertEqual(report["metrics"]["flipped"], 0)
        self.assertGreaterEqual(report["metrics"]["charts"], 1)
        self.assertGreater(report["seam_edges"], 0)
        self.assertIn("timings", report)
        self.assertEqual(len(faces), 634)
        self.assertEqual(len(V), 315)
        self.assertEqual((len(V2), len(F2)), (315, 634))
        self.assertEqual(len(VT), 634 * 3, "one 'vt' per face corner")
        self.assertTrue(all(uv is not None for face in faces for _, uv in face), "every corner needs 'v/vt'")
        self.assertTrue(np.isfinite(VT).all())
        self.assertGreaterEqual(VT.min(), -1e-9)
        self.assertLessEqual(VT.max(), 1 + 1e-9)
        corners = np.array([[uv for _, uv in face] for face in faces])
        a, b, c = VT[corners[:, 0]], VT[corners[:, 1]], VT[corners[:, 2]]
        area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        self.assertEqual(int((area <= 0).sum()), 0, "flipped UV triangles in the OBJ")

    def test_unwrap_polygon_file_keeps_polygons(self):
        """Quads and 5-7-gons of a mesh file stay polygons in the OBJ, each corner with its own 'vt'."""
        package = module("")
        source = os.path.join(OPTIONS.meshes, "double-torus-3-holes.off")
        _, loop_vertices, sizes = package.read_polygons(source)
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "dt.obj")
            report = genusmap_cli_report(self, "unwrap", source, "--out", out, "--json")
            written = read_obj(out)
            V, VT, faces = written.v, written.vt, written.f
        self.assertEqual([len(face) for face in faces], sizes.tolist())
        self.assertEqual([vertex for face in faces for vertex, _ in face], loop_vertices.tolist())
        self.assertEqual(len(VT), int(sizes.sum()))
        self.assertEqual(report["metrics"]["flipped"], 0)
        bpy.ops.wm.read_homefile(use_empty=True)
        mesh = bpy.data.meshes.new("from_obj")
        mesh.from_pydata(V.tolist(), [], [[vertex for vertex, _ in face] for face in faces])
        uv = VT[[uv for face in faces for _, uv in face]]
        area, _ = triangle_uv_areas(mesh, uv)
        self.assertEqual(int((area <= 0).sum()), 0, "flipped UV triangles inside the polygons")

    def test_unwrap_blend_to_blend(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "eight.blend")
            report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.samples, "eight.blend"), "--out", out,
                                         "--json")
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
        self.assertEqual(report["name"], "eight.blend:eight")
        mesh = bpy.data.objects["eight"].data
        self.assertEqual(len(mesh.polygons), 634)
        uv = layer_uvs(mesh)
        self.assertTrue(np.isfinite(uv).all())
        split, interior = uv_split_and_interior(mesh, uv)
        self.assertEqual(split, seam_pairs(mesh) & interior)
        self.assertEqual(len(seam_pairs(mesh)), report["seam_edges"])
        self.assertEqual(cut_open_topology(mesh), [(1, 1)] * report["metrics"]["charts"])
        self.assertEqual(library_uv_metrics(mesh, uv)["flipped"], 0)

    def test_unwrap_mesh_file_to_blend(self):
        """A mesh file unwrapped into a new .blend: one mesh object with a flip-free UV map whose islands are the
        marked seams' charts, each a disk."""
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "eight.blend")
            report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out", out,
                                         "--json")
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
        meshes = [obj.data for obj in bpy.data.objects if obj.type == "MESH"]
        self.assertEqual(len(meshes), 1)
        mesh = meshes[0]
        self.assertEqual((len(mesh.vertices), len(mesh.polygons)), (315, 634))
        uv = layer_uvs(mesh)
        self.assertTrue(np.isfinite(uv).all())
        area, _ = triangle_uv_areas(mesh, uv.astype(np.float64))
        self.assertEqual(int((area <= 0).sum()), 0)
        split, interior = uv_split_and_interior(mesh, uv)
        self.assertEqual(split, seam_pairs(mesh) & interior)
        self.assertEqual(len(seam_pairs(mesh)), report["seam_edges"])
        self.assertEqual(cut_open_topology(mesh), [(1, 1)] * report["metrics"]["charts"])

    def test_unwrap_blend_to_obj(self):
        """A .blend object unwrapped into an OBJ: its polygons with one 'vt' per corner, flip-free, in [0, 1]."""
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "eight.obj")
            report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.samples, "eight.blend"), "--out", out,
                                         "--json")
            written = read_obj(out)
            V, VT, faces = written.v, written.vt, written.f
        self.assertEqual(report["name"], "eight.blend:eight")
        self.assertEqual((len(V), len(faces)), (315, 634))
        self.assertEqual(len(VT), sum(len(face) for face in faces), "one 'vt' per face corner")
        self.assertTrue(all(uv is not None for face in faces for _, uv in face))
        self.assertGreaterEqual(VT.min(), -1e-4)  # packed by Blender's Pack Islands (float32)
        self.assertLessEqual(VT.max(), 1 + 1e-4)
        self.assertEqual(int((written.uv_areas() <= 0).sum()), 0, "flipped UV triangles in the OBJ")

    def test_unwrap_iterations_margin_and_text_report(self):
        """--iterations 0 leaves more distortion, --margin 0.2 packs the chart smaller; without --json the summary
        line says how many triangles flipped and the distortion."""
        measured = {}
        with tempfile.TemporaryDirectory() as folder:
            for flags in ((), ("--iterations", "0"), ("--margin", "0.2")):
                out = os.path.join(folder, "eight.obj")
                report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out", out,
                                             "--json", "--target-distortion", "0", *flags)
                area = read_obj(out).uv_areas()
                self.assertEqual(int((area <= 0).sum()), 0, flags)
                measured[flags] = (report["metrics"]["symmetric_dirichlet"], float(area.sum()))
            text = genusmap_cli("unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out",
                                os.path.join(folder, "text.obj"), "--target-distortion", "0")
        self.assertGreater(measured[("--iterations", "0")][0], measured[()][0] * 1.01)
        self.assertLess(measured[("--margin", "0.2")][1], 0.9 * measured[()][1])
        self.assertEqual(text.returncode, 0, text.stderr[-2000:])
        self.assertIn("0 flipped", text.stdout)
        self.assertIn(f"symmetric Dirichlet {measured[()][0]:.4g}", text.stdout)

    def test_cut_then_unwrap_with_its_seams(self):
        with tempfile.TemporaryDirectory() as folder:
            cut = os.path.join(folder, "cut.obj")
            out = os.path.join(folder, "unwrapped.obj")
            first = genusmap_cli("cut", os.path.join(OPTIONS.meshes, "eight.off"), "--out", cut, "--json")
            self.assertEqual(first.returncode, 0, first.stderr[-2000:])
            second = genusmap_cli("unwrap", cut, "--out", out, "--use-seams", "--json", "--method", "tutte")
            self.assertEqual(second.returncode, 0, second.stderr[-2000:])
            lines = read_obj(out).l
        cut_report, report = json.loads(first.stdout), json.loads(second.stdout)
        self.assertEqual(report["seam_edges"], cut_report["seam_edges"], "the cut's seams already make a disk")
        self.assertEqual(report["added_seam_edges"], 0)
        self.assertEqual(len(lines), report["seam_edges"])
        self.assertEqual(report["metrics"]["flipped"], 0)

    def test_unwrap_failure_writes_nothing(self):
        obj = open_sample("bob_small")
        co = grab_array(obj.data.vertices, "co", np.float32, 3)
        co[17, 0] = np.nan
        obj.data.vertices.foreach_set("co", co.reshape(-1))
        with tempfile.TemporaryDirectory() as folder:
            broken = os.path.join(folder, "broken.blend")
            bpy.ops.wm.save_as_mainfile(filepath=broken, copy=True)
            for out in (os.path.join(folder, "b.obj"), os.path.join(folder, "b.blend")):
                with self.subTest(output=os.path.basename(out)):
                    result = genusmap_cli("unwrap", broken, "--out", out, "--json")
                    self.assertFalse(os.path.exists(out))
                    self.assertNotEqual(result.returncode, 0)
                    self.assertEqual(json.loads(result.stdout)["exit_code"], result.returncode)
                    self.assertIn("genusmap: unwrap: broken.blend:bob_small: ", result.stderr)
                    self.assertIn("vertex 17", result.stderr)
                    self.assertEqual(len([line for line in result.stderr.splitlines()
                                          if line.startswith("genusmap:")]), 1)

    def test_unwrap_help(self):
        result = genusmap_cli("unwrap", "--help")
        self.assertEqual(result.returncode, 0)
        for option in ("--out", "--json", "--method", "--iterations", "--margin", "--use-seams", "vt"):
            self.assertIn(option, result.stdout)
        result = genusmap_cli("unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out", "x.obj",
                              "--method", "nonsense")
        self.assertNotEqual(result.returncode, 0)


