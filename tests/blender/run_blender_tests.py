# SPDX-License-Identifier: GPL-3.0-or-later
"""Blender tests of the genusmap add-on, run headless:

    BLENDER_USER_SCRIPTS=$(mktemp -d) BLENDER_USER_CONFIG=$(mktemp -d) \
    blender --background --factory-startup --python-exit-code 1 --python tests/blender/run_blender_tests.py -- \
        --zip build/genusmap-0.1.0.zip --samples blend_samples --summary OUT.json

(tests/blender/run.sh does exactly that.) If BLENDER_USER_SCRIPTS / BLENDER_USER_CONFIG are not set, this script
points them at fresh temporary folders itself before installing anything, and never saves preferences, so the
user's Blender configuration is not touched.

Installs the add-on from the zip, checks that it really registered, runs the unittest cases below and writes
{"passed": N, "failed": M, "errors": [...]} to --summary; exit code 1 on any failure.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import traceback
import types
import unittest
import zipfile

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

# Expected topology of every sample, copied from ../shared/meshes/MANIFEST.md
# (genus = sum over orientable components; crosscaps for the non-orientable Moebius strip).
EXPECTED = {
    "eight": dict(genus=2, boundary_loops=0, components=1, orientable=True, component_genus=[2]),
    "double-torus-3-holes": dict(genus=2, boundary_loops=3, components=1, orientable=True, component_genus=[2]),
    "holes": dict(genus=0, boundary_loops=7, components=1, orientable=True, component_genus=[0]),
    "knot2": dict(genus=2, boundary_loops=0, components=2, orientable=True, component_genus=[1, 1]),
    "couplingdown": dict(genus=9, boundary_loops=0, components=1, orientable=True, component_genus=[9]),
    "elephant-with-holes": dict(genus=3, boundary_loops=106, components=1, orientable=True, component_genus=[3]),
    "spot": dict(genus=0, boundary_loops=0, components=1, orientable=True, component_genus=[0]),
    "bob_small": dict(genus=1, boundary_loops=0, components=1, orientable=True, component_genus=[1]),
    "moebius": dict(genus=0, boundary_loops=1, components=1, orientable=False, component_genus=[None], crosscaps=[1]),
    "blobby-shuffled": dict(genus=0, boundary_loops=0, components=1, orientable=True, component_genus=[0],
                            repaired=True),  # 3069 misoriented edges: the analysis must say it re-oriented faces
}
# Repair demo without a clean MANIFEST answer (421 non-manifold vertices): the analysis in Blender must agree
# with the analysis of the original file, and must report what it repaired.
REPAIR_DEMOS = {"pig": "messy/pig.stl"}

OPTIONS = argparse.Namespace(zip=None, samples=None, summary=None, meshes=None, build=None, module=None)


# ----------------------------------------------------------------------------------------------- helpers

def snapshot(mesh, selection=False):
    """Raw bytes of everything the add-on must never change: positions, polygons, edges, seams, UV layers (their
    UVs, select and pin flags, which one is active), hide flags, materials, smooth shading, generic attributes; with
    ``selection`` also the vertex, edge and face selection (tests that select in edit mode select first)."""
    def grab(collection, attribute, dtype, per_item=1):
        buffer = np.empty(len(collection) * per_item, dtype=dtype)
        collection.foreach_get(attribute, buffer)
        return buffer.tobytes()

    data = {
        "co": grab(mesh.vertices, "co", np.float32, 3),
        "loop_vertex": grab(mesh.loops, "vertex_index", np.int32),
        "loop_start": grab(mesh.polygons, "loop_start", np.int32),
        "loop_total": grab(mesh.polygons, "loop_total", np.int32),
        "edge_vertices": grab(mesh.edges, "vertices", np.int32, 2),
        "use_seam": grab(mesh.edges, "use_seam", bool),
        "uv_layers": tuple(layer.name for layer in mesh.uv_layers),
        "uv_active": mesh.uv_layers.active_index,
        "hide": tuple(grab(items, "hide", bool) for items in (mesh.vertices, mesh.edges, mesh.polygons)),
        "material_index": grab(mesh.polygons, "material_index", np.int32),
        "use_smooth": grab(mesh.polygons, "use_smooth", bool),
    }
    if selection:
        data["select"] = tuple(grab(items, "select", bool) for items in (mesh.vertices, mesh.edges, mesh.polygons))
    for layer in mesh.uv_layers:
        data["uv:" + layer.name] = grab(layer.data, "uv", np.float32, 2)
        data["uv_flags:" + layer.name] = tuple(grab(layer.data, flag, bool) for flag in ("select", "pin_uv"))
    fields = {"FLOAT": ("value", np.float32, 1), "INT": ("value", np.int32, 1), "BOOLEAN": ("value", bool, 1),
              "INT8": ("value", np.int8, 1), "FLOAT_VECTOR": ("vector", np.float32, 3),
              "FLOAT2": ("vector", np.float32, 2), "FLOAT_COLOR": ("color", np.float32, 4),
              "BYTE_COLOR": ("color", np.float32, 4)}
    # Generic attributes the user made. Left out: internal ones (".select_vert", ".hide_*", ".vs.*" ...), built-in
    # ones Blender creates and drops on an edit-mode round trip (compared through their own keys above) and UV maps
    # (generic attributes from Blender 3.5 on, compared above).
    built_in = {"position", "material_index", "sharp_face", "sharp_edge", "crease", "bevel_weight_edge"}
    uv_names = {layer.name for layer in mesh.uv_layers}
    for attribute in mesh.attributes:
        if attribute.name.startswith(".") or attribute.name in built_in or attribute.name in uv_names:
            continue
        field = fields.get(attribute.data_type)
        if field:
            value = grab(attribute.data, *field)
        elif attribute.data_type == "STRING":
            value = tuple(item.value for item in attribute.data)
        else:
            raise AssertionError(f"snapshot: attribute '{attribute.name}' has a type it cannot compare "
                                 f"({attribute.data_type})")
        data["attribute:" + attribute.name] = (attribute.domain, attribute.data_type, value)
    return data


def select_everything(mesh):
    """Select every vertex, edge and face (object mode), as edit mode's Select All would."""
    for items in (mesh.vertices, mesh.edges, mesh.polygons):
        items.foreach_set("select", np.ones(len(items), dtype=bool))
    mesh.update()


