# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake Morph: eight (genus 2) into bob_small (genus 1, moved, turned and scaled: the morph works in world space).
The baked collection is evaluated by Blender's own depsgraph at frames across the range and the evaluated mesh
counted independently (V - E + F, closed, oriented, one shell); refusals and Esc add nothing; the morph command
line writes a .blend with the collection, a PLY sequence and rendered PNG frames; the glTF export is read back
(its JSON chunk); landmarks come from gm_feature_<name> vertex groups."""

import json
import os
import struct
import tempfile
import types
import unittest

import bpy
import numpy as np

from support import OPTIONS, MockLayout, UnionFind, genusmap_cli, grab_array, open_sample, operator_stub, snapshot
from test_operators import computed_modal_run

ESC = types.SimpleNamespace(type="ESC", value="PRESS")
TICK = types.SimpleNamespace(type="TIMER", value="NOTHING")
LABEL = "eight \u2192 bob_small"
FRAMES = 9  # frames 1..9: u = 0, 1/8, ... 1; the phases (0.25, 0.75) fall on frames 3 and 7


def module(name):
    import importlib

    return importlib.import_module(OPTIONS.module + name)


def open_pair():
    """(source, target): the eight sample (active) and bob_small appended from its sample, placed elsewhere, both
    selected; the scene over frames 1..FRAMES."""
    source = open_sample("eight")
    folder = os.path.join(OPTIONS.samples, "bob_small.blend", "Object")
    bpy.ops.wm.append(filepath=os.path.join(folder, "bob_small"), directory=folder, filename="bob_small")
    target = bpy.data.objects["bob_small"]
    target.location = (2.5, 0.5, 0.0)
    target.rotation_euler = (0.0, 0.0, 0.6)
    target.scale = (0.8, 0.8, 0.8)
    select_pair(source, target, 1)
    return source, target


def select_pair(source, target, frame):
    """Both selected, the source active, the scene over frames 1..FRAMES at ``frame``."""
    bpy.context.view_layer.update()
    source.select_set(True)
    target.select_set(True)
    bpy.context.view_layer.objects.active = source
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, FRAMES
    scene.frame_set(frame)


def world_positions(obj):
    co = grab_array(obj.data.vertices, "co", np.float32, 3).astype(np.float64)
    matrix = np.array(obj.matrix_world)
    return co @ matrix[:3, :3].T + matrix[:3, 3]


def data_names():
    """The names of every datablock kind a bake adds: nothing of these may appear after a refused run."""
    return {kind: sorted(item.name for item in getattr(bpy.data, kind))
            for kind in ("meshes", "objects", "collections", "actions", "shape_keys")}


def evaluated_topology(obj):
    """(genus, closed and oriented, shells) of ``obj``'s evaluated mesh, counted here from its loop triangles."""
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        T = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
    finally:
        evaluated.to_mesh_clear()
    directed = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    undirected, uses = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    closed = bool((uses == 2).all()) and len(np.unique(directed, axis=0)) == len(directed)
    vertices = np.unique(T)
    chi = len(vertices) - len(undirected) + len(T)
    shells = UnionFind(int(T.max()) + 1)
    for a, b in undirected.tolist():
        shells.union(a, b)
    count = len({shells.find(v) for v in vertices.tolist()})
    return (2 - chi) // 2, closed, count


