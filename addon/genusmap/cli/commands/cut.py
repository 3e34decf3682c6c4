# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap cut INPUT --out OUT: mark the seams that cut the handles (by default: open every component into a disk)."""

import os

import numpy as np

from ... import jsonutil, seams
from ...core import api
from ...core import report as reporting
from .. import inputs, outputs
from ..errors import CommandError

NAME = "cut"
HELP = "cut the handles of a mesh file / .blend objects: write a .blend with seams marked, or an OBJ"
DESCRIPTION = (
    "Find loops that cut the handles of every component of INPUT (a mesh file .obj .off .ply .stl, or a .blend: "
    "every mesh object) and, unless --handles-only, join them with the boundaries into a cut graph that opens each "
    "component into one disk. Seams lie on polygon edges of the input. OUT.blend gets one object per mesh with the "
    "seams marked (edge use_seam); OUT.obj gets the positions (object space), the polygons and one 'l a b' line "
    "element per seam edge (an 'o' group per mesh). Nothing is written if any mesh fails; the exit code is then "
    "non-zero with a one-line reason."
)

OUTPUT_SUFFIXES = (".blend", ".obj")


def add_arguments(parser):
    parser.add_argument("path", metavar="INPUT", help="mesh file (.obj .off .ply .stl) or .blend file")
    parser.add_argument("--out", required=True, metavar="OUT",
                        help="output file: OUT.blend (seams marked on the edges) or OUT.obj (seams as 'l' lines)")
    parser.add_argument("--json", action="store_true", help="print a JSON report instead of a summary per mesh")
    parser.add_argument("--handles-only", action="store_true",
                        help="cut only one loop per handle instead of the full cut graph to a disk")
    parser.add_argument("--mode", choices=api.CUT_MODES, default="lee",
                        help="how handle loops are found: Lee et al. (default) or Para-Graph")
    parser.add_argument("--join", choices=api.JOIN_METHODS, default="geodesic",
                        help="how boundaries are linked into one: shortest paths on the surface (default) or "
                             "Para-Graph's straight cuts in the parameter domain")
    parser.add_argument("--no-smoothing", action="store_true", help="do not straighten the loops by min-cut")
    parser.add_argument("--prefer-tunnels", action="store_true",
                        help="for each handle, try the loops around the hole through the solid first")
    parser.add_argument("--weld", action="store_true",
                        help="merge coincident vertices inside the computation (the output keeps the input's vertices)")
    parser.add_argument("--keep-seams", action="store_true",
                        help=".blend input: keep the existing seams (default: replace them)")


def _options(args):
    return dict(mode=args.mode, join=args.join, handles_only=args.handles_only, smoothing=not args.no_smoothing,
                weld=args.weld, prefer_tunnels=args.prefer_tunnels)


def _cut_mesh_file(path, options):
    """[(name, V, loop_vertices, polygon_sizes, result)] for a mesh file (one entry)."""
    try:
        V, loop_vertices, sizes = api.read_polygons(path)
        _, F, tri_polygon = api.read_mesh(path, polygons=True)
        result = api.cut_handles(V, F, tri_polygon=tri_polygon, **options)
        seams.require_every_component_cut(result)
    except (ValueError, OSError, RuntimeError) as error:
        raise CommandError(inputs.prefixed(path, error)) from error
    # Polygons with fewer than three vertices make no face (read_mesh skipped them too).
    usable = sizes >= 3
    if not usable.all():
        loop_vertices, sizes = loop_vertices[np.repeat(usable, sizes)], sizes[usable]
    name = os.path.splitext(os.path.basename(path))[0]
    return [(name, V, loop_vertices, sizes, result)]


def _cut_blend_file(path, options, keep_seams):
    """(plans, parts) for every mesh object of a .blend (sorted by name, one per mesh datablock); nothing written."""
    from ...blender import cutting

    objects = inputs.blend_mesh_objects(path)
    plans, parts = [], []
    base = os.path.basename(path)
    for obj in objects:
        try:
            plan = cutting.plan_cut(obj, clear_seams=not keep_seams, **options)
        except (ValueError, RuntimeError) as error:
            raise CommandError(inputs.prefixed(f"{base}:{obj.name}", error)) from error
        plans.append(plan)
        parts.append((obj.name, *inputs.mesh_polygons(obj.data), plan.result))
    return plans, parts


def _new_blend_with_meshes(parts):
    """Replace Blender's main file by an empty scene holding one object per part, seams marked."""
    import bpy

    from ...blender import new_objects

    bpy.ops.wm.read_homefile(use_empty=True)
    for name, V, loop_vertices, sizes, result in parts:
        try:
            new_objects.new_mesh_object(bpy.context.scene, name, V, loop_vertices, sizes, seam_pairs=result["seams"])
        except ValueError as error:
            raise CommandError(str(error)) from error


def _write_obj(out, parts):
    outputs.write_obj(out, [(name, V, loops, sizes, result["seams"]) for name, V, loops, sizes, result in parts])


def result_record(name, path, out, result):
    """The JSON record of one cut mesh (seams as a count: the edges themselves are in the output file)."""
    result = jsonutil.to_jsonable(result)
    loops = [dict(kind=loop.get("kind"), length=loop.get("length"), component=loop.get("component"),
                  vertices=len(loop.get("vertices", []))) for loop in result.get("loops", [])]
    record = {"name": name, "path": os.path.abspath(path), "output": os.path.abspath(out),
              "genus": seams.cut_genus(result), "seam_edges": len(result.get("seams", [])),
              "seam_length": result.get("seam_length"), "loops": loops}
    record.update((key, value) for key, value in result.items() if key not in record and key != "seams")
    return record


def run(args, out):
    outputs.check_outputs([args.out], [args.path])  # first: whatever else is wrong, the input is never written
    try:
        kind = inputs.input_and_output(args.path, args.out, OUTPUT_SUFFIXES)
    except inputs.InputError as error:
        raise CommandError(str(error)) from error
    suffix = os.path.splitext(args.out)[1].lower()
    options = _options(args)
    try:
        if kind == "blend":
            plans, parts = _cut_blend_file(args.path, options, args.keep_seams)
            names = [f"{os.path.basename(args.path)}:{part[0]}" for part in parts]
        else:
            plans, parts = None, _cut_mesh_file(args.path, options)
            names = [os.path.basename(args.path)]
    except inputs.InputError as error:
        raise CommandError(str(error)) from error

    # Everything is computed; now write.
    if suffix == ".obj":
        _write_obj(args.out, parts)
    else:
        if plans is not None:
            from ...blender import cutting

            cutting.write_all(plans)
        else:
            _new_blend_with_meshes(parts)
        outputs.save_blend(args.out)

    results = [(name, part[-1]) for name, part in zip(names, parts)]
    if args.json:
        records = [result_record(name, args.path, args.out, result) for name, result in results]
        out.write(jsonutil.dumps(records[0] if len(records) == 1 else records, indent=2) + "\n")
    else:
        lines = []
        for name, result in results:
            lines.extend(reporting.console_lines(seams.cut_report_lines(result, name, handles_only=args.handles_only)))
        lines.append(f"wrote {args.out}")
        out.write("\n".join(lines) + "\n")
    return 0
