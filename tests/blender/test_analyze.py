# SPDX-License-Identifier: GPL-3.0-or-later
"""Analyze Topology: registration, the samples' topology, the sidebar, modifiers, bad input and the analyze command
line."""

import json
import os
import shutil
import subprocess
import tempfile
import types
import unittest

import bpy
import numpy as np

from support import (
    EXPECTED,
    MockLayout,
    OPTIONS,
    REPAIR_DEMOS,
    decorate,
    genusmap_cli,
    last_report,
    open_sample,
    run_operator,
    snapshot,
)


class RegistrationTest(unittest.TestCase):
    def test_operator_and_ui_registered(self):
        self.assertTrue(hasattr(bpy.types, "MESH_OT_genusmap_analyze_topology"))
        self.assertIn("genusmap_analyze_topology", dir(bpy.ops.mesh))
        self.assertTrue(hasattr(bpy.types, "MESH_OT_genusmap_cut_handles"))
        self.assertEqual(bpy.types.MESH_OT_genusmap_cut_handles.bl_options, {"REGISTER", "UNDO"})
        self.assertTrue(hasattr(bpy.types, "VIEW3D_PT_genusmap_cut"))
        self.assertTrue(hasattr(bpy.types, "VIEW3D_PT_genusmap_topology"))
        self.assertTrue(hasattr(bpy.types.Scene, "genusmap"))
        addon = bpy.context.preferences.addons.get(OPTIONS.module)
        self.assertIsNotNone(addon, "add-on not enabled")
        self.assertEqual(addon.preferences.bl_rna.identifier, "GENUSMAP_AddonPreferences")

    def test_menu_entries(self):
        import importlib

        package = importlib.import_module(OPTIONS.module)
        for menu, draw in package._registered_menus:
            self.assertIn(draw, menu._dyn_ui_initialize())
        self.assertEqual({menu.__name__ for menu, _ in package._registered_menus},
                         {"VIEW3D_MT_object", "VIEW3D_MT_object_animation", "VIEW3D_MT_edit_mesh",
                          "VIEW3D_MT_edit_mesh_edges", "VIEW3D_MT_uv_map"})

    def test_poll_needs_a_mesh(self):
        bpy.ops.wm.read_homefile(use_empty=True)
        self.assertFalse(bpy.ops.mesh.genusmap_analyze_topology.poll())
        self.assertFalse(bpy.ops.mesh.genusmap_cut_handles.poll())

    def test_without_native_module_only_preferences_register(self):
        """Two-stage registration: a package copy without the native module registers the preferences only."""
        package_dir = os.path.join(OPTIONS.build, "python", "genusmap")
        with tempfile.TemporaryDirectory() as temporary:
            copy = os.path.join(temporary, "genusmap")
            shutil.copytree(package_dir, copy, ignore=shutil.ignore_patterns("_genusmap*", "__pycache__"))
            script = (
                "import sys, bpy\n"
                f"sys.path.insert(0, {temporary!r})\n"
                "import genusmap\n"
                "assert not genusmap.native_available(), genusmap.__file__\n"
                "assert genusmap.native_error()\n"
                "from genusmap.preferences import GENUSMAP_AddonPreferences as Preferences\n"
                "genusmap.register()\n"
                "assert Preferences.is_registered, 'preferences not registered'\n"
                "assert not hasattr(bpy.types, 'MESH_OT_genusmap_analyze_topology')\n"
                "assert not hasattr(bpy.types, 'MESH_OT_genusmap_cut_handles')\n"
                "assert not hasattr(bpy.types, 'MESH_OT_genusmap_unwrap')\n"
                "assert not hasattr(bpy.types, 'VIEW3D_PT_genusmap_topology')\n"
                "assert not hasattr(bpy.types.Scene, 'genusmap')\n"
                "genusmap.unregister()\n"
                "assert not Preferences.is_registered, 'preferences still registered'\n"
                "print('TWO-STAGE-OK')\n"
            )
            result = subprocess.run(
                [bpy.app.binary_path, "--background", "--factory-startup", "--python-exit-code", "1",
                 "--python-expr", script], capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 0, result.stdout[-2000:] + result.stderr[-2000:])
        self.assertIn("TWO-STAGE-OK", result.stdout)


