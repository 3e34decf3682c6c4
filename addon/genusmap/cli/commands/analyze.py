# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap analyze PATH...: topology report of mesh files and of every mesh object of .blend files."""

import os

from ... import jsonutil
from .. import inputs
from ..errors import CommandError

NAME = "analyze"
HELP = "genus, boundary loops, components and orientability of mesh files / .blend objects"
DESCRIPTION = (
    "Analyze the topology of mesh files (.obj .off .ply .stl) and of every mesh object in .blend files. "
    "Prints a table per mesh, or with --json one JSON object (one input mesh) or a JSON list (several). "
    "Stops with a non-zero exit code and a one-line reason at the first input that cannot be analyzed."
)


def add_arguments(parser):
    parser.add_argument("paths", nargs="+", metavar="PATH", help="mesh file (.obj .off .ply .stl) or .blend file")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument(
        "--weld", action="store_true", help="merge coincident vertices before the analysis (files are unchanged)"
    )
    parser.add_argument(
        "--modifiers", action="store_true", help=".blend objects: analyze with the modifier stack applied"
    )


def result_record(name, path, report):
    """The JSON record of one analyzed mesh: name and path first, then the report keys."""
    record = {"name": name, "path": os.path.abspath(path)}
    record.update((key, value) for key, value in jsonutil.to_jsonable(report).items() if key not in record)
    return record


def run(args, out):
    from ...core import api

    results = []
    for path in args.paths:
        try:
            for name, report in inputs.analyze_path(path, weld=args.weld, use_modifiers=args.modifiers):
                results.append((name, path, report))
        except inputs.InputError as error:
            raise CommandError(str(error)) from error
    if args.json:
        records = [result_record(name, path, report) for name, path, report in results]
        out.write(jsonutil.dumps(records[0] if len(records) == 1 else records, indent=2) + "\n")
    else:
        out.write("\n\n".join(api.format_report(report, name=name) for name, _, report in results) + "\n")
    return 0
