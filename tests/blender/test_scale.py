# SPDX-License-Identifier: GPL-3.0-or-later
"""Meshes at extreme scales or far from the origin through Blender, where positions and UVs are float32: the
Unwrap operator and the command line's .blend outputs keep the shape and a flip-free map, or refuse with a reason."""

import os
import tempfile
import unittest

import bpy
import numpy as np

from support import OPTIONS, genusmap_cli, genusmap_cli_report, grab_array, open_sample, stored_uv_metrics


def module(name):
    import importlib

    return importlib.import_module(OPTIONS.module + name)


def write_off(path, V, F):
    with open(path, "w") as stream:
        stream.write(f"OFF\n{len(V)} {len(F)} 0\n")
        stream.write("".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in np.asarray(V).tolist()))
        stream.write("".join(f"3 {a} {b} {c}\n" for a, b, c in np.asarray(F).tolist()))


def eight():
    return module(".core.api").read_mesh(os.path.join(OPTIONS.meshes, "eight.off"))


class ExtremeScaleTest(unittest.TestCase):
    def test_unwrap_operator_at_large_and_small_scales(self):
        """eight.blend scaled by 1e8 and 1e-30: the stored UV map is as flip-free and as good as at scale 1."""
        unwrapping = module(".blender.unwrapping")
        uvmaps = module(".uvmaps")
        energies = {}
        for scale in (1.0, 1e8, 1e-30):
            with self.subTest(scale=scale):
                obj = open_sample("eight")
                co = grab_array(obj.data.vertices, "co", np.float32, 3).astype(np.float64) * scale
                obj.data.vertices.foreach_set("co", co.astype(np.float32).reshape(-1))
                obj.data.update()
                (plan,) = unwrapping.unwrap_objects(bpy.context, [obj], seams_mode="cut",
                                                    settings=uvmaps.UnwrapSettings())
                measured, _, _ = stored_uv_metrics(obj)
                self.assertEqual(measured["flipped"], 0)
                self.assertEqual(measured["degenerate"], 0)
                self.assertEqual(plan.result["metrics"]["flipped"], 0)
                uv = grab_array(obj.data.uv_layers.active.data, "uv", np.float32, 2)
                self.assertTrue(((uv >= 0) & (uv <= 1)).all(), "packed into the unit square")
                energies[scale] = measured["symmetric_dirichlet"]
        self.assertAlmostEqual(energies[1e8], energies[1.0], places=3)
        self.assertAlmostEqual(energies[1e-30], energies[1.0], places=3)

    def test_command_line_blend_outputs_keep_far_meshes_whole(self):
        """eight.off translated by 1e6 and 1e8, or scaled by 1e8 and 1e-30: unwrap and cut to .blend keep every
        vertex apart (the offset goes into the object's location), map without flips, and report what was saved."""
        V, F = eight()
        with tempfile.TemporaryDirectory() as folder:
            for label, W in (("offset 1e6", V + 1e6), ("offset 1e8", V + 1e8), ("scale 1e8", V * 1e8),
                             ("scale 1e-30", V * 1e-30)):
                with self.subTest(label):
                    source = os.path.join(folder, "eight.off")
                    write_off(source, W, F)
                    for command in ("unwrap", "cut"):
                        out = os.path.join(folder, f"{command}.blend")
                        record = genusmap_cli_report(self, command, source, "--out", out, "--json")
                        bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
                        obj = next(obj for obj in bpy.data.objects if obj.type == "MESH")
                        local = grab_array(obj.data.vertices, "co", np.float32, 3).astype(np.float64)
                        self.assertEqual(len(np.unique(local, axis=0)), len(V), command)
                        report = module(".core.api").analyze(local, F)
                        self.assertEqual(report["genus"], 2, command)
                        self.assertFalse([w for w in report["warnings"] if w["kind"] == "zero_area_face"], command)
                        world = local + np.asarray(obj.location, dtype=np.float64)
                        size = np.ptp(W, axis=0).max()
                        self.assertLess(np.abs(world - W).max(), 1e-3 * size + 1e-6 * np.abs(W).max(), command)
                        if command == "unwrap":
                            measured, _, _ = stored_uv_metrics(obj)
                            self.assertEqual(measured["flipped"], 0)
                            self.assertEqual(record["metrics"]["flipped"], 0)
                            self.assertLess(record["metrics"]["symmetric_dirichlet"], 4.5)

    def test_positions_beyond_float32_are_refused_for_blend_and_written_to_obj(self):
        """eight.off scaled by 1e80: a .blend cannot hold it (one line, nothing written); an OBJ can."""
        V, F = eight()
        with tempfile.TemporaryDirectory() as folder:
            source = os.path.join(folder, "huge.off")
            write_off(source, V * 1e80, F)
            out = os.path.join(folder, "huge.blend")
            result = genusmap_cli("unwrap", source, "--out", out)
            self.assertEqual(result.returncode, 1, result.stderr[-2000:])
            self.assertIn("beyond what Blender's float32", result.stderr)
            self.assertFalse(os.path.exists(out))
            record = genusmap_cli_report(self, "unwrap", source, "--out", os.path.join(folder, "huge.obj"), "--json")
            self.assertEqual(record["metrics"]["flipped"], 0)