def decorate(mesh):
    """Give the mesh a UV layer and a few seams so the no-change checks cover them too."""
    layer = mesh.uv_layers.new(name="GenusmapTestUV")
    uv = np.random.default_rng(1).random(len(mesh.loops) * 2).astype(np.float32)
    layer.data.foreach_set("uv", uv)
    seams = np.zeros(len(mesh.edges), dtype=bool)
    seams[::7] = True
    mesh.edges.foreach_set("use_seam", seams)
    mesh.update()


def open_sample(name):
    path = os.path.join(OPTIONS.samples, name + ".blend")
    bpy.ops.wm.open_mainfile(filepath=path, load_ui=False)
    obj = bpy.data.objects[name]
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def open_selected_in_mode(name, mode, prepare=None):
    """(obj, before): sample `name` with a UV layer and seams (decorate), `prepare(mesh)` applied if given, everything
    selected, its snapshot with the selection taken, then `mode` entered: for runs that must change nothing."""
    obj = open_sample(name)
    decorate(obj.data)
    if prepare is not None:
        prepare(obj.data)
    select_everything(obj.data)
    before = snapshot(obj.data, selection=True)
    bpy.ops.object.mode_set(mode=mode)
    return obj, before


def run_operator(**kwargs):
    return bpy.ops.mesh.genusmap_analyze_topology(**kwargs)


def last_report(name):
    stored = json.loads(bpy.context.scene.genusmap.last_report_json)
    return stored[name]


def genusmap_cli(*args, env=None):
    environment = dict(os.environ)
    environment["GENUSMAP_BUILD"] = OPTIONS.build
    environment.update(env or {})
    return subprocess.run(
        [os.path.join(REPO, "bin", "genusmap"), *args],
        capture_output=True, text=True, env=environment, timeout=600,
    )


def genusmap_cli_report(test, *args):
    """Run the command line (with --json among args), require success, return its JSON report."""
    result = genusmap_cli(*args)
    test.assertEqual(result.returncode, 0, result.stderr[-2000:])
    return json.loads(result.stdout)


