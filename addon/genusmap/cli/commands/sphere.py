# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap sphere INPUT --out OUT.blend|DIR: map every genus-0 mesh onto a sphere, bijectively."""

import os

import numpy as np

from ... import jsonutil
from ...core import api
from ...core import report as reporting
from ...core import sphere_keys
from .. import inputs, outputs
from ..errors import CommandError

NAME = "sphere"
HELP = "map genus-0 meshes onto spheres: a .blend with a 'Sphere' shape key per mesh, or OBJ files"
DESCRIPTION = (
    "Map every mesh of INPUT (a mesh file .obj .off .ply .stl, or a .blend: every mesh object) onto a sphere with "
    "no folds (every triangle positively oriented, spherical areas summing to 4 pi: checked on every result). "
    "OUT.blend gets one object per mesh with the shape key 'Sphere' (centred on the mesh, radius its RMS distance "
    "from the centre); OUT as a folder gets, per mesh, NAME.obj (its polygons as read) and NAME-sphere.obj (the "
    "same polygons on the unit sphere), and report.json. Genus-0 meshes only; holes are closed for the map unless "
    "--refuse-holes. Nothing is written if any mesh fails; the exit code is then non-zero with a one-line reason."
)


def add_arguments(parser):
    parser.add_argument("path", metavar="INPUT", help="mesh file (.obj .off .ply .stl) or .blend file")
    parser.add_argument("--out", required=True, metavar="OUT",
                        help="OUT.blend (shape key 'Sphere' per mesh) or a folder (OBJ files and report.json)")
    parser.add_argument("--json", action="store_true", help="print a JSON report instead of a summary per mesh")
    parser.add_argument("--mode", choices=api.SPHERE_MODES, default="conformal",
                        help="conformal (keep angles, default) or area_balanced (trade angles for area)")
    parser.add_argument("--iterations", type=int, default=None, metavar="N",
                        help="refinement sweeps (default: 10 conformal, 300 area-balanced)")
    parser.add_argument("--refuse-holes", action="store_true",
                        help="refuse meshes with holes instead of closing them for the map")


def _options(args):
    return dict(mode=args.mode, holes="refuse" if args.refuse_holes else "fill", iterations=args.iterations)


def _sphere_mesh_file(path, options):
    """[(name, V, loop_vertices, polygon_sizes, result, shape_key_positions, stored_flips)] for a mesh file."""
    try:
        V, loop_vertices, sizes = api.read_polygons(path)
        _, F, tri_polygon = api.read_mesh(path, polygons=True)
        result = api.spherical_embedding(V, F, **options)
        result = reporting.polygon_findings(result, tri_polygon)
        name = os.path.splitext(os.path.basename(path))[0]
        if not result["bijective"]:
            raise RuntimeError("the sphere map is not a certified bijection: " + "; ".join(
                w["message"] for w in result["warnings"] if w["kind"] == "sphere_not_bijective"))
        positions, flips = sphere_keys.sphere_key_positions(V, result, name)
    except (ValueError, OSError, RuntimeError) as error:
        raise CommandError(inputs.prefixed(path, error)) from error
    usable = sizes >= 3
    if not usable.all():
        loop_vertices, sizes = loop_vertices[np.repeat(usable, sizes)], sizes[usable]
    return [(name, V, loop_vertices, sizes, result, positions, flips)]


def _sphere_blend_file(path, options):
    """(plans, parts) for every mesh object of a .blend; nothing written."""
    from ...blender import spheres

    objects = inputs.blend_mesh_objects(path, object_mode=True)
    plans, parts = [], []
    base = os.path.basename(path)
    for obj in objects:
        try:
            plan = spheres.read_sphere(obj, **options)
            spheres.compute_sphere(plan)
        except (ValueError, RuntimeError) as error:
            raise CommandError(inputs.prefixed(f"{base}:{obj.name}", error)) from error
        plans.append(plan)
        parts.append((obj.name, *inputs.mesh_polygons(obj.data), plan.result, plan.positions, plan.stored_flips))
    return plans, parts