class SampleTopologyTest(unittest.TestCase):
    """Analyze Topology on every sample, object mode and edit mode, against MANIFEST.md; the mesh is untouched."""

    def check_expected(self, name, report):
        expected = EXPECTED[name]
        self.assertEqual(report["genus"], expected["genus"], f"{name}: genus")
        self.assertEqual(report["boundary_loops"], expected["boundary_loops"], f"{name}: boundary loops")
        self.assertEqual(len(report["components"]), expected["components"], f"{name}: components")
        self.assertEqual(report["orientable"], expected["orientable"], f"{name}: orientable")
        self.assertEqual(sorted(c["genus"] for c in report["components"] if c["genus"] is not None),
                         sorted(g for g in expected["component_genus"] if g is not None), f"{name}: genus per part")
        if "crosscaps" in expected:
            self.assertEqual([c["crosscaps"] for c in report["components"]], expected["crosscaps"])
        self.assertEqual(report["closed"], expected["boundary_loops"] == 0)
        if expected.get("repaired"):
            self.assertTrue(report["repairs"], f"{name}: the repair must be reported")
        if not expected["orientable"]:
            self.assertTrue(report["warnings"], f"{name}: a non-orientable mesh must be warned about")

    def test_object_mode(self):
        for name in EXPECTED:
            with self.subTest(sample=name):
                obj = open_sample(name)
                decorate(obj.data)
                before = snapshot(obj.data)
                self.assertEqual(run_operator(), {"FINISHED"})
                report = last_report(name)
                self.check_expected(name, report)
                self.assertEqual(report["polygons"], len(obj.data.polygons))
                self.assertEqual(report["source"], "mesh")
                self.assertEqual(snapshot(obj.data), before, f"{name}: mesh data changed")

    def test_edit_mode(self):
        for name in EXPECTED:
            with self.subTest(sample=name):
                obj = open_sample(name)
                decorate(obj.data)
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode="EDIT")
                self.assertEqual(run_operator(), {"FINISHED"})
                report = last_report(name)
                self.assertEqual(report["source"], "edit-mesh")
                self.check_expected(name, report)
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual(snapshot(obj.data), before, f"{name}: mesh data changed by edit-mode analysis")
                self.assertEqual(len(bpy.data.meshes), 1, "temporary mesh left behind")

    def test_edit_mode_sees_unsaved_edits(self):
        """The edit-mode analysis reflects the current edit mesh (one deleted face = one more boundary loop)."""
        import bmesh

        obj = open_sample("eight")
        bpy.ops.object.mode_set(mode="EDIT")
        edit = bmesh.from_edit_mesh(obj.data)
        edit.faces.ensure_lookup_table()
        bmesh.ops.delete(edit, geom=[edit.faces[0]], context="FACES_ONLY")
        bmesh.update_edit_mesh(obj.data)
        self.assertEqual(len(obj.data.polygons), 634, "object data must still be the saved mesh")
        self.assertEqual(run_operator(), {"FINISHED"})
        report = last_report("eight")
        self.assertEqual(report["boundary_loops"], 1)
        self.assertEqual(report["genus"], 2)
        self.assertEqual(report["polygons"], 633)
        self.assertEqual(len(obj.data.polygons), 634, "analysis must not flush the edit mesh into the mesh")
        bpy.ops.object.mode_set(mode="OBJECT")

    def test_multiple_objects(self):
        open_sample("eight")
        path = os.path.join(OPTIONS.samples, "bob_small.blend")
        with bpy.data.libraries.load(path) as (source, target):
            target.objects = ["bob_small"]
        bob = target.objects[0]
        bpy.context.scene.collection.objects.link(bob)
        bob.select_set(True)
        self.assertEqual(run_operator(), {"FINISHED"})
        stored = json.loads(bpy.context.scene.genusmap.last_report_json)
        self.assertEqual(stored["eight"]["genus"], 2)
        self.assertEqual(stored["bob_small"]["genus"], 1)
        self.assertEqual(bpy.context.scene.genusmap.reports["bob_small"].name, "bob_small")

    def test_boundary_loops_use_the_mesh_vertex_indices(self):
        """Boundary loop vertices index the user's mesh, in object and in edit mode (same index space)."""
        from importlib import import_module

        analysis = import_module(OPTIONS.module + ".blender.analysis")
        obj = open_sample("holes")
        mesh = obj.data
        loop_vertex = np.empty(len(mesh.loops), dtype=np.int32)
        mesh.loops.foreach_get("vertex_index", loop_vertex)
        loop_start = np.empty(len(mesh.polygons), dtype=np.int32)
        mesh.polygons.foreach_get("loop_start", loop_start)
        loop_total = np.empty(len(mesh.polygons), dtype=np.int32)
        mesh.polygons.foreach_get("loop_total", loop_total)
        following = np.arange(len(loop_vertex)) + 1
        last = loop_start + loop_total - 1
        following[last] = loop_start
        edges = np.sort(np.stack([loop_vertex, loop_vertex[following]], axis=1), axis=1)
        unique, counts = np.unique(edges, axis=0, return_counts=True)
        boundary_vertices = set(np.unique(unique[counts == 1]).tolist())
        self.assertTrue(boundary_vertices)

        object_mode = analysis.analyze_object(obj)
        bpy.ops.object.mode_set(mode="EDIT")
        edit_mode = analysis.analyze_object(obj)
        bpy.ops.object.mode_set(mode="OBJECT")
        for report in (object_mode, edit_mode):
            loops = report["components"][0]["boundary_loop_vertices"]
            self.assertEqual(len(loops), 7)
            self.assertEqual({int(v) for loop in loops for v in loop}, boundary_vertices)
        self.assertEqual([sorted(map(int, loop)) for loop in object_mode["components"][0]["boundary_loop_vertices"]],
                         [sorted(map(int, loop)) for loop in edit_mode["components"][0]["boundary_loop_vertices"]])

    def test_repair_demo_matches_file_analysis(self):
        import importlib

        genusmap = importlib.import_module(OPTIONS.module)
        for name, relative in REPAIR_DEMOS.items():
            with self.subTest(sample=name):
                vertices, triangles, tri_polygon = genusmap.read_mesh(os.path.join(OPTIONS.meshes, relative),
                                                                       polygons=True)
                from_file = genusmap.analyze(vertices, triangles, tri_polygon=tri_polygon)
                obj = open_sample(name)
                before = snapshot(obj.data)
                for mode in ("OBJECT", "EDIT"):
                    bpy.ops.object.mode_set(mode=mode)
                    self.assertEqual(run_operator(), {"FINISHED"})
                    report = last_report(name)
                    for key in ("genus", "boundary_loops", "orientable", "closed", "euler_characteristic"):
                        self.assertEqual(report[key], from_file[key], f"{name} ({mode}): {key}")
                    self.assertEqual(len(report["components"]), len(from_file["components"]))
                    self.assertTrue(report["repairs"] or report["warnings"],
                                    f"{name}: a mesh with non-manifold vertices must report repairs/warnings")
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual(snapshot(obj.data), before)




