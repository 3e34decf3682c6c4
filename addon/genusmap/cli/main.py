# SPDX-License-Identifier: GPL-3.0-or-later
"""bin/genusmap: argument parsing, output stream and the command table.

Runs inside ``blender --background``. The launcher sends Blender's own output (its file descriptor 1) to stderr
and passes the real stdout as file descriptor ``$GENUSMAP_OUT_FD``. Only the command's report (and ``--help``) is
written there, through the stream ``run(args, out)`` gets; ``sys.stdout`` stays Blender's fd 1, because Blender
prints operator reports ("Error: File format is not supported ...", "Info: Saved ...") through Python's
``sys.stdout``, and those belong on stderr. So ``bin/genusmap analyze x.off --json | python3 -m json.tool`` sees
clean JSON, failures included: with ``--json`` a failure prints ``{"command": ..., "error": ..., "exit_code": ...}``
there, and its one-line reason ``genusmap: <command>: <reason>`` on stderr.
"""

import argparse
import contextlib
import os
import signal
import sys
import traceback

from .. import jsonutil
from .commands import COMMANDS
from .errors import CommandError, UsageError


def _open_output():
    fd = os.environ.get("GENUSMAP_OUT_FD")
    if fd:
        try:
            return os.fdopen(int(fd), "w", buffering=1, closefd=False)
        except (OSError, ValueError):
            pass
    return sys.stdout


class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line, ``--iterations: must be ...`` (UsageError, exit code 2), instead of
    the usage text and "error: argument --iterations: ..." on two lines."""

    def error(self, message):
        if message.startswith("argument "):
            message = message[len("argument "):]
        command = self.prog.split(" ", 1)[1] if " " in self.prog else None
        hint = f"genusmap {command} --help" if command else "genusmap --help"
        raise UsageError(f"{message} (see {hint})", command=command)


def build_parser():
    parser = _Parser(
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


def _fail(out, wants_json, command, message, code):
    """Report a failure: one line on stderr and, with --json, a JSON document on stdout (nothing else is there)."""
    sys.stderr.write(f"genusmap: {command}: {message}\n" if command else f"genusmap: {message}\n")
    sys.stderr.flush()
    if wants_json:
        out.write(jsonutil.dumps({"command": command, "error": message, "exit_code": code}) + "\n")
    return code


def main(argv):
    out = _open_output()
    # A write beyond the file-size limit (ulimit -f) must fail with an OSError (EFBIG), which the output writer turns
    # into a clean failure with its temporary file removed, rather than kill Blender with SIGXFSZ half-way. Python
    # ignores SIGXFSZ when it installs its signal handlers; made explicit here, since Blender embeds Python.
    if hasattr(signal, "SIGXFSZ"):
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    wants_json = "--json" in argv
    if not {"-h", "--help"} & set(argv):
        # Before the parser: its choices (methods, modes, ...) are the native library's names, so without the module
        # an explicit --method would otherwise be refused as an invalid choice instead of saying why.
        try:
            check_native()
        except CommandError as error:
            command = next((a for a in argv if not a.startswith("-")), None)
            code = _fail(out, wants_json, command, str(error), error.exit_code)
            out.flush()
            return code
    parser = build_parser()
    try:
        with contextlib.redirect_stdout(out):  # --help goes to the real stdout
            args = parser.parse_args(argv)
    except SystemExit as exit_:
        out.flush()
        return exit_.code if isinstance(exit_.code, int) else 2
    except UsageError as error:
        code = _fail(out, wants_json, error.command, str(error), error.exit_code)
        out.flush()
        return code
    wants_json = bool(getattr(args, "json", False))
    try:
        code = args.run(args, out)
    except CommandError as error:
        code = _fail(out, wants_json, args.command, str(error), error.exit_code)
    except Exception as error:  # noqa: BLE001 (a bug: still one line, and JSON on stdout; traceback on request)
        if os.environ.get("GENUSMAP_TRACEBACK"):
            traceback.print_exc()
        text = " ".join(str(error).split())
        text = text if len(text) <= 300 else text[:300] + " ..."
        code = _fail(out, wants_json, args.command, f"internal error: {type(error).__name__}: {text} (set "
                     "GENUSMAP_TRACEBACK=1 for the traceback)", 1)
    out.flush()
    return code