def grab_array(collection, attribute, dtype, per_item=1):
    buffer = np.empty(len(collection) * per_item, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer.reshape(-1, per_item) if per_item > 1 else buffer


def seam_pairs(mesh):
    """The mesh's seam edges as a set of sorted vertex pairs."""
    edges = grab_array(mesh.edges, "vertices", np.int32, 2)
    marked = grab_array(mesh.edges, "use_seam", bool)
    return {tuple(sorted(pair)) for pair in edges[marked].tolist()}


def selected_pairs(mesh):
    edges = grab_array(mesh.edges, "vertices", np.int32, 2)
    selected = grab_array(mesh.edges, "select", bool)
    return {tuple(sorted(pair)) for pair in edges[selected].tolist()}


def library_cut(mesh, **options):
    """genusmap.cut_handles on the object-mode mesh (read here with foreach_get, not through the add-on)."""
    import importlib

    package = importlib.import_module(OPTIONS.module)
    mesh.calc_loop_triangles()
    V = grab_array(mesh.vertices, "co", np.float32, 3).astype(np.float64)
    F = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
    tri_polygon = grab_array(mesh.loop_triangles, "polygon_index", np.int32)
    return package.cut_handles(V, F, tri_polygon=tri_polygon, **options)


def as_pairs(seams):
    return {tuple(sorted(pair)) for pair in np.asarray(seams).reshape(-1, 2).tolist()}


class UnionFind:
    def __init__(self, size):
        self.parent = list(range(size))

    def find(self, item):
        parent = self.parent
        while parent[item] != item:
            parent[item] = parent[parent[item]]
            item = parent[item]
        return item

    def union(self, first, second):
        first, second = self.find(first), self.find(second)
        if first != second:
            self.parent[first] = second


def cut_open_topology(mesh):
    """[(euler characteristic, boundary loops)] per component of ``mesh`` cut open along its seam edges.

    Independent of genusmap: every polygon corner starts as its own vertex; corners of the same vertex are merged
    across each edge that two polygons share and that is not a seam. A component is a disk iff it gives (1, 1).
    """
    loop_vertex = grab_array(mesh.loops, "vertex_index", np.int32)
    loop_start = grab_array(mesh.polygons, "loop_start", np.int32)
    loop_total = grab_array(mesh.polygons, "loop_total", np.int32)
    following = np.arange(len(loop_vertex)) + 1
    following[loop_start + loop_total - 1] = loop_start
    polygon_of = np.repeat(np.arange(len(loop_start)), loop_total).tolist()
    start, end, following = loop_vertex.tolist(), loop_vertex[following].tolist(), following.tolist()
    cut = seam_pairs(mesh)
    sides = {}
    for side in range(len(start)):
        sides.setdefault(tuple(sorted((start[side], end[side]))), []).append(side)

    def corner(side, vertex):  # the polygon corner of ``side``'s polygon at ``vertex``
        return side if start[side] == vertex else following[side]

    corners, polygons = UnionFind(len(start)), UnionFind(len(loop_start))
    glued, open_sides = [], []
    for key, group in sides.items():
        if len(group) == 2 and key not in cut:
            first, second = group
            glued.append(first)
            polygons.union(polygon_of[first], polygon_of[second])
            for vertex in key:
                corners.union(corner(first, vertex), corner(second, vertex))
        else:
            open_sides.extend(group)
    per_component = {}

    def component(side):
        return per_component.setdefault(polygons.find(polygon_of[side]),
                                         dict(faces=set(), vertices=set(), edges=0, open=[]))

    for side in range(len(start)):
        entry = component(side)
        entry["faces"].add(polygon_of[side])
        entry["vertices"].add(corners.find(side))
    for side in glued:
        component(side)["edges"] += 1
    for side in open_sides:
        entry = component(side)
        entry["edges"] += 1
        entry["open"].append((corners.find(side), corners.find(following[side])))
    result = []
    for entry in per_component.values():
        chi = len(entry["vertices"]) - entry["edges"] + len(entry["faces"])
        ends = sorted({vertex for pair in entry["open"] for vertex in pair})
        index = {vertex: number for number, vertex in enumerate(ends)}
        loops = UnionFind(len(ends))
        for first, second in entry["open"]:
            loops.union(index[first], index[second])
        result.append((chi, len({loops.find(number) for number in range(len(ends))})))
    return sorted(result)


# ----------------------------------------------------------------------------------------------- tests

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
                         {"VIEW3D_MT_object", "VIEW3D_MT_edit_mesh", "VIEW3D_MT_edit_mesh_edges", "VIEW3D_MT_uv_map"})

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