def _unit_sphere_positions(V, result):
    """Per vertex of V its unit-sphere position (a vertex no face uses stays at the origin)."""
    P = np.zeros((len(V), 3))
    P[np.asarray(result["vertex_origin"])] = result["positions"]
    return P


def _write_folder(folder, parts, records):
    os.makedirs(folder, exist_ok=True)
    no_seams = np.zeros((0, 2), dtype=np.int64)
    for name, V, loops, sizes, result, _, _ in parts:
        stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in name)
        outputs.write_obj(os.path.join(folder, stem + ".obj"), [(name, V, loops, sizes, no_seams)])
        outputs.write_obj(os.path.join(folder, stem + "-sphere.obj"),
                          [(name + "-sphere", _unit_sphere_positions(V, result), loops, sizes, no_seams)])
    outputs.write_text(os.path.join(folder, "report.json"),
                       lambda stream: stream.write(jsonutil.dumps(records, indent=2) + "\n"))


def _new_blend_with_spheres(parts):
    """Replace Blender's main file by an empty scene holding one object per part, each with its Sphere key."""
    import bpy

    from ...blender import new_objects, spheres

    bpy.ops.wm.read_homefile(use_empty=True)
    for name, V, loops, sizes, _, positions, _ in parts:
        try:
            obj = new_objects.new_mesh_object(bpy.context.scene, name, V, loops, sizes)
            centre, _ = new_objects.local_frame(V, name)  # the mesh holds V - centre; so does its key
            new_objects.add_shape_key(obj, spheres.SHAPE_KEY, np.asarray(positions, dtype=np.float64) - centre)
        except ValueError as error:
            raise CommandError(str(error)) from error


def result_record(name, path, out, result, flips):
    result = jsonutil.to_jsonable(result)
    record = {"name": name, "path": os.path.abspath(path), "output": os.path.abspath(out),
              "stored_flips": flips}
    record.update((key, value) for key, value in result.items()
                  if key not in record and key not in ("positions", "faces", "vertex_origin", "vertex_component",
                                                       "face_origin"))
    return record


def run(args, out):
    outputs.check_outputs([args.out], [args.path])
    try:
        inputs.check_exists(args.path)
        kind = inputs.kind_of(args.path)
    except inputs.InputError as error:
        raise CommandError(str(error)) from error
    to_blend = os.path.splitext(args.out)[1].lower() == ".blend"
    if not to_blend and os.path.exists(args.out) and not os.path.isdir(args.out):
        raise CommandError(f"{args.out}: exists and is not a folder (give OUT.blend or a folder)")
    if args.iterations is not None and args.iterations < 0:
        raise CommandError(f"--iterations must be 0 or more, got {args.iterations}")
    options = _options(args)
    try:
        if kind == "blend":
            plans, parts = _sphere_blend_file(args.path, options)
            names = [f"{os.path.basename(args.path)}:{part[0]}" for part in parts]
        else:
            plans, parts = None, _sphere_mesh_file(args.path, options)
            names = [os.path.basename(args.path)]
    except inputs.InputError as error:
        raise CommandError(str(error)) from error

    records = [result_record(name, args.path, args.out, part[4], part[6]) for name, part in zip(names, parts)]
    if to_blend:
        if plans is not None:
            from ...blender import spheres

            spheres.write_all(plans)
        else:
            _new_blend_with_spheres(parts)
        outputs.save_blend(args.out)
    else:
        _write_folder(args.out, parts, records)

    if args.json:
        out.write(jsonutil.dumps(records[0] if len(records) == 1 else records, indent=2) + "\n")
    else:
        lines = []
        for name, part in zip(names, parts):
            lines.extend(reporting.console_lines(reporting.report_lines(
                sphere_keys.sphere_summary_line(part[4], name, part[6]), part[4], name)))
        lines.append(f"wrote {args.out}")
        out.write("\n".join(lines) + "\n")
    return 0
