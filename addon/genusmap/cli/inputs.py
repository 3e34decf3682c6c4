# SPDX-License-Identifier: GPL-3.0-or-later
"""Loading inputs for CLI commands: mesh files via the core reader, .blend files via Blender."""

import os

MESH_SUFFIXES = (".obj", ".off", ".ply", ".stl")
BLEND_SUFFIX = ".blend"
INPUT_SUFFIXES = MESH_SUFFIXES + (BLEND_SUFFIX,)


class InputError(Exception):
    """An input that cannot be used; the message is one line naming the file."""


def kind_of(path):
    suffix = os.path.splitext(path)[1].lower()
    if suffix in MESH_SUFFIXES:
        return "mesh"
    if suffix == BLEND_SUFFIX:
        return "blend"
    raise InputError(f"{path}: unsupported file type '{suffix or '(none)'}' (expected {' '.join(INPUT_SUFFIXES)})")


def check_exists(path):
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if os.path.isdir(path):
        raise InputError(f"{path}: is a directory (use 'genusmap batch DIR' for folders)")


def input_and_output(path, out, output_suffixes=(".blend", ".obj")):
    """The kind of the input ("mesh" or "blend") of a command that writes ``out``; InputError if the input is missing
    or unreadable, or ``out`` has an unsupported type."""
    check_exists(path)
    kind = kind_of(path)
    suffix = os.path.splitext(out)[1].lower()
    if suffix not in output_suffixes:
        raise InputError(f"{out}: unsupported output type '{suffix or '(none)'}' (expected "
                         f"{' or '.join(output_suffixes)})")
    return kind


def analyze_mesh_file(path, weld=False):
    """[(name, report)] for a mesh file (one entry)."""
    from ..core import api

    try:
        vertices, triangles, tri_polygon = api.read_mesh(path, polygons=True)
        report = api.analyze(vertices, triangles, weld=weld, tri_polygon=tri_polygon)
    except (ValueError, OSError, RuntimeError) as error:
        raise InputError(prefixed(path, error)) from error
    report = dict(report)
    report["weld"] = bool(weld)
    return [(os.path.basename(path), report)]


def open_blend(path):
    """Load ``path`` as Blender's main file (headless); raise InputError if Blender cannot read it."""
    import bpy

    try:
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(path), load_ui=False)
    except RuntimeError as error:
        raise InputError(f"{path}: Blender cannot open it: {one_line(error)}") from error


def analyze_blend_file(path, weld=False, use_modifiers=False):
    """[(\"file.blend:Object\", report)] for every mesh object of a .blend file (sorted by object name)."""
    import bpy

    from ..blender import analysis

    open_blend(path)
    depsgraph = bpy.context.evaluated_depsgraph_get() if use_modifiers else None
    results = []
    base = os.path.basename(path)
    objects = sorted((obj for obj in bpy.data.objects if obj.type == "MESH"), key=lambda obj: obj.name)
    if not objects:
        raise InputError(f"{path}: no mesh objects in this .blend file")
    for obj in objects:
        name = f"{base}:{obj.name}"
        try:
            report = analysis.analyze_object(obj, depsgraph=depsgraph, use_modifiers=use_modifiers, weld=weld)
        except (ValueError, RuntimeError) as error:
            raise InputError(prefixed(name, error)) from error
        results.append((name, report))
    return results


def blend_mesh_objects(path, object_mode=False):
    """Open the .blend ``path`` (``open_blend``) and return its mesh objects, sorted by name, one per mesh datablock
    (instances share their mesh). ``object_mode``: leave edit mode first if the file was saved in it. InputError if
    the file has no mesh object."""
    import bpy

    open_blend(path)
    if object_mode and bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    objects, seen = [], set()
    for obj in sorted((obj for obj in bpy.data.objects if obj.type == "MESH"), key=lambda obj: obj.name):
        if obj.data.name_full not in seen:
            seen.add(obj.data.name_full)
            objects.append(obj)
    if not objects:
        raise InputError(f"{path}: no mesh objects in this .blend file")
    return objects


def mesh_polygons(mesh):
    """``(V, loop_vertices, polygon_sizes)`` of a Blender mesh datablock: float64 (n, 3) object-space positions,
    int32 loop vertex indices and int32 polygon sizes (what the OBJ writer and new objects take)."""
    import numpy as np

    n = len(mesh.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    loop_vertices = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", loop_vertices)
    sizes = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sizes)
    return co.reshape(n, 3).astype(np.float64), loop_vertices, sizes


def analyze_path(path, weld=False, use_modifiers=False):
    """[(name, report)] for one input path (mesh file or .blend)."""
    check_exists(path)
    if kind_of(path) == "blend":
        return analyze_blend_file(path, weld=weld, use_modifiers=use_modifiers)
    return analyze_mesh_file(path, weld=weld)


def prefixed(where, error):
    """One line "<where>: <message>", without repeating <where> if the message already starts with it."""
    message = one_line(error)
    for prefix in (where, os.path.basename(where), f"'{where}'"):
        if message.startswith(prefix + ":") or message.startswith(prefix + " "):
            return message
    return f"{where}: {message}"


def one_line(error):
    """The error's message on one line (its type's name if it has none)."""
    text = str(error).strip() or type(error).__name__
    return " ".join(text.split())