class MockLayout:
    """Stands in for bpy.types.UILayout (panels cannot draw in background mode): records every label text."""

    def __init__(self, texts=None):
        self.texts = texts if texts is not None else []
        self.operators = []
        self.props = []  # (data, property name) of every prop() drawn

    def __getattr__(self, name):
        def method(*args, **kwargs):
            if "text" in kwargs:
                self.texts.append(kwargs["text"])
            if name == "operator":
                properties = types.SimpleNamespace(idname=args[0])
                self.operators.append(properties)
                return properties
            if name == "prop":
                self.props.append((args[0], args[1]))
            child = MockLayout(self.texts)
            child.operators = self.operators
            child.props = self.props
            return child
        return method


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
                                 "mesh.genusmap_unwrap"],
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
        self.assertEqual(result.stdout, "")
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


CUT_SAMPLES = ("eight", "double-torus-3-holes", "knot2")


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


def read_obj_with_lines(path):
    """(V, faces, line pairs) of an OBJ file, 0-based (a tiny reader for the CLI test)."""
    vertices, faces, lines = [], [], []
    with open(path) as stream:
        for text in stream:
            fields = text.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertices.append([float(value) for value in fields[1:4]])
            elif fields[0] == "f":
                faces.append([int(value.split("/")[0]) - 1 for value in fields[1:]])
            elif fields[0] == "l":
                lines.append([int(value) - 1 for value in fields[1:]])
    return vertices, faces, lines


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
            vertices, faces, lines = read_obj_with_lines(out)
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
        self.assertEqual(result.stdout, "")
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


UNWRAP_SAMPLES = ("eight", "double-torus-3-holes")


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
        """The modal operator's worker: Esc (cancel()) while the native code runs ends it with Cancelled."""
        unwrapping = module(".blender.unwrapping")
        uvmaps = module(".uvmaps")
        package = module("")
        obj = open_sample("eight")
        plan = unwrapping.plan_unwrap(obj, seams_mode="cut")

        def unwrap_after_esc(**request):
            worker.cancel()  # as if Esc was pressed right after the computation started
            return package.unwrap(**request)

        worker = uvmaps.UnwrapWorker([plan.request()], unwrap=unwrap_after_esc)
        worker.start()
        worker.join(timeout=300)
        self.assertFalse(worker.is_alive())
        self.assertTrue(worker.cancelled)
        self.assertIsNone(worker.error)
        self.assertEqual(worker.results, [])

        finished = uvmaps.UnwrapWorker([plan.request()])
        finished.start()
        finished.join(timeout=300)
        self.assertFalse(finished.cancelled)
        self.assertIsNone(finished.error)
        self.assertEqual(len(finished.results), 1)
        self.assertEqual(finished.fraction, 1.0)
        self.assertEqual(finished.results[0]["uv"].shape, (len(plan.region.triangles), 3, 2))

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
        """The operator's own methods on a stand-in instance (an operator cannot be created outside a run), with
        its properties' defaults and a list of its reports: drives the interactive path headless."""
        operator = module(".ops.unwrap").GENUSMAP_OT_unwrap
        values = {prop.identifier: prop.default for prop in bpy.ops.mesh.genusmap_unwrap.get_rna_type().properties
                  if prop.identifier != "rna_type"}
        values.update(properties)
        stub = types.SimpleNamespace(reports=[], _timer=None, **values)
        stub.report = lambda level, text: stub.reports.append((set(level), text))
        for name in ("_plan", "_fail", "_write_and_report", "_finish", "_clean_up", "_show_status", "_settings",
                     "modal", "draw"):
            setattr(stub, name, types.MethodType(getattr(operator, name), stub))
        return stub

    def test_modal_run_writes_at_the_end_unless_escaped(self):
        """The interactive path (worker thread, then modal timer ticks): Esc pressed after the computation ended but
        before the next tick still writes nothing; without Esc the tick writes the UVs and reports the result."""
        uvmaps = module(".uvmaps")
        for mode in ("OBJECT", "EDIT"):
            for escape in (True, False):
                with self.subTest(mode=mode, escape=escape):
                    obj, before = open_selected_in_mode("eight", mode)
                    stub = self.operator_stub(seams="CUT")
                    stub._plans = stub._plan(bpy.context)
                    self.assertIsNotNone(stub._plans, stub.reports)
                    stub._worker = uvmaps.UnwrapWorker([plan.request(stub._settings()) for plan in stub._plans])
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


