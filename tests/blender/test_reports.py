# SPDX-License-Identifier: GPL-3.0-or-later
"""What is reported is what was written: the info bar's and the sidebar's counts are the user's vertices, edges and
polygons, messages name Blender polygons, non-orientable surfaces are worded truthfully and long sidebar text is
wrapped, and Unwrap's metrics are measured on the UVs as stored in the UV layer after packing."""

import json
import os
import tempfile
import types
import unittest

import bpy
import numpy as np

from shapes import genus3_plate_quads, klein_quads, moebius_quads
from support import OPTIONS, MockLayout, genusmap_cli_report, open_sample, operator_stub, read_obj, stored_uv_metrics


def module(name):
    import importlib

    return importlib.import_module(OPTIONS.module + name)


# ----------------------------------------------------------------------------------------------- generated meshes

def new_object(name, V, polygons):
    """A new scene holding only a mesh object ``name`` made of ``polygons``, selected and active."""
    bpy.ops.wm.read_homefile(use_empty=True)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(np.asarray(V).tolist(), [], np.asarray(polygons).tolist())
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def analyze_with_reports(context):
    stub = operator_stub(module(".ops.analyze_topology").GENUSMAP_OT_analyze_topology)
    return stub.execute(context), stub.reports


def sidebar_texts(context):
    panels = module(".ui.view3d_pt_genusmap")
    layout = MockLayout()
    panel = types.SimpleNamespace(layout=layout, draw_report=panels.VIEW3D_PT_genusmap_topology.draw_report)
    panels.VIEW3D_PT_genusmap_topology.draw(panel, context)
    components = MockLayout()
    panels.VIEW3D_PT_genusmap_components.draw(types.SimpleNamespace(layout=components), context)
    return layout.texts, components.texts


class ReportCountsTest(unittest.TestCase):
    """Counts of the user's polygons, in the sidebar, the info bar and the stored report."""

    def test_quad_meshes_report_blender_counts(self):
        for name, make in (("plate", genus3_plate_quads), ("strip", moebius_quads), ("klein", klein_quads)):
            with self.subTest(mesh=name):
                obj = new_object(name, *make())
                mesh = obj.data
                counts = (len(mesh.vertices), len(mesh.edges), len(mesh.polygons))
                outcome, reports = analyze_with_reports(bpy.context)
                self.assertEqual(outcome, {"FINISHED"}, reports)
                stored = module(".props").stored_report(bpy.context.scene, name)
                self.assertEqual((stored["vertices"], stored["polygon_edges"], stored["polygons"]), counts)
                mesh.calc_loop_triangles()
                self.assertEqual(stored["faces"], len(mesh.loop_triangles))
                self.assertEqual(counts[0] - counts[1] + counts[2], stored["euler_characteristic"])
                texts, rows = sidebar_texts(bpy.context)
                self.assertEqual(texts[texts.index("Vertices / edges / polygons") + 1], "%d / %d / %d" % counts)
                self.assertEqual(texts[texts.index("Triangles") + 1], str(len(mesh.loop_triangles)))
                self.assertTrue(" ".join(line.strip() for line in rows).endswith(f", {counts[2]} polygons"), rows)
                info = [text for level, text in reports if "INFO" in level and text.startswith(f"{name}: ")]
                self.assertIn("%d vertices, %d edges, %d polygons" % counts, info[0])
                if name == "plate":
                    self.assertEqual(stored["genus"], 3)
                    self.assertEqual(texts[texts.index("Genus") + 1], "3")

    def test_messages_name_blender_polygons(self):
        """The strip's orientation clash and re-oriented faces are named by polygon (each quad is two triangles,
        so a triangle index would point at another polygon)."""
        V, quads = moebius_quads()
        obj = new_object("strip", V, quads)
        outcome, reports = analyze_with_reports(bpy.context)
        self.assertEqual(outcome, {"FINISHED"}, reports)
        stored = module(".props").stored_report(bpy.context.scene, "strip")
        (warning,) = [w for w in stored["warnings"] if w["kind"] == "non_orientable"]
        polygon = obj.data.polygons[warning["example"]]
        edge = warning["message"].split("first: edge (")[1].split(")")[0]
        a, b = (int(text) for text in edge.split(", "))
        self.assertIn(f"of polygon {warning['example']}", warning["message"])
        self.assertTrue({a, b} <= set(polygon.vertices), (warning["message"], list(polygon.vertices)))
        for finding in stored["repairs"] + stored["warnings"]:
            self.assertNotRegex(finding["message"], r"\bface \d")
        messages = [text for _, text in reports]
        self.assertTrue(any(f"of polygon {warning['example']}" in text for text in messages), messages)


    def test_cut_and_unwrap_messages_name_blender_polygons(self):
        """A polygon repeating another: Analyze, Cut Handles and Unwrap (its own triangle numbering is that of the
        faces it unwraps) all name it by its Blender polygon index."""
        V, quads = genus3_plate_quads()
        duplicate = len(quads)
        new_object("plate", V, np.vstack([quads, quads[7:8]]))
        analysis = module(".blender.analysis")
        cutting = module(".blender.cutting")
        unwrapping = module(".blender.unwrapping")
        obj = bpy.data.objects["plate"]
        reports = {"analyze": analysis.analyze_object(obj), "cut": cutting.plan_cut(obj).result}
        (plan,) = unwrapping.unwrap_objects(bpy.context, [obj], seams_mode="cut")
        reports["unwrap"] = plan.result
        for tool, result in reports.items():
            (repair,) = [r for r in result["repairs"] if r["kind"] == "duplicate_face"]
            self.assertEqual(repair["example"], duplicate, tool)
            self.assertIn(f"first: polygon {duplicate} (triangle ", repair["message"], tool)
            self.assertNotRegex(repair["message"], r"\bface \d", tool)