class UserInterfaceTest(unittest.TestCase):
    def package(self):
        import importlib

        return importlib.import_module(OPTIONS.module)

    def test_sidebar_shows_last_report(self):
        from importlib import import_module

        panels = import_module(OPTIONS.module + ".ui.view3d_pt_genusmap")
        obj = open_sample("knot2")
        layout = MockLayout()
        panel = types.SimpleNamespace(layout=layout, draw_report=panels.VIEW3D_PT_genusmap_topology.draw_report)
        panels.VIEW3D_PT_genusmap_topology.draw(panel, bpy.context)
        self.assertIn("Not analyzed yet", layout.texts)
        self.assertEqual([op.idname for op in layout.operators], ["mesh.genusmap_analyze_topology"])
        self.assertFalse(panels.VIEW3D_PT_genusmap_components.poll(bpy.context))

        bpy.context.scene.genusmap.use_modifiers = True
        self.assertEqual(run_operator(), {"FINISHED"})
        layout = MockLayout()
        panel.layout = layout
        panels.VIEW3D_PT_genusmap_topology.draw(panel, bpy.context)
        self.assertTrue(layout.operators[0].use_modifiers, "sidebar button must pass the sidebar's options")
        texts = layout.texts
        self.assertIn(obj.name, texts)
        for label, value in (("Genus", "2"), ("Boundary loops", "0"), ("Components", "2"), ("Orientable", "yes")):
            self.assertEqual(texts[texts.index(label) + 1], value, label)

        self.assertTrue(panels.VIEW3D_PT_genusmap_components.poll(bpy.context))
        layout = MockLayout()
        panels.VIEW3D_PT_genusmap_components.draw(types.SimpleNamespace(layout=layout), bpy.context)
        self.assertEqual(len([text for text in layout.texts if text.startswith("#")]), 2)
        self.assertTrue(all("genus 1" in text for text in layout.texts if text.startswith("#")))

    def test_sidebar_shows_repairs_and_non_orientable(self):
        from importlib import import_module

        panels = import_module(OPTIONS.module + ".ui.view3d_pt_genusmap")
        for name, expected in (("pig", "Repaired: "), ("moebius", "no")):
            with self.subTest(sample=name):
                open_sample(name)
                self.assertEqual(run_operator(), {"FINISHED"})
                layout = MockLayout()
                panel = types.SimpleNamespace(layout=layout,
                                              draw_report=panels.VIEW3D_PT_genusmap_topology.draw_report)
                panels.VIEW3D_PT_genusmap_topology.draw(panel, bpy.context)
                if name == "pig":
                    self.assertTrue(any(text.startswith(expected) for text in layout.texts), layout.texts)
                else:
                    self.assertEqual(layout.texts[layout.texts.index("Orientable") + 1], "no")

    def test_menus_and_preferences_draw(self):
        from importlib import import_module

        package = self.package()
        expected = {
            "VIEW3D_MT_object": ["mesh.genusmap_analyze_topology", "mesh.genusmap_cut_handles",
                                 "mesh.genusmap_unwrap", "object.genusmap_spherical_embedding"],
            "VIEW3D_MT_object_animation": ["object.genusmap_bake_morph"],
            "VIEW3D_MT_edit_mesh": ["mesh.genusmap_analyze_topology"],
            "VIEW3D_MT_edit_mesh_edges": ["mesh.genusmap_cut_handles"],
            "VIEW3D_MT_uv_map": ["mesh.genusmap_unwrap", "mesh.genusmap_cut_handles"],
        }
        for menu, draw in package._registered_menus:
            layout = MockLayout()
            draw(types.SimpleNamespace(layout=layout), bpy.context)
            self.assertEqual([op.idname for op in layout.operators], expected[menu.__name__], menu.__name__)
        preferences = import_module(OPTIONS.module + ".preferences").GENUSMAP_AddonPreferences
        layout = MockLayout()
        preferences.draw(types.SimpleNamespace(layout=layout), bpy.context)
        self.assertTrue(any("native module loaded" in text for text in layout.texts), layout.texts)