def read_obj_with_uvs(path):
    """(V, VT, faces as [(vertex, uv)...]) of an OBJ file, 0-based."""
    vertices, texture, faces = [], [], []
    with open(path) as stream:
        for text in stream:
            fields = text.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertices.append([float(value) for value in fields[1:4]])
            elif fields[0] == "vt":
                texture.append([float(value) for value in fields[1:3]])
            elif fields[0] == "f":
                corners = [value.split("/") for value in fields[1:]]
                faces.append([(int(c[0]) - 1, int(c[1]) - 1 if len(c) > 1 and c[1] else None) for c in corners])
    return np.array(vertices), np.array(texture), faces


def obj_uv_areas(VT, faces):
    """Signed 'vt' area of every triangle of an OBJ read by read_obj_with_uvs (fan-triangulated polygons)."""
    corners = np.array([[face[0][1], face[k][1], face[k + 1][1]] for face in faces for k in range(1, len(face) - 1)])
    a, b, c = VT[corners[:, 0]], VT[corners[:, 1]], VT[corners[:, 2]]
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


class UnwrapCommandLineTest(unittest.TestCase):
    def test_unwrap_link_holes_and_angle_weight(self):
        seams = {}
        with tempfile.TemporaryDirectory() as folder:
            for flags in ((), ("--link-holes",), ("--angle-weight", "100")):
                out = os.path.join(folder, "holes.obj")
                report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "holes.off"), "--out", out,
                                             "--json", *flags)
                self.assertEqual(report["metrics"]["flipped"], 0, flags)
                self.assertEqual(int((obj_uv_areas(*read_obj_with_uvs(out)[1:]) <= 0).sum()), 0, flags)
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
                self.assertEqual(int((obj_uv_areas(*read_obj_with_uvs(out)[1:]) <= 0).sum()), 0, flags)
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
            V, VT, faces = read_obj_with_uvs(out)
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
            V, VT, faces = read_obj_with_uvs(out)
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
            V, VT, faces = read_obj_with_uvs(out)
        self.assertEqual(report["name"], "eight.blend:eight")
        self.assertEqual((len(V), len(faces)), (315, 634))
        self.assertEqual(len(VT), sum(len(face) for face in faces), "one 'vt' per face corner")
        self.assertTrue(all(uv is not None for face in faces for _, uv in face))
        self.assertGreaterEqual(VT.min(), -1e-4)  # packed by Blender's Pack Islands (float32)
        self.assertLessEqual(VT.max(), 1 + 1e-4)
        self.assertEqual(int((obj_uv_areas(VT, faces) <= 0).sum()), 0, "flipped UV triangles in the OBJ")

    def test_unwrap_iterations_margin_and_text_report(self):
        """--iterations 0 leaves more distortion, --margin 0.2 packs the chart smaller; without --json the summary
        line says how many triangles flipped and the distortion."""
        measured = {}
        with tempfile.TemporaryDirectory() as folder:
            for flags in ((), ("--iterations", "0"), ("--margin", "0.2")):
                out = os.path.join(folder, "eight.obj")
                report = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.meshes, "eight.off"), "--out", out,
                                             "--json", "--target-distortion", "0", *flags)
                area = obj_uv_areas(*read_obj_with_uvs(out)[1:])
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
            lines = read_obj_with_lines(out)[2]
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
                    self.assertEqual(result.stdout, "")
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


# ----------------------------------------------------------------------------------------------- runner

def parse_arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="run_blender_tests.py", description="genusmap Blender tests")
    parser.add_argument("--zip", required=True, help="add-on zip, e.g. build/genusmap-0.1.0.zip")
    parser.add_argument("--samples", default=os.path.join(REPO, "blend_samples"), help="folder of sample .blend files")
    parser.add_argument("--summary", help="write {passed, failed, errors} JSON here")
    parser.add_argument("--meshes", default=os.path.join(REPO, "..", "shared", "meshes"),
                        help="shared test meshes (default: ../shared/meshes)")
    parser.add_argument("--build", help="build folder for the CLI tests (default: the folder holding the zip)")
    parser.add_argument("-k", dest="pattern", action="append", help="only run tests whose id contains this")
    args = parser.parse_args(argv)
    args.zip = os.path.abspath(args.zip)
    args.samples = os.path.abspath(args.samples)
    args.meshes = os.path.abspath(args.meshes)
    args.build = os.path.abspath(args.build or os.path.dirname(args.zip))
    return args


