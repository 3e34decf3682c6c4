# SPDX-License-Identifier: GPL-3.0-or-later
"""The command line never destroys data and keeps its streams clean: an output that is one of the inputs is refused,
outputs are replaced atomically (a failed write leaves the previous file), with --json stdout holds only JSON,
failures included, and bad option values are refused in one line; every operator's redo panel draws every property.
"""

import hashlib
import json
import os
import tempfile
import types
import unittest

import bpy

from support import (
    OPTIONS,
    MockLayout,
    genusmap_cli_in,
    read_obj,
    write_torus_obj,
)

TORUS_VERTICES = TORUS_QUADS = 24 * 12  # write_torus_obj's default size


def _digest(path):
    with open(path, "rb") as stream:
        return hashlib.sha256(stream.read()).hexdigest()


def _listing(folder):
    return sorted(os.listdir(folder))


def _one_line(test, stderr, prefix):
    """The single non-empty stderr line that starts with ``prefix`` (Blender's own messages may come too)."""
    lines = [line for line in stderr.splitlines() if line.startswith("genusmap:")]
    test.assertEqual(len(lines), 1, stderr[-2000:])
    test.assertTrue(lines[0].startswith(prefix), lines[0])
    test.assertNotIn("Traceback", stderr)
    return lines[0]


def _torus_blend(path):
    """Save a .blend holding one quad torus object (Blender's main file is replaced by an empty scene)."""
    folder = os.path.dirname(path)
    obj_path = os.path.join(folder, "torus-source.obj")
    write_torus_obj(obj_path)
    written = read_obj(obj_path)
    os.remove(obj_path)
    bpy.ops.wm.read_homefile(use_empty=True)
    mesh = bpy.data.meshes.new("torus")
    mesh.from_pydata(written.v.tolist(), [], written.faces)
    bpy.context.scene.collection.objects.link(bpy.data.objects.new("torus", mesh))
    bpy.ops.wm.save_as_mainfile(filepath=path, copy=True)