class ModifierTest(unittest.TestCase):
    def test_subdivision_keeps_genus_and_adds_faces(self):
        for mode in ("OBJECT", "EDIT"):
            with self.subTest(mode=mode):
                obj = open_sample("eight")
                modifier = obj.modifiers.new("Subdivision", "SUBSURF")
                modifier.levels = 1
                before = snapshot(obj.data)
                bpy.ops.object.mode_set(mode=mode)
                self.assertEqual(run_operator(use_modifiers=False), {"FINISHED"})
                plain = last_report("eight")
                self.assertEqual(run_operator(use_modifiers=True), {"FINISHED"})
                evaluated = last_report("eight")
                self.assertEqual(evaluated["source"], "edit-evaluated" if mode == "EDIT" else "evaluated")
                self.assertEqual(plain["genus"], 2)
                self.assertEqual(evaluated["genus"], 2)
                self.assertEqual(evaluated["boundary_loops"], 0)
                self.assertEqual(plain["faces"], 634)
                self.assertEqual(evaluated["faces"], 634 * 3 * 2)  # each triangle -> 3 quads -> 6 triangles
                bpy.ops.object.mode_set(mode="OBJECT")
                self.assertEqual(len(obj.modifiers), 1)
                self.assertEqual(snapshot(obj.data), before)