def isolate_user_config():
    """Keep the user's Blender config untouched even if the caller did not set the variables.

    Returns the temporary folders created here (removed again at the end of the run).
    """
    created = []
    for variable in ("BLENDER_USER_SCRIPTS", "BLENDER_USER_CONFIG"):
        if not os.environ.get(variable):
            os.environ[variable] = tempfile.mkdtemp(prefix="genusmap-" + variable.lower() + "-")
            created.append(os.environ[variable])
    bpy.context.preferences.use_preferences_save = False
    return created


def install_addon(zip_path):
    """Install and enable the add-on from the zip; return its module name (the zip's top folder)."""
    import addon_utils

    with zipfile.ZipFile(zip_path) as archive:
        tops = {name.split("/", 1)[0] for name in archive.namelist()}
    if len(tops) != 1:
        raise RuntimeError(f"{zip_path}: expected one top folder, found {sorted(tops)}")
    module = tops.pop()
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    installed = os.path.join(bpy.utils.user_resource("SCRIPTS"), "addons", module)
    if not os.path.isdir(installed):
        raise RuntimeError(f"add-on not installed at {installed}")
    addon_utils.enable(module, default_set=True, handle_error=lambda error: traceback.print_exc())
    if module not in bpy.context.preferences.addons:
        raise RuntimeError(f"add-on '{module}' did not enable")
    if not hasattr(bpy.types, "MESH_OT_genusmap_analyze_topology"):
        import importlib

        package = importlib.import_module(module)
        raise RuntimeError(f"add-on enabled but the operator did not register: {package.native_error()}")
    return module


def selected_tests(patterns):
    suite = unittest.TestSuite()
    loader = unittest.TestLoader()
    cases = (RegistrationTest, SampleTopologyTest, UserInterfaceTest, ModifierTest, InvalidInputTest, CommandLineTest,
             CutHandlesTest, CutCommandLineTest, UnwrapTest, UnwrapCommandLineTest)
    for case in cases:
        for test in loader.loadTestsFromTestCase(case):
            if not patterns or any(pattern in test.id() for pattern in patterns):
                suite.addTest(test)
    return suite


def top_level_id(test):
    """The id of the test method (sub-tests count towards their test method)."""
    return getattr(test, "test_case", test).id()


def last_error_line(text):
    """The exception line of a traceback (e.g. "AssertionError: 1 != 2 : eight: genus")."""
    lines = [line for line in text.strip().splitlines() if line.strip()]
    for line in reversed(lines):
        head = line.split(":", 1)[0]
        if head.endswith(("Error", "Exception", "Exit")) and " " not in head.strip():
            return line.strip()
    return lines[-1].strip() if lines else "unknown failure"


def main():
    args = parse_arguments()
    for key in ("zip", "samples", "summary", "meshes", "build"):
        setattr(OPTIONS, key, getattr(args, key))
    errors = []
    result = None
    scratch = []
    try:
        scratch = isolate_user_config()
        OPTIONS.module = install_addon(args.zip)
        result = unittest.TextTestRunner(stream=sys.stderr, verbosity=2).run(selected_tests(args.pattern))
        for test, text in result.failures + result.errors:
            errors.append(f"{test.id()}: {last_error_line(text)}")
    except Exception:  # noqa: BLE001 (setup failure: report it as one failed test)
        errors.append("setup: " + traceback.format_exc().strip().splitlines()[-1])
        traceback.print_exc()
    for folder in scratch:
        shutil.rmtree(folder, ignore_errors=True)
    run = result.testsRun if result else 0
    failed_tests = {top_level_id(test) for test, _ in (result.failures + result.errors)} if result else set()
    failed = len(failed_tests) if result else len(errors)
    passed = run - len(failed_tests) - len(result.skipped) if result else 0
    summary = {"passed": passed, "failed": failed, "errors": errors}
    if args.summary:
        with open(args.summary, "w") as stream:
            json.dump(summary, stream, indent=2)
    print(f"genusmap blender tests: {passed} passed, {failed} failed")
    sys.exit(1 if failed or not run else 0)


main()