class NonOrientableWordingTest(unittest.TestCase):
    def test_klein_bottle_and_moebius_in_the_sidebar(self):
        for name, make, crosscaps, loops in (("klein", klein_quads, "2", "0"), ("strip", moebius_quads, "1", "1")):
            with self.subTest(mesh=name):
                new_object(name, *make())
                outcome, reports = analyze_with_reports(bpy.context)
                self.assertEqual(outcome, {"FINISHED"}, reports)
                texts, rows = sidebar_texts(bpy.context)
                self.assertNotIn("Genus", texts, "a surface without orientable parts has no genus")
                self.assertEqual(texts[texts.index("Crosscaps") + 1], crosscaps)
                self.assertEqual(texts[texts.index("Orientable") + 1], "no")
                self.assertEqual(texts[texts.index("Boundary loops") + 1], loops)
                self.assertFalse([text for text in texts if "orientable parts" in text or "like a Moebius" in text])
                plural = "" if crosscaps == "1" else "s"
                self.assertTrue(" ".join(line.strip() for line in rows).startswith(
                    f"#0: non-orientable, {crosscaps} crosscap{plural}, {loops} boundary loop"), rows)
                info = [text for level, text in reports if "INFO" in level and text.startswith(f"{name}: ")]
                self.assertTrue(info[0].startswith(f"{name}: non-orientable, {crosscaps} crosscap{plural}, "), info)
                # the warning: several labels, none longer than the sidebar's line, together the whole message
                stored = module(".props").stored_report(bpy.context.scene, name)
                (warning,) = [w["message"] for w in stored["warnings"] if w["kind"] == "non_orientable"]
                self.assertIn("contains a Moebius strip", warning)
                width = module(".ui.view3d_pt_genusmap").LABEL_WIDTH
                first = next(i for i, text in enumerate(texts) if len(text) > 20 and warning.startswith(text))
                lines = texts[first:first + len(texts)]
                joined, used = "", 0
                for line in lines:
                    if len(joined) >= len(warning):
                        break
                    joined = (joined + " " + line).strip()
                    used += 1
                self.assertEqual(joined, warning)
                self.assertGreater(used, 3)
                self.assertTrue(all(len(line) <= width for line in lines[:used]), lines[:used])


    def test_every_sidebar_label_fits(self):
        """No label of the genusmap sidebar is longer than a sidebar line (Blender would cut it off)."""
        panels = module(".ui.view3d_pt_genusmap")
        width = panels.LABEL_WIDTH
        new_object("klein", *klein_quads())
        outcome, reports = analyze_with_reports(bpy.context)
        self.assertEqual(outcome, {"FINISHED"}, reports)
        texts = []
        for panel in (panels.VIEW3D_PT_genusmap_topology, panels.VIEW3D_PT_genusmap_components,
                      panels.VIEW3D_PT_genusmap_cut, panels.VIEW3D_PT_genusmap_unwrap):
            layout = MockLayout()
            panel.draw(types.SimpleNamespace(layout=layout, draw_report=panels.VIEW3D_PT_genusmap_topology.draw_report),
                       bpy.context)
            texts += layout.texts
        self.assertTrue(any("Adjust Last" in text for text in texts), texts)
        self.assertEqual([text for text in texts if len(text) > width], [])