class InvalidInputTest(unittest.TestCase):
    def assert_cancelled(self, obj, expected_words):
        before = snapshot(obj.data)
        with self.assertRaises(RuntimeError) as caught:  # bpy.ops turns an ERROR report into RuntimeError
            run_operator()
        message = str(caught.exception)
        for word in expected_words:
            self.assertIn(word, message)
        self.assertEqual(snapshot(obj.data), before)
        self.assertEqual(bpy.context.scene.genusmap.last_report_json, "", "a failed run must not store a report")

    def select_only(self, obj):
        for other in bpy.context.view_layer.objects:
            other.select_set(False)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj

    def test_empty_mesh_is_cancelled(self):
        bpy.ops.wm.read_homefile(use_empty=True)
        obj = bpy.data.objects.new("Empty Mesh", bpy.data.meshes.new("Empty Mesh"))
        bpy.context.scene.collection.objects.link(obj)
        self.select_only(obj)
        self.assert_cancelled(obj, ["Empty Mesh", "no faces"])

    def test_loose_edges_only_is_cancelled(self):
        bpy.ops.wm.read_homefile(use_empty=True)
        mesh = bpy.data.meshes.new("Wire")
        mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1), (1, 2)], [])
        obj = bpy.data.objects.new("Wire", mesh)
        bpy.context.scene.collection.objects.link(obj)
        self.select_only(obj)
        self.assert_cancelled(obj, ["Wire", "no faces"])

    def test_mixed_selection_keeps_the_good_reports(self):
        """One empty object among good ones: ERROR for it (bpy.ops raises), the others are analyzed and stored."""
        obj = open_sample("eight")
        empty = bpy.data.objects.new("Empty Mesh", bpy.data.meshes.new("Empty Mesh"))
        bpy.context.scene.collection.objects.link(empty)
        empty.select_set(True)
        before = snapshot(obj.data)
        with self.assertRaises(RuntimeError) as caught:
            run_operator()
        self.assertIn("Empty Mesh", str(caught.exception))
        stored = json.loads(bpy.context.scene.genusmap.last_report_json)
        self.assertEqual(list(stored), ["eight"])
        self.assertEqual(stored["eight"]["genus"], 2)
        self.assertEqual(snapshot(obj.data), before)

    def test_non_finite_vertex_is_cancelled(self):
        obj = open_sample("bob_small")
        co = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
        obj.data.vertices.foreach_get("co", co)
        co[3 * 17] = np.nan
        obj.data.vertices.foreach_set("co", co)
        self.select_only(obj)
        self.assert_cancelled(obj, ["bob_small", "17"])


