# SPDX-License-Identifier: GPL-3.0-or-later
"""Spherical Embedding: the Sphere shape key on genus-0 samples (its positions checked on the stored float32
values), the collection of pieces of genus-n samples (the evaluated positive, its Boolean modifiers applied, has the
sample's genus again), refusals that change nothing, the modal run's Esc, and the sphere command line."""

import json
import os
import tempfile
import types
import unittest

import bpy
import numpy as np

from support import OPTIONS, genusmap_cli, grab_array, open_sample, operator_stub, snapshot
from test_operators import operator_class

ESC = types.SimpleNamespace(type="ESC", value="PRESS")
TICK = types.SimpleNamespace(type="TIMER", value="NOTHING")


def run_sphere(**kwargs):
    return bpy.ops.object.genusmap_spherical_embedding(**kwargs)


def sphere_key(obj):
    keys = obj.data.shape_keys
    if keys is None or "Sphere" not in keys.key_blocks:
        return None
    return grab_array(keys.key_blocks["Sphere"].data, "co", np.float32, 3)


def triangles(mesh):
    mesh.calc_loop_triangles()
    return grab_array(mesh.loop_triangles, "vertices", np.int32, 3)


def chordal_flips(P, F, centre):
    P = P.astype(np.float64) - centre
    det = np.einsum("ij,ij->i", P[F[:, 0]], np.cross(P[F[:, 1]], P[F[:, 2]]))
    return int(np.count_nonzero(~(det > 0.0)))


