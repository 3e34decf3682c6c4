# SPDX-License-Identifier: GPL-3.0-or-later
"""Cut Handles: the operator in object and edit mode, its options, and the cut command line."""

import json
import os
import tempfile
import types
import unittest

import bpy
import numpy as np

from support import (
    CUT_SAMPLES,
    EXPECTED,
    MockLayout,
    OPTIONS,
    as_pairs,
    cut_open_topology,
    decorate,
    genusmap_cli,
    grab_array,
    library_cut,
    open_sample,
    read_obj,
    seam_pairs,
    selected_pairs,
    snapshot,
)


def run_cut(**kwargs):
    return bpy.ops.mesh.genusmap_cut_handles(**kwargs)


def without_seams(data):
    return {key: value for key, value in data.items() if key != "use_seam"}


class CutHandlesTest(unittest.TestCase):
    """Cut Handles writes exactly the library's seams, changes nothing else, and the seams cut each part to a disk."""

    def check_cut(self, name, obj, before, expected_seams, handles_only=False):
        after = snapshot(obj.data)
        self.assertEqual(without_seams(after), without_seams(before), f"{name}: more than use_seam changed")
        self.assertEqual(seam_pairs(obj.data), expected_seams, f"{name}: seams differ from the library's")
        topology = cut_open_topology(obj.data)
        self.assertEqual(len(topology), EXPECTED[name]["components"], f"{name}: cut must not split a component")
        if handles_only:
            for chi, boundaries in topology:
                self.assertGreaterEqual(boundaries, 1, name)
                self.assertEqual((2 - chi - boundaries) // 2, 0, f"{name}: cut along the handle loops is not genus 0")
        else:
            self.assertEqual(topology, [(1, 1)] * len(topology), f"{name}: cut-open components are not disks")

    def test_verification_helper_sees_the_uncut_topology(self):
        """The disk check can fail: without seams it gives chi = 2 - 2g - b and b boundary loops."""
        for name in CUT_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                obj.data.edges.foreach_set("use_seam", np.zeros(len(obj.data.edges), dtype=bool))
                expected = sorted((2 - 2 * g - b, b) for g, b in zip(EXPECTED[name]["component_genus"],
                                  [EXPECTED[name]["boundary_loops"]] * EXPECTED[name]["components"]))
                self.assertEqual(cut_open_topology(obj.data), expected)

    def test_object_mode(self):
        for name in CUT_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                decorate(obj.data)
                expected = as_pairs(library_cut(obj.data)["seams"])
                self.assertTrue(expected, f"{name}: the library found no seams")
                before = snapshot(obj.data)
                self.assertEqual(run_cut(), {"FINISHED"})
                self.check_cut(name, obj, before, expected)

    def test_edit_mode(self):
        for name in CUT_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                decorate(obj.data)
                expected = as_pairs(library_cut(obj.data)["seams"])
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode="EDIT")
                self.assertEqual(run_cut(), {"FINISHED"})
                bpy.ops.object.mode_set(mode="OBJECT")
                self.check_cut(name, obj, before, expected)
                self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")

    def test_keep_existing_seams(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("eight")
                decorate(obj.data)
                existing = seam_pairs(obj.data)
                self.assertTrue(existing)
                expected = as_pairs(library_cut(obj.data)["seams"])
                self.assertFalse(existing <= expected, "the test needs seams the cut does not make")
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode=mode)
                self.assertEqual(run_cut(clear_seams=False), {"FINISHED"})
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual(seam_pairs(obj.data), existing | expected)
                self.assertEqual(without_seams(snapshot(obj.data)), without_seams(before))

    def test_handles_only(self):
        obj = open_sample("eight")
        result = library_cut(obj.data, handles_only=True)
        self.assertEqual(len(result["loops"]), 2, "genus 2: two handle loops")
        before = snapshot(obj.data)
        self.assertEqual(run_cut(handles_only=True), {"FINISHED"})
        self.check_cut("eight", obj, before, as_pairs(result["seams"]), handles_only=True)

    def test_select_seams(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("knot2")
                expected = as_pairs(library_cut(obj.data)["seams"])
                bpy.ops.object.mode_set(mode=mode)
                self.assertEqual(run_cut(select_seams=True), {"FINISHED"})
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual(selected_pairs(obj.data), expected)
                self.assertEqual(seam_pairs(obj.data), expected)

    def test_loop_style_paragraph(self):
        """Para-Graph loops: the library's seams if it supports the mode, else the operator reports its error."""
        for name in CUT_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                before = snapshot(obj.data)
                try:
                    result = library_cut(obj.data, mode="paragraph")
                except ValueError as error:
                    with self.assertRaises(RuntimeError) as caught:
                        run_cut(loop_style="PARAGRAPH")
                    self.assertIn(str(error).splitlines()[0], str(caught.exception))
                    self.assertEqual(snapshot(obj.data), before)
                    continue
                self.assertEqual(run_cut(loop_style="PARAGRAPH"), {"FINISHED"})
                self.check_cut(name, obj, before, as_pairs(result["seams"]))

    def test_prefer_tunnel_loops(self):
        """The operator's Prefer Tunnel Loops writes the library's prefer_tunnels seams (Para-Graph style, where it
        changes the loops of eight and knot2) and still cuts every part to a disk."""
        changed = 0
        for name in CUT_SAMPLES:
            with self.subTest(sample=name):
                obj = open_sample(name)
                before = snapshot(obj.data)
                result = library_cut(obj.data, mode="paragraph", prefer_tunnels=True)
                plain = library_cut(obj.data, mode="paragraph")
                changed += as_pairs(result["seams"]) != as_pairs(plain["seams"])
                self.assertEqual(run_cut(loop_style="PARAGRAPH", prefer_tunnels=True), {"FINISHED"})
                self.check_cut(name, obj, before, as_pairs(result["seams"]))
        self.assertGreater(changed, 0, "prefer_tunnels changed no sample's seams: the test tells nothing apart")

    def test_non_orientable_is_cancelled(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("moebius")
                decorate(obj.data)
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode=mode)
                with self.assertRaises(RuntimeError) as caught:  # bpy.ops turns the ERROR report into RuntimeError
                    run_cut()
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertIn("moebius", str(caught.exception))
                self.assertIn("orientable", str(caught.exception))
                self.assertEqual(snapshot(obj.data), before, "a failed cut must leave the mesh byte-identical")

    def test_one_failure_cancels_every_object(self):
        obj = open_sample("eight")
        with bpy.data.libraries.load(os.path.join(OPTIONS.samples, "moebius.blend")) as (source, target):
            target.objects = ["moebius"]
        moebius = target.objects[0]
        bpy.context.scene.collection.objects.link(moebius)
        moebius.select_set(True)
        before = snapshot(obj.data)
        with self.assertRaises(RuntimeError) as caught:
            run_cut()
        self.assertIn("nothing was changed", str(caught.exception))
        self.assertEqual(snapshot(obj.data), before, "eight was cut although moebius failed")

    def test_sidebar_button(self):
        from importlib import import_module

        panels = import_module(OPTIONS.module + ".ui.view3d_pt_genusmap")
        open_sample("eight")
        layout = MockLayout()
        panels.VIEW3D_PT_genusmap_cut.draw(types.SimpleNamespace(layout=layout), bpy.context)
        self.assertEqual([op.idname for op in layout.operators], ["mesh.genusmap_cut_handles"])




class CutCommandLineTest(unittest.TestCase):
    def test_cut_mesh_file_to_blend(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "x.blend")
            result = genusmap_cli("cut", os.path.join(OPTIONS.meshes, "eight.off"), "--out", out, "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            report = json.loads(result.stdout)
            self.assertEqual(report["genus"], 2)
            self.assertEqual(report["output"], out)
            self.assertTrue(all(component["disk"] for component in report["components"]))
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
        meshes = [obj for obj in bpy.data.objects if obj.type == "MESH"]
        self.assertEqual([obj.name for obj in meshes], ["eight"])
        mesh = meshes[0].data
        self.assertEqual(len(mesh.polygons), 634)
        self.assertEqual(len(seam_pairs(mesh)), report["seam_edges"])
        self.assertGreater(report["seam_edges"], 0)
        self.assertEqual(cut_open_topology(mesh), [(1, 1)])

    def test_cut_blend_to_obj(self):
        import importlib

        package = importlib.import_module(OPTIONS.module)
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "knot2.obj")
            result = genusmap_cli("cut", os.path.join(OPTIONS.samples, "knot2.blend"), "--out", out, "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            report = json.loads(result.stdout)
            written = read_obj(out)
            vertices, faces, lines = written.v.tolist(), written.faces, written.l
            V, F = package.read_mesh(out)  # genusmap's own reader skips the 'l' lines
        self.assertEqual(report["name"], "knot2.blend:knot2")
        self.assertEqual(len(report["components"]), 2)
        self.assertEqual(len(lines), report["seam_edges"])
        self.assertEqual(len(V), len(vertices))
        bpy.ops.wm.read_homefile(use_empty=True)
        mesh = bpy.data.meshes.new("from_obj")
        mesh.from_pydata(vertices, [], faces)
        marked = as_pairs(lines)
        edges = grab_array(mesh.edges, "vertices", np.int32, 2)
        mesh.edges.foreach_set("use_seam", np.array([tuple(sorted(e)) in marked for e in edges.tolist()]))
        self.assertEqual(seam_pairs(mesh), marked, "every 'l' line must be an edge of the polygons")
        self.assertEqual(cut_open_topology(mesh), [(1, 1), (1, 1)])

    def test_cut_failure_writes_nothing(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "m.blend")
            result = genusmap_cli("cut", os.path.join(OPTIONS.meshes, "moebius.obj"), "--out", out, "--json")
            self.assertFalse(os.path.exists(out))
        self.assertNotEqual(result.returncode, 0)
        self.assertEqual(json.loads(result.stdout)["exit_code"], result.returncode)
        self.assertRegex(result.stderr, r"genusmap: cut: \S*moebius\.obj: ")
        self.assertEqual(len([line for line in result.stderr.splitlines() if line.startswith("genusmap:")]), 1)
        self.assertIn("orientable", result.stderr)

    def test_cut_help(self):
        result = genusmap_cli("--help")
        self.assertIn("cut", result.stdout)
        result = genusmap_cli("cut", "--help")
        self.assertEqual(result.returncode, 0)
        for option in ("--out", "--json", "--handles-only", "--mode", "--weld", "'l'"):
            self.assertIn(option, result.stdout)