class CommandLineTest(unittest.TestCase):
    def test_analyze_json(self):
        result = genusmap_cli("analyze", os.path.join(OPTIONS.meshes, "eight.off"), "--json")
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        report = json.loads(result.stdout)
        self.assertEqual(report["name"], "eight.off")
        self.assertEqual(report["genus"], 2)
        self.assertEqual(report["boundary_loops"], 0)
        self.assertEqual(len(report["components"]), 1)

    def test_analyze_blend_json(self):
        result = genusmap_cli("analyze", os.path.join(OPTIONS.samples, "knot2.blend"), "--json")
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        report = json.loads(result.stdout)
        self.assertEqual(report["name"], "knot2.blend:knot2")
        self.assertEqual(report["genus"], 2)
        self.assertEqual(len(report["components"]), 2)

    def test_analyze_several_inputs_and_modifiers(self):
        obj = open_sample("eight")
        obj.modifiers.new("Subdivision", "SUBSURF").levels = 1
        with tempfile.TemporaryDirectory() as folder:
            blend = os.path.join(folder, "eight_subsurf.blend")
            bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
            plain = genusmap_cli("analyze", blend, os.path.join(OPTIONS.meshes, "bob_small.ply"), "--json")
            evaluated = genusmap_cli("analyze", blend, "--json", "--modifiers")
        self.assertEqual(plain.returncode, 0, plain.stderr[-2000:])
        self.assertEqual(evaluated.returncode, 0, evaluated.stderr[-2000:])
        records = json.loads(plain.stdout)
        self.assertEqual([record["name"] for record in records], ["eight_subsurf.blend:eight", "bob_small.ply"])
        self.assertEqual([record["genus"] for record in records], [2, 1])
        self.assertEqual(records[0]["faces"], 634)
        record = json.loads(evaluated.stdout)
        self.assertEqual(record["genus"], 2)
        self.assertEqual(record["faces"], 634 * 6)
        self.assertEqual(record["source"], "evaluated")

    def test_analyze_table(self):
        result = genusmap_cli("analyze", os.path.join(OPTIONS.meshes, "moebius.obj"))
        self.assertEqual(result.returncode, 0, result.stderr[-2000:])
        self.assertIn("moebius.obj", result.stdout)
        self.assertNotIn("Blender quit", result.stdout)

    def test_analyze_missing_file_fails_with_one_line(self):
        result = genusmap_cli("analyze", "/nonexistent/x.off", "--json")
        self.assertNotEqual(result.returncode, 0)
        self.assertEqual(json.loads(result.stdout)["exit_code"], result.returncode)
        self.assertIn("genusmap: analyze: /nonexistent/x.off: no such file", result.stderr)

    def test_missing_build_says_build_first(self):
        with tempfile.TemporaryDirectory() as empty:
            result = genusmap_cli("analyze", os.path.join(OPTIONS.meshes, "eight.off"), env={"GENUSMAP_BUILD": empty})
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("build first", result.stderr)

    def test_help_lists_options(self):
        result = genusmap_cli("--help")
        self.assertEqual(result.returncode, 0)
        self.assertIn("analyze", result.stdout)
        self.assertIn("batch", result.stdout)
        result = genusmap_cli("batch", "--help")
        self.assertEqual(result.returncode, 0)
        for option in ("--json", "--weld", "--modifiers", "DIR"):
            self.assertIn(option, result.stdout)

    def test_batch_goes_on_after_a_broken_file(self):
        with tempfile.TemporaryDirectory() as folder:
            shutil.copy(os.path.join(OPTIONS.meshes, "eight.off"), os.path.join(folder, "a_eight.off"))
            with open(os.path.join(folder, "b_garbage.obj"), "w") as garbage:
                garbage.write("this is not a mesh\n\x00\x01\x02\n")
            shutil.copy(os.path.join(OPTIONS.samples, "bob_small.blend"), os.path.join(folder, "c_bob.blend"))
            result = genusmap_cli("batch", folder, "--json")
        self.assertEqual(result.returncode, 1, result.stderr[-2000:])
        lines = [json.loads(line) for line in result.stdout.splitlines()]
        self.assertEqual([line["name"] for line in lines], ["a_eight.off", "b_garbage.obj", "c_bob.blend:bob_small"])
        self.assertEqual(lines[0]["genus"], 2)
        self.assertIn("error", lines[1])
        self.assertNotIn("error", lines[0])
        self.assertEqual(lines[2]["genus"], 1)
        self.assertIn("[2/3] b_garbage.obj", result.stderr)
        self.assertIn("1 of 3 files failed", result.stderr)


