# SPDX-License-Identifier: GPL-3.0-or-later
"""bin/genusmap: argument parsing, output stream and the command table.

Runs inside ``blender --background``. The launcher sends Blender's own output to stderr and passes the real
stdout as file descriptor ``$GENUSMAP_OUT_FD``; everything this module prints goes there, so
``bin/genusmap analyze x.off --json | python3 -m json.tool`` sees clean JSON.
"""

import argparse
import os
import sys

from .commands import COMMANDS
from .errors import CommandError


def _open_output():
    fd = os.environ.get("GENUSMAP_OUT_FD")
    if fd:
        try:
            return os.fdopen(int(fd), "w", buffering=1, closefd=False)
        except (OSError, ValueError):
            pass
    return sys.stdout


def build_parser():
    parser = argparse.ArgumentParser(
        prog="genusmap",
        description="genusmap command line: runs headless Blender with the genusmap add-on. "
        "Mesh files: .obj .off .ply .stl; .blend files: every mesh object.",
        epilog="Run 'genusmap <command> --help' for the options of a command.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="<command>", required=True)
    for command in COMMANDS:
        sub = subparsers.add_parser(command.NAME, help=command.HELP, description=command.DESCRIPTION)
        command.add_arguments(sub)
        sub.set_defaults(run=command.run)
    return parser


def check_native():
    """Raise CommandError with a one-line reason when the native module is not usable."""
    import genusmap

    missing = os.environ.get("GENUSMAP_MISSING_BUILD")
    if missing:
        raise CommandError(
            f"no build found at {missing}: build first: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "
            "-DPython3_EXECUTABLE=/usr/bin/python3 && cmake --build build -j2 (or run bin/quickstart), "
            "or set GENUSMAP_BUILD"
        )
    if not genusmap.native_available():
        reason = (genusmap.native_error() or "unknown reason").strip().splitlines()[0]
        raise CommandError(f"native module not loaded ({reason}); rebuild: cmake --build build (or bin/quickstart)")


def main(argv):
    out = _open_output()
    sys.stdout = out  # argparse help and any print() go to the real stdout
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        out.flush()
        return exit_.code if isinstance(exit_.code, int) else 2
    try:
        check_native()
        code = args.run(args, out)
    except CommandError as error:
        sys.stderr.write(f"genusmap: {args.command}: {error}\n")
        code = 1
    out.flush()
    return code
