# SPDX-License-Identifier: GPL-3.0-or-later
"""Blender tests of the genusmap add-on, run headless:

    BLENDER_USER_SCRIPTS=$(mktemp -d) BLENDER_USER_CONFIG=$(mktemp -d) \
    blender --background --factory-startup --python-exit-code 1 --python tests/blender/run_blender_tests.py -- \
        --zip build/genusmap-0.1.0.zip --samples blend_samples --summary OUT.json

(tests/blender/run.sh does exactly that.) If BLENDER_USER_SCRIPTS / BLENDER_USER_CONFIG are not set, this script
points them at fresh temporary folders itself before installing anything, and never saves preferences, so the
user's Blender configuration is not touched.

Installs the add-on from the zip, checks that it really registered, runs the unittest cases of every test_*.py module
beside it (support.py holds their shared helpers) and writes {"passed": N, "failed": M, "errors": [...]} to
--summary; exit code 1 on any failure.
"""

import argparse
import importlib
import json
import os
import shutil
import sys
import tempfile
import traceback
import unittest
import zipfile

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

from support import OPTIONS  # noqa: E402 (the test folder is put on the path first)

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
    names = sorted(name[:-3] for name in os.listdir(HERE) if name.startswith("test_") and name.endswith(".py"))
    for name in names:
        for test in iterate(loader.loadTestsFromModule(importlib.import_module(name))):
            if not patterns or any(pattern in test.id() for pattern in patterns):
                suite.addTest(test)
    return suite


def iterate(suite):
    """The single tests of a (nested) test suite."""
    for item in suite:
        if isinstance(item, unittest.TestSuite):
            yield from iterate(item)
        else:
            yield item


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