class BakeMorphTest(unittest.TestCase):
    def test_the_baked_morph_goes_from_genus_2_to_genus_1(self):
        source, target = open_pair()
        before = (snapshot(source.data), snapshot(target.data))
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(pairing="NONE"), {"FINISHED"})
        self.assertEqual((snapshot(source.data), snapshot(target.data)), before)

        top = bpy.data.collections[f"{LABEL} morph"]
        negatives = bpy.data.collections[f"{LABEL} negatives"]
        self.assertEqual([c.name for c in top.children], [negatives.name])
        self.assertEqual(sorted(c.name for c in negatives.children),
                         [f"{LABEL} source difference parts", f"{LABEL} target difference parts"])
        positive, start, end = (bpy.data.objects[f"{LABEL} {name}"]
                                for name in ("positive", "source positive", "target positive"))
        self.assertEqual({o.name for o in top.objects}, {positive.name, start.name, end.name})
        parts = sorted(negatives.all_objects, key=lambda o: o.name)
        self.assertEqual([o.name for o in parts],
                         [f"{LABEL} source part 1", f"{LABEL} source part 2", f"{LABEL} target part 1"])
        for obj in parts:
            self.assertEqual(obj.display_type, "WIRE")
            self.assertTrue(obj.hide_render)
        for obj, key in [(positive, "Target")] + [(o, "Closed") for o in parts]:
            blocks = obj.data.shape_keys.key_blocks
            self.assertEqual([k.name for k in blocks], ["Basis", key])
            for block in blocks:
                self.assertEqual(len(block.data), len(obj.data.vertices))
        # every object at one location (the morph's centre), turned and scaled by nothing
        location = np.array(positive.matrix_world)[:3, 3]
        for obj in (positive, start, end) + tuple(parts):
            matrix = np.array(obj.matrix_world)
            self.assertEqual(np.abs(matrix[:3, :3] - np.eye(3)).max(), 0.0)
            self.assertEqual(np.abs(matrix[:3, 3] - location).max(), 0.0)

        # World space: the positive starts on the source where it is and ends on the target where it is.
        keys = positive.data.shape_keys.key_blocks
        ends = [grab_array(keys[name].data, "co", np.float32, 3) + location for name in ("Basis", "Target")]
        for obj, positions in ((source, ends[0]), (target, ends[1])):
            world = world_positions(obj)
            diagonal = np.linalg.norm(world.max(axis=0) - world.min(axis=0))
            self.assertLess(np.abs(positions.min(axis=0) - world.min(axis=0)).max(), 0.01 * diagonal, obj.name)
            self.assertLess(np.abs(positions.max(axis=0) - world.max(axis=0)).max(), 0.01 * diagonal, obj.name)
        curve = positive.data.shape_keys.animation_data.action.fcurves.find('key_blocks["Target"].value')
        self.assertEqual([(p.co[0], p.co[1], p.interpolation) for p in curve.keyframe_points],
                         [(3.0, 0.0, "LINEAR"), (7.0, 1.0, "LINEAR")])

        # One Exact Boolean modifier per part, on the positive of its side, in the order of the parts.
        # One Exact Boolean modifier per run of parts of one operation, on the positive of their side, with the
        # run's collection as its operand.
        for obj, side, names in ((start, "source", ["source part 1", "source part 2"]), (end, "target",
                                                                                         ["target part 1"])):
            self.assertEqual([m.name for m in obj.modifiers], [f"{side} difference parts"])
            modifier = obj.modifiers[0]
            self.assertEqual((modifier.type, modifier.operation, modifier.solver, modifier.use_self,
                              modifier.operand_type), ("BOOLEAN", "DIFFERENCE", "EXACT", True, "COLLECTION"))
            self.assertEqual(sorted(o.name for o in modifier.collection.objects), [f"{LABEL} {n}" for n in names])

        # Blender's evaluation at frames across the range: one positive shown, closed, one shell, the phase's genus
        # (at the ends of the middle phase the sides' own positives, their parts gone).
        scene = bpy.context.scene
        expected = {1: ("source", 2), 2: ("source", 2), 3: ("source", 0), 4: ("positive", 0), 5: ("positive", 0),
                    6: ("positive", 0), 7: ("target", 0), 8: ("target", 1), 9: ("target", 1)}
        shown = {"source": start, "positive": positive, "target": end}
        for frame, (which, genus) in expected.items():
            with self.subTest(frame=frame):
                scene.frame_set(frame)
                visible = [name for name, obj in shown.items() if not obj.hide_viewport]
                self.assertEqual(visible, [which])
                self.assertEqual([n for n, o in shown.items() if not o.hide_render], [which])
                self.assertEqual(evaluated_topology(shown[which]), (genus, True, 1))
                if frame == 5:
                    self.assertAlmostEqual(keys["Target"].value, 0.5, places=5)
                live = [m.name for obj in (start, end) for m in obj.modifiers if m.show_viewport and m.show_render]
                self.assertEqual(live, {1: ["source difference parts"], 2: ["source difference parts"],
                                        8: ["target difference parts"], 9: ["target difference parts"]}.get(frame, []))

    def test_a_paired_handle_stays_open_through_the_morph(self):
        # eight's handle nearer bob_small's is paired with it: it stays open while the positive morphs (one handle
        # in the morphing mesh), the other closes first; at the ends the sides' own positives with the paired
        # handle's part held open
        source, target = open_pair()
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(), {"FINISHED"})
        positive, start, end = (bpy.data.objects[f"{LABEL} {name}"]
                                for name in ("positive", "source positive", "target positive"))
        held = bpy.data.collections[f"{LABEL} source held difference parts"]
        self.assertEqual(len(held.objects), 1)
        self.assertIsNone(held.objects[0].data.shape_keys)
        self.assertEqual(len(bpy.data.collections[f"{LABEL} target held difference parts"].objects), 1)
        scene = bpy.context.scene
        shown = {"source": start, "positive": positive, "target": end}
        for frame, which, genus in ((1, "source", 2), (3, "source", 1), (4, "positive", 1), (6, "positive", 1),
                                    (8, "positive", 1), (9, "target", 1)):
            with self.subTest(frame=frame):
                scene.frame_set(frame)
                visible = [name for name, obj in shown.items() if not obj.hide_viewport]
                self.assertEqual(visible, [which])
                self.assertEqual(evaluated_topology(shown[which]), (genus, True, 1))

    def test_hole_groups_pair_the_handles_they_mark(self):
        # gm_hole_lower on eight's handle that the automatic pairing closes and on bob's one handle: that handle is
        # the one held open at the ends instead
        source, target = open_pair()
        package = module("")
        meshes = [module(".blender.morphs").world_arrays(obj) for obj in (source, target)]  # what the bake reads
        (kept, _), = package.morph(*meshes, frames=0)["pairs"]
        other = 1 - kept
        for obj, (V, F), index in ((source, meshes[0], other), (target, meshes[1], 0)):
            centre = package.genus_n_sphere(V, F)["removal"]["negatives"][index][0].mean(axis=0)
            group = obj.vertex_groups.new(name="gm_hole_lower")
            group.add([int(np.argmin(np.linalg.norm(V - centre, axis=1)))], 1.0, "REPLACE")
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(pairing="GROUPS"), {"FINISHED"})
        held = bpy.data.collections[f"{LABEL} source held difference parts"]
        self.assertEqual([o.name for o in held.objects], [f"{LABEL} source part {other + 1}"])
        # without the groups on the target, By Vertex Groups is refused and nothing is added
        target.vertex_groups.clear()
        before = data_names()
        with self.assertRaises(RuntimeError) as raised:
            bpy.ops.object.genusmap_bake_morph(pairing="GROUPS")
        self.assertIn("gm_hole_<name>", str(raised.exception))
        self.assertEqual(data_names(), before)

    def test_far_from_the_origin_the_frames_keep_their_genus(self):
        # both meshes 2e4 units away: the objects sit at the morph's centre, so float32 keeps the caps the parts
        # share with their positives identical and Blender's Booleans exact
        source, target = open_pair()
        for obj in (source, target):
            obj.location = (obj.location[0] + 2.0e4, obj.location[1] - 1.0e4, obj.location[2] + 5.0e3)
        bpy.context.view_layer.update()
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(pairing="NONE"), {"FINISHED"})
        start, end = (bpy.data.objects[f"{LABEL} {name}"] for name in ("source positive", "target positive"))
        self.assertGreater(np.abs(np.array(start.matrix_world)[:3, 3]).max(), 1.0e4)
        scene = bpy.context.scene
        for frame, obj, genus in ((1, start, 2), (2, start, 2), (8, end, 1), (9, end, 1)):
            with self.subTest(frame=frame):
                scene.frame_set(frame)
                self.assertEqual(evaluated_topology(obj), (genus, True, 1))

    def test_union_parts_get_union_modifiers(self):
        # couplingdown (genus 9) has union parts (cut tubes, added back by Union modifiers) and difference parts;
        # the frames with all nine Exact Booleans on take Blender half a minute each, so only their switches are
        # checked here (the core's frames of the same morph are checked in tests/python)
        source = open_sample("couplingdown")
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2, radius=0.5, location=(3.0, 0.0, 0.0))
        target = bpy.context.active_object
        target.name = "ball"
        select_pair(source, target, 3)  # after the closing phase: the new objects are first evaluated without Booleans
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(), {"FINISHED"})
        label = "couplingdown \u2192 ball"
        start = bpy.data.objects[f"{label} source positive"]
        # one modifier per run of parts of one operation, in the core's order (couplingdown's later parts run over
        # earlier caps, so they are undone in reverse order: difference, union, difference runs)
        operations = [m.operation for m in start.modifiers]
        self.assertEqual(set(operations), {"UNION", "DIFFERENCE"})
        self.assertTrue(all(a != b for a, b in zip(operations, operations[1:])))
        for modifier in start.modifiers:
            self.assertEqual((modifier.solver, modifier.use_self, modifier.operand_type), ("EXACT", True, "COLLECTION"))
            self.assertTrue(all(o.display_type == "WIRE" for o in modifier.collection.objects))
        self.assertEqual(sum(len(m.collection.objects) for m in start.modifiers), 9)
        # the evaluated morph at the end of the closing phase: every part gone, the whole positive
        self.assertEqual(evaluated_topology(start), (0, True, 1))
        self.assertFalse(any(m.show_viewport for m in start.modifiers))

    def test_refusals_change_nothing(self):
        source, target = open_pair()
        target.select_set(False)
        before, co = data_names(), snapshot(source.data)
        with self.assertRaises(RuntimeError):  # its poll refuses one selected object
            bpy.ops.object.genusmap_bake_morph()
        stub = operator_stub(module(".ops.bake_morph").GENUSMAP_OT_bake_morph)
        self.assertIsNone(stub._begin(bpy.context))
        self.assertTrue(any("exactly two selected mesh objects" in text for _, text in stub.reports), stub.reports)

        target.select_set(True)
        with self.assertRaises(RuntimeError) as raised:  # no frame between start and end
            bpy.ops.object.genusmap_bake_morph(use_scene_range=False, frame_start=5, frame_end=5)
        self.assertIn("end frame must come after the start frame", str(raised.exception))
        self.assertEqual(data_names(), before)

        bpy.ops.mesh.primitive_plane_add(location=(0.0, 3.0, 0.0))  # open: it has a hole, not a handle
        plane = bpy.context.active_object
        source.select_set(True)
        bpy.context.view_layer.objects.active = source
        target.select_set(False)
        before = data_names()
        with self.assertRaises(RuntimeError) as raised:
            bpy.ops.object.genusmap_bake_morph()
        self.assertIn(f"the target '{plane.name}'", str(raised.exception))
        self.assertIn("hole", str(raised.exception))
        self.assertEqual(data_names(), before)
        self.assertEqual(snapshot(source.data), co)

    def test_escape_adds_nothing(self):
        open_pair()
        before = data_names()
        stub = operator_stub(module(".ops.bake_morph").GENUSMAP_OT_bake_morph)
        stub._plans = stub._begin(bpy.context)
        self.assertIsNotNone(stub._plans, stub.reports)
        stub._worker = worker = stub._new_worker(stub._plans)
        worker.start()
        for _ in range(600):  # Esc once the morph reports its first stage: the computation is under way
            if worker.stage or not worker.is_alive():
                break
            worker.join(timeout=0.05)
        self.assertEqual(stub.modal(bpy.context, ESC), {"RUNNING_MODAL"})
        worker.join(timeout=300)
        self.assertFalse(worker.is_alive())
        self.assertEqual(stub.modal(bpy.context, TICK), {"CANCELLED"})
        self.assertIn(({"WARNING"}, "Bake Morph cancelled (Esc); nothing was changed"), stub.reports)
        self.assertEqual(data_names(), before)

    def test_the_tick_after_a_modal_run_adds_the_morph_and_its_mesh_sequence(self):
        package = module("")
        open_pair()
        with tempfile.TemporaryDirectory() as folder:
            sequence = os.path.join(folder, "frames")
            stub = operator_stub(module(".ops.bake_morph").GENUSMAP_OT_bake_morph, sequence_folder=sequence)
            computed_modal_run(self, stub, bpy.context)
            self.assertEqual(stub.modal(bpy.context, TICK), {"FINISHED"}, stub.reports)
            summary = [text for level, text in stub.reports if level == {"INFO"}]
            self.assertTrue(summary[0].startswith(f"{LABEL}: genus 2 \u2192 1, "), stub.reports)
            self.assertIn(f"{LABEL} morph", bpy.data.collections)
            self.assertEqual(sorted(os.listdir(sequence)), [f"frame_{k:04d}.ply" for k in range(1, FRAMES + 1)])
            for k, genus in ((1, 2), (5, 1), (FRAMES, 1)):  # the paired handle stays open half-way
                analysis = package.analyze(*package.read_mesh(os.path.join(sequence, f"frame_{k:04d}.ply")))
                self.assertEqual((analysis["genus"], analysis["closed"], len(analysis["components"])), (genus, True, 1))

    def test_menu_and_sidebar_offer_it(self):
        open_pair()
        for draw in (module(".ui.view3d_mt_object_animation").draw,
                     module(".ui.view3d_pt_genusmap").VIEW3D_PT_genusmap_morph.draw):
            layout = MockLayout()
            draw(types.SimpleNamespace(layout=layout), bpy.context)
            self.assertEqual([op.idname for op in layout.operators], ["object.genusmap_bake_morph"])

    def test_the_morph_command_writes_a_blend_and_a_ply_sequence(self):
        package = module("")
        with tempfile.TemporaryDirectory() as folder:
            out, sequence = os.path.join(folder, "morph.blend"), os.path.join(folder, "frames")
            result = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                  os.path.join(OPTIONS.meshes, "bob_small.ply"), "--frames", "6", "--out", out,
                                  "--sequence", sequence, "--easing", "ease", "--path", "sphere", "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            report = json.loads(result.stdout)
            self.assertEqual((report["genus_first"], report["genus_last"]), (2, 1))
            self.assertTrue(report["all_closed_manifold"])
            self.assertEqual([p["role"] for p in report["pieces"]], ["positive"] * 3 + ["difference"] * 3)
            self.assertEqual(report["pairs"], [])  # the sphere path passes through a ball: no handle stays open
            self.assertIn("ball", report["pairing"]["note"])
            self.assertEqual(sorted(os.listdir(sequence)), [f"frame_{k:04d}.ply" for k in range(1, 7)])
            for k, genus in ((1, 2), (6, 1)):
                V, F = package.read_mesh(os.path.join(sequence, f"frame_{k:04d}.ply"))
                analysis = package.analyze(V, F)
                self.assertEqual((analysis["genus"], analysis["closed"], len(analysis["components"])), (genus, True, 1))

            refused = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                   os.path.join(OPTIONS.meshes, "double-torus-3-holes.off"), "--frames", "4",
                                   "--out", os.path.join(folder, "refused.blend"))
            self.assertNotEqual(refused.returncode, 0)
            self.assertIn("hole", refused.stderr)
            self.assertFalse(os.path.exists(os.path.join(folder, "refused.blend")))

            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
            scene = bpy.context.scene
            self.assertEqual((scene.frame_start, scene.frame_end), (1, 6))
            top = bpy.data.collections[f"{LABEL} morph"]
            self.assertEqual(len(top.all_objects), 6)
            keys = bpy.data.objects[f"{LABEL} positive"].data.shape_keys
            self.assertEqual([k.name for k in keys.key_blocks], ["Basis", "Target", "Sphere"])
            for name in ("Target", "Sphere"):
                curve = keys.animation_data.action.fcurves.find(f'key_blocks["{name}"].value')
                self.assertEqual({(p.interpolation, p.easing) for p in curve.keyframe_points},
                                 {("SINE", "EASE_IN_OUT")})
            self.assertEqual([p.co[1] for p in curve.keyframe_points], [0.0, 1.0, 0.0])  # Sphere: up and down
            for frame, name, genus in ((1, "source positive", 2), (3, "positive", 0), (6, "target positive", 1)):
                scene.frame_set(frame)
                self.assertFalse(bpy.data.objects[f"{LABEL} {name}"].hide_viewport, frame)
                self.assertEqual(evaluated_topology(bpy.data.objects[f"{LABEL} {name}"]), (genus, True, 1), frame)


    def test_the_morph_command_pairs_handles_as_asked(self):
        eight, bob = (os.path.join(OPTIONS.meshes, name) for name in ("eight.off", "bob_small.ply"))
        with tempfile.TemporaryDirectory() as folder:
            pairs = os.path.join(folder, "pairs.json")
            with open(pairs, "w", encoding="utf-8") as stream:
                json.dump([[0, 0]], stream)
            given = genusmap_cli("morph", eight, bob, "--frames", "3", "--out", os.path.join(folder, "a.blend"),
                                 "--hole-pairs", pairs, "--json")
            self.assertEqual(given.returncode, 0, given.stderr[-2000:])
            report = json.loads(given.stdout)
            self.assertEqual((len(report["pairs"]), report["pairing"]["mode"]), (1, "given"))
            self.assertEqual([f["genus"] for f in report["frame_topology"]][1:], [1, 1])
            none = genusmap_cli("morph", eight, bob, "--frames", "3", "--out", os.path.join(folder, "b.blend"),
                                "--pairing", "none", "--json")
            self.assertEqual(none.returncode, 0, none.stderr[-2000:])
            self.assertEqual([f["genus"] for f in json.loads(none.stdout)["frame_topology"]], [2, 0, 1])
            groups = genusmap_cli("morph", eight, bob, "--frames", "3", "--out", os.path.join(folder, "c.blend"),
                                  "--pairing", "groups")
            self.assertNotEqual(groups.returncode, 0)
            self.assertIn("give two .blend inputs", groups.stderr)
            self.assertFalse(os.path.exists(os.path.join(folder, "c.blend")))


