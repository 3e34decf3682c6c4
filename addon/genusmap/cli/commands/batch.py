# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap batch DIR: analyze every mesh file and .blend in a folder, one JSON line per mesh."""

import os
import sys

from ... import jsonutil
from .. import inputs
from ..errors import CommandError
from .analyze import result_record

NAME = "batch"
HELP = "analyze every mesh file / .blend in a folder: one JSON line per mesh, errors do not stop the batch"
DESCRIPTION = (
    "Analyze every .obj .off .ply .stl and .blend file directly in DIR (sorted by name). Prints a progress line per "
    "file on stderr and one JSON line per mesh on stdout (one per mesh object for .blend files). A file that "
    "cannot be analyzed gives a JSON line with an \"error\" key and the batch goes on; the exit code is non-zero "
    "if any file failed."
)


def add_arguments(parser):
    parser.add_argument("directory", metavar="DIR", help="folder with mesh files and/or .blend files")
    parser.add_argument("--json", action="store_true",
                        help="accepted for symmetry with 'analyze': batch output is always JSON lines")
    parser.add_argument(
        "--weld", action="store_true", help="merge coincident vertices before the analysis (files are unchanged)"
    )
    parser.add_argument(
        "--modifiers", action="store_true", help=".blend objects: analyze with the modifier stack applied"
    )


def list_inputs(directory):
    if not os.path.isdir(directory):
        raise CommandError(f"{directory}: not a directory")
    names = sorted(
        name for name in os.listdir(directory)
        if name.lower().endswith(inputs.INPUT_SUFFIXES) and os.path.isfile(os.path.join(directory, name))
    )
    if not names:
        raise CommandError(f"{directory}: no mesh files ({' '.join(inputs.INPUT_SUFFIXES)}) in this folder")
    return [os.path.join(directory, name) for name in names]


def run(args, out):
    paths = list_inputs(args.directory)
    failed = []
    for number, path in enumerate(paths, start=1):
        sys.stderr.write(f"[{number}/{len(paths)}] {os.path.basename(path)} ...\n")
        sys.stderr.flush()
        try:
            results = inputs.analyze_path(path, weld=args.weld, use_modifiers=args.modifiers)
        except inputs.InputError as error:
            failed.append(path)
            record = {"name": os.path.basename(path), "path": os.path.abspath(path), "error": str(error)}
            out.write(jsonutil.dumps(record) + "\n")
            continue
        for name, report in results:
            out.write(jsonutil.dumps(result_record(name, path, report)) + "\n")
        out.flush()
    if failed:
        sys.stderr.write(
            f"genusmap: batch: {len(failed)} of {len(paths)} files failed: "
            + ", ".join(os.path.basename(path) for path in failed) + "\n"
        )
        return 1
    return 0