class StoredUVMetricsTest(unittest.TestCase):
    """Unwrap's report is measured on the UV layer as Blender stores it after Pack Islands (float32)."""

    def test_report_is_measured_on_the_stored_uvs(self):
        unwrapping = module(".blender.unwrapping")
        uvmaps = module(".uvmaps")
        # elephant-with-holes: harmonic weights map its trunk's tiny triangles flip-free in float64, but packed and
        # stored in float32 some of them fold; the others stay flip-free when stored.
        for sample, method in (("elephant-with-holes", "harmonic"), ("elephant-with-holes", "mvc"),
                               ("elephant-with-holes", "tutte"), ("eight", "mvc"), ("spot", "harmonic")):
            with self.subTest(sample=sample, method=method):
                obj = open_sample(sample)
                (plan,) = unwrapping.unwrap_objects(bpy.context, [obj], seams_mode="cut",
                                                    settings=uvmaps.UnwrapSettings(method=method))
                measured, uv, _ = stored_uv_metrics(obj, plan.layer_name)
                metrics = plan.result["metrics"]
                self.assertEqual(metrics["flipped"], measured["flipped"])
                self.assertAlmostEqual(metrics["symmetric_dirichlet"], measured["symmetric_dirichlet"], places=6)
                self.assertIn("computed_metrics", plan.result)
                folded = [w for w in plan.result["warnings"] if w["kind"] == "folded_by_storage"]
                newly = measured["flipped"] - plan.result["computed_metrics"]["flipped"]
                if newly > 0:
                    self.assertEqual(len(folded), 1)
                    self.assertTrue(folded[0]["message"].startswith(
                        f"{folded[0]['count']} triangle{'' if folded[0]['count'] == 1 else 's'} flipped or "
                        "collapsed by packing/float32 storage; first: polygon "), folded[0])
                    self.assertGreaterEqual(folded[0]["count"], newly)
                else:
                    self.assertFalse(folded)
                line = uvmaps.unwrap_summary_line(plan.result)
                self.assertIn(f", {measured['flipped']} flipped,", line)
                if (sample, method) == ("elephant-with-holes", "harmonic"):
                    self.assertEqual(plan.result["computed_metrics"]["flipped"], 0)
                    self.assertGreater(measured["flipped"], 0, "the case that folds in float32 no longer does")

    def test_info_bar_says_what_is_stored(self):
        """Through the operator (synchronous path): the info bar's flip count is that of the stored UV layer."""
        obj = open_sample("elephant-with-holes")
        stub = operator_stub(module(".ops.unwrap").GENUSMAP_OT_unwrap, method="HARMONIC", seams="CUT")
        self.assertEqual(stub.execute(bpy.context), {"FINISHED"}, stub.reports)
        measured, _, _ = stored_uv_metrics(obj)
        self.assertGreater(measured["flipped"], 0)
        summary = [text for level, text in stub.reports if "INFO" in level and text.startswith(f"{obj.name}: ")]
        self.assertIn(f", {measured['flipped']} flipped,", summary[0])
        folded = [text for level, text in stub.reports if "WARNING" in level and "by packing/float32 storage" in text]
        self.assertEqual(len(folded), 1, stub.reports)
        self.assertIn(f"{obj.name}: {measured['flipped']} triangle", folded[0])

    def test_edit_mode_reads_the_edit_mesh(self):
        unwrapping = module(".blender.unwrapping")
        uvmaps = module(".uvmaps")
        obj = open_sample("elephant-with-holes")
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_all(action="SELECT")
        try:
            (plan,) = unwrapping.unwrap_objects(bpy.context, [obj], seams_mode="cut",
                                                settings=uvmaps.UnwrapSettings(method="harmonic"))
        finally:
            bpy.ops.object.mode_set(mode="OBJECT")
        measured, _, _ = stored_uv_metrics(obj, plan.layer_name)
        self.assertGreater(measured["flipped"], 0)
        self.assertEqual(plan.result["metrics"]["flipped"], measured["flipped"])

    def test_command_line_blend_report_is_measured_on_the_saved_uvs(self):
        """unwrap .blend -> .blend --json: the report's metrics are those of the UV layer in the saved file."""
        with tempfile.TemporaryDirectory() as folder:
            out = os.path.join(folder, "out.blend")
            record = genusmap_cli_report(self, "unwrap", os.path.join(OPTIONS.samples, "elephant-with-holes.blend"),
                                         "--out", out, "--method", "harmonic", "--json")
            bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
            obj = bpy.data.objects["elephant-with-holes"]
            measured, _, _ = stored_uv_metrics(obj)
        self.assertGreater(measured["flipped"], 0)
        self.assertEqual(record["metrics"]["flipped"], measured["flipped"], json.dumps(record["metrics"]))
        self.assertEqual(record["computed_metrics"]["flipped"], 0)
        self.assertEqual([w["count"] for w in record["warnings"] if w["kind"] == "folded_by_storage"],
                         [measured["flipped"]])

    def test_command_line_reports_are_measured_on_what_is_written(self):
        """unwrap mesh file -> .blend, .blend -> OBJ and mesh file -> OBJ (--json): each report's flip count and
        distortion are those of the UVs in the written file (Blender's float32 layer, or the OBJ's 'vt' lines)."""
        api = module(".core.api")
        elephant_off = os.path.join(OPTIONS.meshes, "elephant-with-holes.off")
        elephant_blend = os.path.join(OPTIONS.samples, "elephant-with-holes.blend")
        with tempfile.TemporaryDirectory() as folder:
            for source, suffix in ((elephant_off, ".blend"), (elephant_blend, ".obj"), (elephant_off, ".obj")):
                with self.subTest(source=os.path.basename(source), output=suffix):
                    out = os.path.join(folder, "out" + suffix)
                    record = genusmap_cli_report(self, "unwrap", source, "--out", out, "--method", "harmonic",
                                                 "--json")
                    if suffix == ".blend":
                        bpy.ops.wm.open_mainfile(filepath=out, load_ui=False)
                        obj = next(obj for obj in bpy.data.objects if obj.type == "MESH")
                        measured, _, _ = stored_uv_metrics(obj)
                    else:
                        measured = obj_file_metrics(api, out)
                    self.assertIn("computed_metrics", record)
                    self.assertEqual(record["metrics"]["flipped"], measured["flipped"], json.dumps(record["metrics"]))
                    reported, written = record["metrics"]["symmetric_dirichlet"], measured["symmetric_dirichlet"]
                    self.assertLessEqual(abs(reported - written), 1e-6 * max(1.0, abs(written)), (reported, written))
                    newly = measured["flipped"] - record["computed_metrics"]["flipped"]
                    folded = [w["count"] for w in record["warnings"] if w["kind"] == "folded_by_storage"]
                    self.assertEqual(len(folded), 1 if newly > 0 else 0, record["warnings"])


def obj_file_metrics(api, path):
    """genusmap's uv_metrics of an OBJ file's polygons (fan-triangulated) with their 'vt' corners."""
    written = read_obj(path)
    T, TU = written.fan_triangles()
    return api.uv_metrics(written.v, T, written.vt[TU], overlaps=False)