# ------------------------------------------------------------------------------------------ glTF, render, landmarks

def glb_json(path):
    """The JSON chunk of a .glb file, read here from its bytes: the 12-byte header (magic 'glTF', version 2, the
    file's length), then the first chunk (length, type 'JSON', the text)."""
    with open(path, "rb") as stream:
        data = stream.read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if (magic, version, length) != (b"glTF", 2, len(data)):
        raise AssertionError(f"{path}: not a glTF 2 binary of its length: {(magic, version, length, len(data))}")
    chunk_length, chunk_type = struct.unpack_from("<I4s", data, 12)
    if chunk_type != b"JSON":
        raise AssertionError(f"{path}: the first chunk is {chunk_type!r}, not JSON")
    return json.loads(data[20:20 + chunk_length].decode("utf-8"))


def png_size(path):
    """(width, height) from a PNG file's signature and IHDR chunk, read here from its bytes."""
    with open(path, "rb") as stream:
        head = stream.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise AssertionError(f"{path}: no PNG signature and IHDR chunk")
    return struct.unpack(">II", head[16:24])


def view_state():
    """What an export must leave as it was: the selected objects, the active object and collection, the frame and
    the frame range."""
    layer, scene = bpy.context.view_layer, bpy.context.scene
    return (sorted(o.name for o in layer.objects if o.select_get()), layer.objects.active.name,
            layer.active_layer_collection.name, scene.frame_current, scene.frame_start, scene.frame_end)