class SphericalEmbeddingTest(unittest.TestCase):
    def check_sphere(self, obj):
        co = grab_array(obj.data.vertices, "co", np.float32, 3).astype(np.float64)
        key = sphere_key(obj)
        self.assertIsNotNone(key)
        centre = co.mean(axis=0)
        radius = np.sqrt(np.mean(np.sum((co - centre) ** 2, axis=1)))
        distance = np.linalg.norm(key.astype(np.float64) - centre, axis=1)
        self.assertLess(np.max(np.abs(distance / radius - 1.0)), 1e-5)
        self.assertEqual(chordal_flips(key, triangles(obj.data), centre), 0)
        self.assertEqual(obj.data.shape_keys.key_blocks[0].name, "Basis")

    def test_spot_gets_a_sphere_shape_key_and_keeps_its_mesh(self):
        for mode in ("CONFORMAL", "AREA_BALANCED"):
            with self.subTest(mode=mode):
                obj = open_sample("spot")
                before = snapshot(obj.data)
                self.assertEqual(run_sphere(mode=mode), {"FINISHED"})
                self.check_sphere(obj)
                self.assertEqual(snapshot(obj.data), before)
                # Running again refreshes the key instead of adding a second one.
                self.assertEqual(run_sphere(mode=mode), {"FINISHED"})
                self.assertEqual([k.name for k in obj.data.shape_keys.key_blocks], ["Basis", "Sphere"])

    def test_holes_are_filled_for_the_map_or_refused(self):
        obj = open_sample("holes")
        self.assertEqual(run_sphere(), {"FINISHED"})
        self.check_sphere(obj)
        obj = open_sample("holes")
        before = snapshot(obj.data)
        with self.assertRaises(RuntimeError) as raised:
            run_sphere(fill_holes=False)
        self.assertIn("hole", str(raised.exception))
        self.assertIsNone(obj.data.shape_keys)
        self.assertEqual(snapshot(obj.data), before)

    def check_pieces(self, name, genus):
        top = bpy.data.collections[f"{name} spheres"]
        positive = bpy.data.objects[f"{name} positive"]
        negatives = [o for o in top.all_objects if o is not positive]
        self.assertEqual(len(negatives), genus)
        for obj in [positive] + negatives:
            self.check_sphere(obj)
        for obj in negatives:
            self.assertEqual(obj.display_type, "WIRE")
            self.assertTrue(obj.hide_render)
        modifiers = [(m.type, m.operation, m.operand_type, m.solver) for m in positive.modifiers]
        self.assertTrue(modifiers)
        self.assertTrue(all(m[0] == "BOOLEAN" and m[2] == "COLLECTION" and m[3] == "EXACT" for m in modifiers))
        # at shape key value 0 the evaluated positive is the sample again: closed, one piece, its genus
        depsgraph = bpy.context.evaluated_depsgraph_get()
        evaluated = positive.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        try:
            edges = grab_array(mesh.edges, "vertices", np.int32, 2)
            chi = len(mesh.vertices) - len(edges) + len(mesh.polygons)
            self.assertEqual(chi, 2 - 2 * genus)
            mesh.calc_loop_triangles()
            faces = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
            directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
            self.assertEqual(len(np.unique(directed, axis=0)), len(directed))  # closed and oriented
        finally:
            evaluated.to_mesh_clear()

    def test_a_genus_n_mesh_gets_a_positive_and_its_negatives(self):
        for sample, genus in (("bob_small", 1), ("eight", 2)):
            with self.subTest(sample=sample):
                obj = open_sample(sample)
                before = snapshot(obj.data)
                self.assertEqual(run_sphere(), {"FINISHED"})
                self.check_pieces(sample, genus)
                self.assertIsNone(obj.data.shape_keys)
                self.assertEqual(snapshot(obj.data), before)

    def test_overlapping_parts_get_one_modifier_per_run(self):
        """A coarse 4x2 hole grid: later loops run over earlier caps, so the parts are undone in reverse order."""
        import shapes

        bpy.ops.wm.read_homefile(use_empty=True)
        V, F = shapes.voxel_triangles(shapes.hole_grid_cells(4, 2))
        mesh = bpy.data.meshes.new("grid")
        mesh.from_pydata(V.tolist(), [], F.tolist())
        obj = bpy.data.objects.new("grid", mesh)
        bpy.context.scene.collection.objects.link(obj)
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        self.assertEqual(run_sphere(), {"FINISHED"})
        self.check_pieces("grid", 8)
        # one modifier per run of parts, in reverse order of removal, each with its numbered collection
        names = [m.collection.name for m in bpy.data.objects["grid positive"].modifiers]
        self.assertTrue(all(name.split()[-1].isdigit() for name in names), names)

    def test_a_genus_n_mesh_with_holes_gets_its_holes_closed(self):
        obj = open_sample("double-torus-3-holes")
        before = snapshot(obj.data)
        self.assertEqual(run_sphere(), {"FINISHED"})
        self.check_pieces("double-torus-3-holes", 2)
        self.assertEqual(snapshot(obj.data), before)  # the mesh itself keeps its holes

    def test_a_failed_genus_n_run_adds_nothing(self):
        obj = open_sample("double-torus-3-holes")  # genus 2 with holes, refused: handle removal needs a closed surface
        before = snapshot(obj.data)
        collections, objects = len(bpy.data.collections), len(bpy.data.objects)
        with self.assertRaises(RuntimeError) as raised:
            run_sphere(fill_holes=False)
        self.assertIn("hole", str(raised.exception))
        self.assertEqual((len(bpy.data.collections), len(bpy.data.objects)), (collections, objects))
        self.assertEqual(snapshot(obj.data), before)

    def test_one_refused_object_keeps_every_object_unchanged(self):
        spot = open_sample("spot")
        source = os.path.join(OPTIONS.samples, "double-torus-3-holes.blend", "Object")
        bpy.ops.wm.append(filepath=os.path.join(source, "double-torus-3-holes"), directory=source,
                          filename="double-torus-3-holes")
        other = bpy.data.objects["double-torus-3-holes"]
        spot.select_set(True)
        other.select_set(True)
        collections = len(bpy.data.collections)
        with self.assertRaises(RuntimeError):
            run_sphere(fill_holes=False)  # spot needs no filling; the other is refused for its holes
        self.assertIsNone(spot.data.shape_keys)
        self.assertIsNone(other.data.shape_keys)
        self.assertEqual(len(bpy.data.collections), collections)

    def test_escape_adds_nothing_and_the_tick_adds_the_key(self):
        for escape, sample in ((True, "spot"), (False, "spot"), (True, "eight")):
            with self.subTest(escape=escape, sample=sample):
                obj = open_sample(sample)
                collections = len(bpy.data.collections)
                stub = operator_stub(operator_class("sphere"))
                stub._plans = stub._begin(bpy.context)
                self.assertIsNotNone(stub._plans, stub.reports)
                stub._worker = stub._new_worker(stub._plans)
                stub._worker.start()
                stub._worker.join(timeout=300)
                if escape:
                    self.assertEqual(stub.modal(bpy.context, ESC), {"RUNNING_MODAL"})
                outcome = stub.modal(bpy.context, TICK)
                if escape:
                    self.assertEqual(outcome, {"CANCELLED"})
                    self.assertIsNone(obj.data.shape_keys)
                    self.assertEqual(len(bpy.data.collections), collections)
                else:
                    self.assertEqual(outcome, {"FINISHED"}, stub.reports)
                    self.check_sphere(obj)
                    summary = [text for level, text in stub.reports if level == {"INFO"}]
                    self.assertTrue(summary[0].startswith("spot: 1 sphere, bijective"), stub.reports)

    def test_the_sphere_command_writes_a_blend_and_obj_pieces(self):
        with tempfile.TemporaryDirectory() as folder:
            source = os.path.join(OPTIONS.meshes, "spot.obj")
            out = os.path.join(folder, "spot-sphere.blend")
            result = genusmap_cli("sphere", source, "--out", out, "--json")
            self.assertEqual(result.returncode, 0, result.stderr)
            report = json.loads(result.stdout)
            self.assertTrue(report["bijective"])
            self.assertEqual(report["metrics"]["flipped"], 0)
            self.assertTrue(os.path.isfile(out))
            pieces = os.path.join(folder, "pieces")
            result = genusmap_cli("sphere", source, "--out", pieces, "--mode", "area_balanced")
            self.assertEqual(result.returncode, 0, result.stderr)
            written = sorted(os.listdir(pieces))
            self.assertIn("spot.obj", written)
            self.assertIn("spot-sphere.obj", written)
            refused = genusmap_cli("sphere", os.path.join(OPTIONS.meshes, "double-torus-3-holes.off"), "--out", out,
                                   "--refuse-holes")
            self.assertNotEqual(refused.returncode, 0)
            self.assertIn("hole", refused.stderr)

    def test_the_sphere_command_writes_the_pieces_of_a_genus_n_mesh(self):
        with tempfile.TemporaryDirectory() as folder:
            source = os.path.join(OPTIONS.meshes, "eight.off")
            pieces = os.path.join(folder, "pieces")
            result = genusmap_cli("sphere", source, "--out", pieces, "--json")
            self.assertEqual(result.returncode, 0, result.stderr)
            report = json.loads(result.stdout)
            self.assertEqual(report["genus"], 2)
            self.assertTrue(report["bijective"] and report["reconstruction"]["ok"])
            self.assertEqual([p["role"] for p in report["pieces"]][0], "positive")
            self.assertTrue(all(p["metrics"]["flipped"] == 0 for p in report["pieces"]))
            written = sorted(os.listdir(pieces))
            for stem in ("eight-positive", "eight-negative-1", "eight-negative-2"):
                self.assertIn(stem + ".obj", written)
                self.assertIn(stem + "-sphere.obj", written)
            out = os.path.join(folder, "eight-spheres.blend")
            result = genusmap_cli("sphere", source, "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn("genus 2: 1 positive + 2 negatives", result.stdout)
            bpy.ops.wm.open_mainfile(filepath=out)
            self.check_pieces("eight", 2)
