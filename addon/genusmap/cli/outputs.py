# SPDX-License-Identifier: GPL-3.0-or-later
"""Writing the command line's output files safely: never over an input, and atomically.

A text output is written to a temporary file in the target's own folder, flushed and fsynced, then renamed onto the
target with ``os.replace`` (atomic on POSIX), so a failure at any point (disk full, file-size limit, an exception
while formatting) leaves the previous file exactly as it was and removes the temporary file. .blend outputs are
written by Blender, which does the same (it writes ``OUT@`` and renames it; on a write error it removes ``OUT@``).
"""

import contextlib
import os
import sys
import tempfile

from .errors import CommandError, UsageError


def same_file(first, second):
    """True when the two paths name one file: the same path spelt differently, a symlink to it or a hard link."""
    try:
        return os.path.samefile(first, second)
    except OSError:  # one of them does not exist (yet): only the same resolved path can become the same file
        return os.path.realpath(first) == os.path.realpath(second)


def check_outputs(outputs, inputs):
    """UsageError (exit 2) when an output is the same file as an input, or a folder."""
    for out in outputs:
        if os.path.isdir(out):
            raise UsageError(f"{out}: is a directory (give a file name for the output)")
        for path in inputs:
            if same_file(out, path):
                raise UsageError(f"refusing to write {out}: it is the input {path} (the input is never "
                                 "overwritten; choose another output file)")


def _new_file_mode(target):
    """Permissions of the written file: those of the file it replaces, else what open() would give a new file."""
    try:
        return os.stat(target).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


@contextlib.contextmanager
def atomic_text(path):
    """``with atomic_text(path) as stream: stream.write(...)`` replaces ``path`` only once everything was written.

    Writes through a symlink (the file it points to is replaced). Raises OSError (the temporary file removed, the
    old file untouched) if anything fails."""
    target = os.path.realpath(path)
    folder = os.path.dirname(target)
    handle, temporary = tempfile.mkstemp(prefix=f".{os.path.basename(target)}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="\n") as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, _new_file_mode(target))
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    # The rename itself is durable once the folder is synced (best effort: some file systems refuse it).
    with contextlib.suppress(OSError):
        directory = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(directory)
        finally:
            os.close(directory)


def write_text(path, write):
    """Call ``write(stream)`` inside ``atomic_text(path)``; CommandError with a one-line reason on failure."""
    try:
        with atomic_text(path) as stream:
            write(stream)
    except OSError as error:
        raise CommandError(f"{path}: cannot write it: {error.strerror or error} (nothing was changed)") from error


def save_blend(out):
    """Save Blender's main file as ``out`` (Blender writes ``OUT@`` and renames it); CommandError with a one-line
    reason if Blender cannot. Blender's "Info: Saved" goes to stderr, not to the report on stdout."""
    import bpy

    from .inputs import one_line

    try:
        with contextlib.redirect_stdout(sys.stderr):  # Blender prints the operator's "Info: Saved" to sys.stdout
            bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(out), check_existing=False)
    except RuntimeError as error:
        raise CommandError(f"{out}: Blender cannot write it: {one_line(error)}") from error


def write_obj(out, parts):
    """Write ``parts`` (``seams.write_obj``'s parts: name, positions, polygons, seam pairs, optional UVs) to the
    OBJ file ``out`` atomically (``write_text``)."""
    from .. import seams

    write_text(out, lambda stream: seams.write_obj(stream, parts))