def add_feature_group(obj, name, members):
    """A vertex group ``gm_feature_<name>`` on ``obj`` with the [(vertex, weight)] members."""
    group = obj.vertex_groups.new(name=f"gm_feature_{name}")
    for vertex, weight in members:
        group.add([vertex], weight, "REPLACE")
    return group


def extreme_vertex(obj, axis, sign):
    """The index of the vertex of ``obj`` furthest along world ``axis`` (sign +1 / -1)."""
    return int(np.argmax(sign * world_positions(obj)[:, axis]))


class BakeMorphExportTest(unittest.TestCase):
    def test_the_gltf_holds_the_pieces_as_morph_targets_and_their_animation(self):
        source, target = open_pair()
        before = view_state()
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "morph.glb")
            self.assertEqual(bpy.ops.object.genusmap_bake_morph(gltf_path=path), {"FINISHED"})
            self.assertEqual(view_state(), before)  # the export left selection, active object, collection, frame
            self.assertEqual(os.listdir(folder), ["morph.glb"])  # no temporary file left
            gltf = glb_json(path)
        top = bpy.data.collections[f"{LABEL} morph"]
        # exactly the morph's objects (not the source and target), with their meshes as they are in Blender
        self.assertEqual(sorted(n["name"] for n in gltf["nodes"]), sorted(o.name for o in top.all_objects))
        meshes = {m["name"]: m for m in gltf["meshes"]}
        for obj in top.all_objects:
            with self.subTest(obj=obj.name):
                mesh = meshes[obj.data.name]
                keys = obj.data.shape_keys
                names = [k.name for k in keys.key_blocks[1:]] if keys else []
                for primitive in mesh["primitives"]:
                    self.assertEqual(len(primitive.get("targets", [])), len(names))
                    if names:
                        self.assertIn("POSITION", primitive["targets"][0])
                self.assertEqual(mesh.get("extras", {}).get("targetNames", []), names)
        # the morphing positive and the one closing part (the paired handle's two parts are held open: no key)
        self.assertEqual(sum(len(p.get("targets", [])) > 0 for m in gltf["meshes"] for p in m["primitives"]), 2)
        # one animation whose weights channels drive every node with shape keys, sampled over frames 1..FRAMES (the
        # exporter's times are frame / fps)
        self.assertEqual([a["name"] for a in gltf["animations"]], [f"{LABEL} morph"])
        animation = gltf["animations"][0]
        driven = {gltf["nodes"][c["target"]["node"]]["name"] for c in animation["channels"]
                  if c["target"]["path"] == "weights"}
        self.assertEqual(driven, {o.name for o in top.all_objects if o.data.shape_keys is not None})
        times = [gltf["accessors"][s["input"]] for s in animation["samplers"]]
        fps = bpy.context.scene.render.fps
        self.assertAlmostEqual(min(t["min"][0] for t in times), 1 / fps, places=5)
        self.assertAlmostEqual(max(t["max"][0] for t in times), FRAMES / fps, places=5)

    def test_a_failing_gltf_export_adds_and_leaves_nothing(self):
        source, target = open_pair()
        morphs = module(".blender.morphs")
        before, state = data_names(), view_state()
        exporter = morphs.gltf_exporter

        exported = []

        def failing_export(**options):  # stands in for Blender's exporter: half a file, then an error
            scene = bpy.context.scene
            exported.append((bpy.context.collection.name, scene.frame_start, scene.frame_end))
            with open(options["filepath"], "wb") as stream:
                stream.write(b"glTF")
            bpy.context.view_layer.objects.active = None  # and it changed the view on its way
            raise RuntimeError("Error: disk full")

        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "morph.glb")
            morphs.gltf_exporter = lambda: failing_export
            try:
                with self.assertRaises(RuntimeError) as raised:
                    bpy.ops.object.genusmap_bake_morph(gltf_path=path, use_scene_range=False, frame_start=2,
                                                       frame_end=6)
            finally:
                morphs.gltf_exporter = exporter
            # the exporter saw the morph's collection active and the morph's own frame range as the scene's
            self.assertEqual(exported, [(f"{LABEL} morph", 2, 6)])
            self.assertIn("cannot write the glTF file", str(raised.exception))
            self.assertIn("disk full", str(raised.exception))
            self.assertEqual(os.listdir(folder), [])
        self.assertEqual(data_names(), before)
        self.assertEqual(view_state(), state)

    def test_a_gltf_path_that_cannot_be_written_is_refused_before_the_morph(self):
        open_pair()
        before = data_names()
        with tempfile.TemporaryDirectory() as folder:
            # a relative path (as a '//' path stays in a .blend not saved yet) names the way out
            for options, words in ((dict(gltf_path=os.path.join(folder, "morph.fbx")), "must end in .glb"),
                                   (dict(gltf_path=os.path.join(folder, "missing", "morph.glb")), "does not exist"),
                                   (dict(gltf_path="morph.glb"), "save the .blend first"),
                                   (dict(sequence_folder="frames"), "save the .blend first")):
                with self.subTest(options=options), self.assertRaises(RuntimeError) as raised:
                    bpy.ops.object.genusmap_bake_morph(**options)
                self.assertIn(words, str(raised.exception))
        self.assertEqual(data_names(), before)

    def test_the_morph_command_renders_frames_and_writes_a_gltf(self):
        with tempfile.TemporaryDirectory() as folder:
            out, frames, gltf = (os.path.join(folder, name) for name in ("morph.blend", "frames", "morph.glb"))
            result = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                  os.path.join(OPTIONS.meshes, "bob_small.ply"), "--frames", "3", "--out", out,
                                  "--render", frames, "--gltf", gltf, "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            report = json.loads(result.stdout)
            self.assertEqual((report["render"], report["gltf"]), (frames, gltf))
            self.assertEqual(sorted(os.listdir(frames)), [f"frame_{k:04d}.png" for k in range(1, 4)])
            spreads = []
            for k in range(1, 4):
                path = os.path.join(frames, f"frame_{k:04d}.png")
                self.assertEqual(png_size(path), (640, 480))
                image = bpy.data.images.load(path)
                try:
                    self.assertEqual(tuple(image.size), (640, 480))
                    channels = image.channels
                    pixels = np.empty(640 * 480 * channels, dtype=np.float32)
                    image.pixels.foreach_get(pixels)
                finally:
                    bpy.data.images.remove(image)
                rgb = pixels.reshape(-1, channels)[:, :3]
                spreads.append(float(rgb.std(axis=0).max()))
                # the morph is in the picture: a good share of pixels differ from the background (the corner's)
                background = rgb[0]
                shown = np.abs(rgb - background).max(axis=1) > 0.05
                self.assertGreater(shown.mean(), 0.01, f"frame {k}: only {shown.mean():.3%} of it is the morph")
                self.assertLess(shown.mean(), 0.9, f"frame {k}: the morph fills {shown.mean():.3%} of it")
            self.assertGreater(min(spreads), 0.02, spreads)
            gltf_json = glb_json(gltf)
            self.assertTrue(any("targets" in p for m in gltf_json["meshes"] for p in m["primitives"]))
            self.assertTrue(any(c["target"]["path"] == "weights" for a in gltf_json["animations"]
                                for c in a["channels"]))
            # the .blend keeps the camera that framed it, rendering to the same files
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
            scene = bpy.context.scene
            self.assertEqual(scene.camera.name, f"{LABEL} morph camera")
            self.assertEqual(scene.render.filepath, os.path.join(frames, "frame_"))
            self.assertEqual((scene.render.resolution_x, scene.render.resolution_y), (640, 480))

            # Cycles (CPU, a sun) at a small size and few samples: the same files, an image that is not uniform
            cycles = os.path.join(folder, "cycles")
            result = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                  os.path.join(OPTIONS.meshes, "bob_small.ply"), "--frames", "2", "--out",
                                  os.path.join(folder, "cycles.blend"), "--render", cycles, "--render-engine",
                                  "cycles", "--render-size", "160x120", "--render-samples", "4")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            self.assertEqual(sorted(os.listdir(cycles)), ["frame_0001.png", "frame_0002.png"])
            image = bpy.data.images.load(os.path.join(cycles, "frame_0002.png"))
            try:
                self.assertEqual(tuple(image.size), (160, 120))
                pixels = np.array(image.pixels[:], dtype=np.float32).reshape(-1, image.channels)[:, :3]
            finally:
                bpy.data.images.remove(image)
            self.assertGreater(float(pixels.std(axis=0).max()), 0.02)
            bpy.ops.wm.open_mainfile(filepath=os.path.join(folder, "cycles.blend"), load_ui=False)
            self.assertEqual(bpy.context.scene.render.engine, "CYCLES")
            self.assertEqual(sorted(o.type for o in bpy.context.scene.objects if o.type in {"CAMERA", "LIGHT"}),
                             ["CAMERA", "LIGHT"])

            refused = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                   os.path.join(OPTIONS.meshes, "bob_small.ply"), "--out",
                                   os.path.join(folder, "refused.blend"), "--render", frames, "--render-size", "640")
            self.assertEqual(refused.returncode, 2, refused.stderr[-2000:])
            self.assertIn("--render-size 640", refused.stderr)
            self.assertFalse(os.path.exists(os.path.join(folder, "refused.blend")))


