# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake Morph: eight (genus 2) into bob_small (genus 1, moved, turned and scaled: the morph works in world space).
The baked collection is evaluated by Blender's own depsgraph at frames across the range and the evaluated mesh
counted independently (V - E + F, closed, oriented, one shell); refusals and Esc add nothing; the morph command
line writes a .blend with the collection and a PLY sequence."""

import json
import os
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
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(), {"FINISHED"})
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

    def test_far_from_the_origin_the_frames_keep_their_genus(self):
        # both meshes 2e4 units away: the objects sit at the morph's centre, so float32 keeps the caps the parts
        # share with their positives identical and Blender's Booleans exact
        source, target = open_pair()
        for obj in (source, target):
            obj.location = (obj.location[0] + 2.0e4, obj.location[1] - 1.0e4, obj.location[2] + 5.0e3)
        bpy.context.view_layer.update()
        self.assertEqual(bpy.ops.object.genusmap_bake_morph(), {"FINISHED"})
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
            for k, genus in ((1, 2), (5, 0), (FRAMES, 1)):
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