class SameFileCommandLineTest(unittest.TestCase):
    def test_an_output_that_is_the_input_is_refused(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            os.symlink("torus.obj", os.path.join(folder, "link.obj"))
            os.link(os.path.join(folder, "torus.obj"), os.path.join(folder, "hard.obj"))
            before, files = _digest(os.path.join(folder, "torus.obj")), _listing(folder)
            aliases = ["torus.obj", "./torus.obj", os.path.join(folder, "torus.obj"), "link.obj", "hard.obj",
                       os.path.join("..", os.path.basename(folder), "torus.obj")]
            for command in ("cut", "unwrap"):
                for alias in aliases:
                    for json_flag in ((), ("--json",)):
                        with self.subTest(command=command, out=alias, json=bool(json_flag)):
                            result = genusmap_cli_in(folder, command, "torus.obj", "--out", alias, *json_flag)
                            self.assertEqual(result.returncode, 2, result.stderr[-2000:])
                            line = _one_line(self, result.stderr, f"genusmap: {command}: refusing to write {alias}")
                            self.assertIn("it is the input torus.obj", line)
                            if json_flag:
                                self.assertEqual(json.loads(result.stdout)["exit_code"], 2)
                            else:
                                self.assertEqual(result.stdout, "")
                            self.assertEqual(_digest(os.path.join(folder, "torus.obj")), before)
                            self.assertEqual(_listing(folder), files)

    def test_a_blend_input_is_not_saved_over(self):
        with tempfile.TemporaryDirectory() as folder:
            _torus_blend(os.path.join(folder, "torus.blend"))
            os.symlink("torus.blend", os.path.join(folder, "link.blend"))
            before, files = _digest(os.path.join(folder, "torus.blend")), _listing(folder)
            for command, alias in (("unwrap", "./torus.blend"), ("cut", "link.blend"), ("unwrap", "torus.blend")):
                with self.subTest(command=command, out=alias):
                    result = genusmap_cli_in(folder, command, "torus.blend", "--out", alias)
                    self.assertEqual(result.returncode, 2, result.stderr[-2000:])
                    _one_line(self, result.stderr, f"genusmap: {command}: refusing to write {alias}: it is the input "
                              "torus.blend")
                    self.assertEqual(_digest(os.path.join(folder, "torus.blend")), before)
                    self.assertEqual(_listing(folder), files)


class AtomicOutputCommandLineTest(unittest.TestCase):
    PREVIOUS = b"# the previous output, which a failed run must leave as it is\n" * 4

    def test_a_failed_write_leaves_the_previous_output(self):
        # A 4 KiB file-size limit: the OBJ (about 40 KB) or .blend cannot be written completely.
        for command in ("cut", "unwrap"):
            for out in ("previous.obj", "previous.blend"):
                with self.subTest(command=command, out=out), tempfile.TemporaryDirectory() as folder:
                    write_torus_obj(os.path.join(folder, "torus.obj"))
                    with open(os.path.join(folder, out), "wb") as stream:
                        stream.write(self.PREVIOUS)
                    files = _listing(folder)
                    result = genusmap_cli_in(folder, command, "torus.obj", "--out", out, "--json",
                                             file_size_limit=4096)
                    self.assertEqual(result.returncode, 1, result.stderr[-2000:])
                    reason = "cannot write it: File too large" if out.endswith(".obj") else "Blender cannot write it"
                    line = _one_line(self, result.stderr, f"genusmap: {command}: {out}: ")
                    self.assertIn(reason, line)
                    self.assertIn(reason, json.loads(result.stdout)["error"])
                    with open(os.path.join(folder, out), "rb") as stream:
                        self.assertEqual(stream.read(), self.PREVIOUS)
                    self.assertEqual(_listing(folder), files, "no temporary file may be left behind")

    def test_a_successful_write_replaces_the_whole_file(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            for out in ("out.obj", "target.obj"):
                with open(os.path.join(folder, out), "wb") as stream:
                    stream.write(self.PREVIOUS * 1000)  # longer than the new output: no stale tail may remain
            os.chmod(os.path.join(folder, "out.obj"), 0o640)
            os.symlink("target.obj", os.path.join(folder, "link.obj"))
            files = _listing(folder)
            for out, written in (("out.obj", "out.obj"), ("link.obj", "target.obj")):
                with self.subTest(out=out):
                    result = genusmap_cli_in(folder, "unwrap", "torus.obj", "--out", out, "--json")
                    self.assertEqual(result.returncode, 0, result.stderr[-2000:])
                    obj = read_obj(os.path.join(folder, written))
                    self.assertEqual((len(obj.v), len(obj.f)), (TORUS_VERTICES, TORUS_QUADS))
                    with open(os.path.join(folder, written), "rb") as stream:
                        self.assertNotIn(b"previous output", stream.read())
                    self.assertEqual(_listing(folder), files)
            self.assertEqual(os.stat(os.path.join(folder, "out.obj")).st_mode & 0o777, 0o640)
            self.assertTrue(os.path.islink(os.path.join(folder, "link.obj")), "a symlink is written through")


class JsonStdoutCommandLineTest(unittest.TestCase):
    def test_a_file_blender_cannot_read_gives_json_on_stdout(self):
        with tempfile.TemporaryDirectory() as folder:
            with open(os.path.join(folder, "fake.blend"), "w") as stream:
                stream.write("this is a text file, not a .blend\n")
            result = genusmap_cli_in(folder, "analyze", "fake.blend", "--json")
            self.assertEqual(result.returncode, 1, result.stderr[-2000:])
            report = json.loads(result.stdout)  # nothing before or after the document
            self.assertEqual(report["command"], "analyze")
            self.assertIn("fake.blend: Blender cannot open it", report["error"])
            self.assertIn("File format is not supported", result.stderr)  # Blender's own message: on stderr
            self.assertNotIn("File format", result.stdout.replace(report["error"], ""))
            _one_line(self, result.stderr, "genusmap: analyze: fake.blend: Blender cannot open it")

    def test_batch_with_broken_files_gives_only_json_lines(self):
        with tempfile.TemporaryDirectory() as folder:
            with open(os.path.join(folder, "fake.blend"), "w") as stream:
                stream.write("not a blend file\n")
            with open(os.path.join(folder, "garbage.off"), "w") as stream:
                stream.write("OFF\ngarbage\n")
            write_torus_obj(os.path.join(folder, "torus.obj"))
            result = genusmap_cli_in(folder, "batch", ".", "--json")
            self.assertEqual(result.returncode, 1, result.stderr[-2000:])
            records = [json.loads(line) for line in result.stdout.splitlines()]  # every line one JSON document
            self.assertEqual([record["name"] for record in records], ["fake.blend", "garbage.off", "torus.obj"])
            self.assertIn("Blender cannot open it", records[0]["error"])
            self.assertIn("error", records[1])
            self.assertEqual((records[2]["genus"], records[2]["polygons"]), (1, TORUS_QUADS))
            self.assertIn("File format is not supported", result.stderr)

    def test_every_failure_with_json_prints_one_json_document(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            for args in (("analyze", "missing.off"), ("cut", "missing.off", "--out", "x.obj"),
                         ("unwrap", "torus.obj", "--out", "x.txt"), ("unwrap", "torus.obj", "--out", "x.blend",
                                                                     "--method", "abf"),
                         ("cut", "torus.obj"), ("batch", "no-such-folder")):
                with self.subTest(args=args):
                    result = genusmap_cli_in(folder, *args, "--json")
                    self.assertIn(result.returncode, (1, 2), result.stderr[-2000:])
                    report = json.loads(result.stdout)
                    self.assertEqual((report["command"], report["exit_code"]), (args[0], result.returncode))
                    line = _one_line(self, result.stderr, f"genusmap: {args[0]}: ")
                    self.assertEqual(line, f"genusmap: {args[0]}: {report['error']}")
            self.assertEqual(_listing(folder), ["torus.obj"])

    def test_blenders_reports_of_a_saved_file_stay_off_stdout(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            for command in ("cut", "unwrap"):
                with self.subTest(command=command):
                    result = genusmap_cli_in(folder, command, "torus.obj", "--out", f"{command}.blend", "--json")
                    self.assertEqual(result.returncode, 0, result.stderr[-2000:])
                    self.assertEqual(json.loads(result.stdout)["output"], os.path.join(folder, f"{command}.blend"))
                    self.assertIn("Saved", result.stderr)


class OptionCheckCommandLineTest(unittest.TestCase):
    BAD = (
        ("unwrap", "--iterations", "99999999999"),
        ("unwrap", "--iterations", "-1"),
        ("unwrap", "--iterations", "2.5"),
        ("unwrap", "--margin", "nan"),
        ("unwrap", "--margin", "0.25"),
        ("unwrap", "--angle-weight", "inf"),
        ("unwrap", "--angle-weight", "-1"),
        ("unwrap", "--max-stretch", "0.5"),
        ("unwrap", "--max-stretch", "nan"),
        ("unwrap", "--target-distortion", "-inf"),
        ("unwrap", "--method", "abf"),
        ("cut", "--mode", "spiral"),
        ("cut", "--join", "straight"),
    )

    def test_bad_values_are_refused_in_one_line(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            for command, option, value in self.BAD:
                for json_flag in ((), ("--json",)):
                    with self.subTest(option=option, value=value, json=bool(json_flag)):
                        result = genusmap_cli_in(folder, command, "torus.obj", "--out", "out.obj", option, value,
                                                 *json_flag)
                        self.assertEqual(result.returncode, 2, result.stderr[-2000:])
                        line = _one_line(self, result.stderr, f"genusmap: {command}: {option}: ")
                        self.assertLess(len(line), 300)
                        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
                        if json_flag:
                            self.assertEqual(f"genusmap: {command}: " + json.loads(result.stdout)["error"], line)
                        else:
                            self.assertEqual(result.stdout, "")
            self.assertEqual(_listing(folder), ["torus.obj"])

    def test_values_at_the_limits_are_accepted(self):
        with tempfile.TemporaryDirectory() as folder:
            write_torus_obj(os.path.join(folder, "torus.obj"))
            result = genusmap_cli_in(folder, "unwrap", "torus.obj", "--out", "out.obj", "--iterations", "0",
                                     "--margin", "0", "--angle-weight", "0", "--max-stretch", "1",
                                     "--target-distortion", "0", "--json")
            self.assertEqual(result.returncode, 0, result.stderr[-2000:])
            self.assertEqual(json.loads(result.stdout)["metrics"]["flipped"], 0)


class RedoPanelTest(unittest.TestCase):
    """Every property of every genusmap operator is drawn by its redo panel's draw(), whatever the other values."""

    def _operators(self):
        classes = [cls for cls in bpy.types.Operator.__subclasses__()
                   if cls.__module__.startswith(OPTIONS.module + ".")]
        idnames = {cls.bl_idname for cls in classes}
        for expected in ("mesh.genusmap_analyze_topology", "mesh.genusmap_cut_handles", "mesh.genusmap_unwrap"):
            self.assertIn(expected, idnames)
        return classes

    @staticmethod
    def _declared(cls):
        """The operator's own properties (its OperatorProperties struct, minus rna_type)."""
        category, name = cls.bl_idname.split(".")
        rna = getattr(getattr(bpy.ops, category), name).get_rna_type().properties
        return {name: rna[name] for name in rna.keys() if name != "rna_type"}

    def _drawn(self, cls, values):
        operator = types.SimpleNamespace(layout=MockLayout(), **values)
        cls.draw(operator, bpy.context)
        for data, _ in operator.layout.props:
            self.assertIs(data, operator, f"{cls.bl_idname}: draws a property of something else")
        return {name for _, name in operator.layout.props}

    def test_every_property_is_drawn(self):
        for cls in self._operators():
            with self.subTest(operator=cls.bl_idname):
                self.assertIn("draw", cls.__dict__, f"{cls.bl_idname} has no redo panel draw()")
                declared = self._declared(cls)
                self.assertTrue(declared)
                defaults = {name: prop.default for name, prop in declared.items()}
                states = [defaults]
                for name, prop in declared.items():  # each option changed on its own: nothing may disappear
                    if prop.type == "BOOLEAN":
                        states.append({**defaults, name: not defaults[name]})
                    elif prop.type == "ENUM":
                        states.extend({**defaults, name: item.identifier} for item in prop.enum_items)
                for values in states:
                    self.assertEqual(self._drawn(cls, values), set(declared), values)


if __name__ == "__main__":
    unittest.main()