class BakeMorphLandmarkTest(unittest.TestCase):
    def test_landmarks_are_each_groups_heaviest_vertex(self):
        source, target = open_pair()
        morphs = module(".blender.morphs")
        add_feature_group(source, "tip", [(5, 0.4), (9, 1.0), (2, 1.0)])  # a tie at 1.0: the lower index, 2
        add_feature_group(target, "tip", [(30, 0.7), (31, 0.2)])
        add_feature_group(source, "base", [(40, 1.0)])
        add_feature_group(target, "base", [(12, 0.5)])
        source.vertex_groups.new(name="Group")  # other groups count for nothing
        plan = morphs.read_morph(source, target, 1, FRAMES)
        self.assertEqual(plan.landmark_names, ["base", "tip"])
        self.assertEqual(plan.landmarks.tolist(), [[40, 12], [2, 30]])
        self.assertIsNone(morphs.read_morph(source, target, 1, FRAMES, use_landmarks=False).landmarks)

    def test_groups_on_one_object_or_empty_are_skipped_with_a_warning(self):
        source, target = open_pair()
        add_feature_group(source, "tail", [(3, 1.0)])  # only on the source
        add_feature_group(source, "ear", [])  # on both, empty on the target
        add_feature_group(target, "ear", [])
        stub = operator_stub(module(".ops.bake_morph").GENUSMAP_OT_bake_morph)
        computed_modal_run(self, stub, bpy.context)  # no landmark left: the core morphs without
        self.assertEqual(stub.modal(bpy.context, TICK), {"FINISHED"}, stub.reports)
        warnings = [text for level, text in stub.reports if level == {"WARNING"}]
        self.assertIn(f"{LABEL}: landmark 'ear' skipped: the vertex group 'gm_feature_ear' has no vertices on "
                      "'eight' and 'bob_small'", warnings)
        self.assertIn(f"{LABEL}: landmark 'tail' skipped: the vertex group 'gm_feature_tail' is on 'eight' but not "
                      "on 'bob_small'", warnings)
        self.assertIn(f"{LABEL} morph", bpy.data.collections)

    def test_landmarks_are_met_at_the_last_frame(self):
        source, target = open_pair()
        ends = {}  # landmark -> (source vertex, target vertex): the two shapes' far ends along world x and z
        for name, axis in (("east", 0), ("top", 2)):
            ends[name] = (extreme_vertex(source, axis, 1), extreme_vertex(target, axis, 1))
            add_feature_group(source, name, [(ends[name][0], 1.0)])
            add_feature_group(target, name, [(ends[name][1], 1.0)])
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(), {"FINISHED"})
        positive = bpy.data.objects[f"{LABEL} positive"]
        source_world, target_world = world_positions(source), world_positions(target)
        diagonals = [np.linalg.norm(w.max(axis=0) - w.min(axis=0)) for w in (source_world, target_world)]
        for name, (s, t) in ends.items():
            with self.subTest(landmark=name):
                # the common mesh keeps the source's landmark as a vertex, which the Target key puts on the
                # target's landmark within 1e-6 of the diagonal (float32 keys hold ~5e-8 here; without the
                # landmarks this vertex ends about half a diagonal away)
                at_source, at_target = landmark_gaps(positive, source_world[s], target_world[t])
                self.assertLess(at_source, 1e-6 * diagonals[0])
                self.assertLess(at_target, 1e-6 * diagonals[1])

    def test_the_morph_command_meets_the_landmarks_of_a_file(self):
        package = module("")
        paths = [os.path.join(OPTIONS.meshes, name) for name in ("eight.off", "bob_small.ply")]
        (VS, _), (VT, _) = (package.read_mesh(path) for path in paths)
        pairs = [[int(np.argmax(VS[:, 0])), int(np.argmax(VT[:, 0]))], [int(np.argmin(VS[:, 2])),
                                                                         int(np.argmin(VT[:, 2]))]]
        with tempfile.TemporaryDirectory() as folder:
            out, landmarks = os.path.join(folder, "morph.blend"), os.path.join(folder, "landmarks.json")
            with open(landmarks, "w") as stream:
                json.dump(pairs, stream)
            result = genusmap_cli("morph", *paths, "--frames", "2", "--out", out, "--landmarks", landmarks, "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            self.assertEqual(json.loads(result.stdout)["landmarks"], pairs)
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
        positive = bpy.data.objects[f"{LABEL} positive"]
        diagonal = np.linalg.norm(VT.max(axis=0) - VT.min(axis=0))
        for s, t in pairs:  # the mesh files' vertices are world positions
            self.assertLess(landmark_gaps(positive, VS[s], VT[t])[1], 1e-6 * diagonal, (s, t))

    def test_the_morph_command_takes_the_landmark_groups_of_blend_inputs(self):
        with tempfile.TemporaryDirectory() as folder:
            inputs = []
            for name, groups in (("eight", {"east": [(3, 1.0)], "tail": [(4, 1.0)]}),
                                 ("bob_small", {"east": [(8, 1.0)]})):
                obj = open_sample(name)
                for group, members in groups.items():
                    add_feature_group(obj, group, members)
                inputs.append(os.path.join(folder, f"{name}.blend"))
                bpy.ops.wm.save_as_mainfile(filepath=inputs[-1], copy=True)
            result = genusmap_cli("morph", *inputs, "--frames", "2", "--out", os.path.join(folder, "morph.blend"),
                                  "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            report = json.loads(result.stdout)
            self.assertEqual((report["landmarks"], report["landmark_names"]), ([[3, 8]], ["east"]))
            self.assertEqual(report["landmark_warnings"], ["landmark 'tail' skipped: the vertex group "
                                                           "'gm_feature_tail' is on 'eight' but not on 'bob_small'"])

    def test_the_morph_command_refuses_a_bad_landmark_file(self):
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "morph.blend")
            bob = package_mesh_vertices("bob_small.ply")
            for name, text, words in (("shape.json", '{"nose": [1, 2]}', "expected a list"),
                                      ("broken.json", "[[1, 2]", "broken.json: "),
                                      ("range.json", f"[[0, 1], [2, {bob}]]", f"target vertex {bob} is out of range")):
                with self.subTest(file=name):
                    path = os.path.join(folder, name)
                    with open(path, "w") as stream:
                        stream.write(text)
                    result = genusmap_cli("morph", os.path.join(OPTIONS.meshes, "eight.off"),
                                          os.path.join(OPTIONS.meshes, "bob_small.ply"), "--frames", "2", "--out",
                                          out, "--landmarks", path)
                    self.assertEqual(result.returncode, 1, result.stderr[-2000:])
                    self.assertIn(words, result.stderr)
                    self.assertFalse(os.path.exists(out))


def landmark_gaps(positive, source_point, target_point):
    """The morphing positive's vertex nearest a source landmark (in its Basis key): how far it lies from that landmark,
    and in the Target key from the target's landmark, in world space (the positive is moved, never turned)."""
    location = np.array(positive.matrix_world)[:3, 3]
    keys = positive.data.shape_keys.key_blocks
    basis, final = (grab_array(keys[name].data, "co", np.float32, 3) + location for name in ("Basis", "Target"))
    nearest = int(np.argmin(np.linalg.norm(basis - source_point, axis=1)))
    return float(np.linalg.norm(basis[nearest] - source_point)), float(np.linalg.norm(final[nearest] - target_point))


def package_mesh_vertices(name):
    """How many vertices the shared mesh file ``name`` has as genusmap reads it."""
    return len(module("").read_mesh(os.path.join(OPTIONS.meshes, name))[0])
