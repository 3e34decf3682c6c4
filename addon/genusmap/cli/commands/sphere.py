# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap sphere INPUT --out OUT.blend|DIR: map every mesh onto spheres, bijectively: a genus-0 mesh onto one, a
genus-n mesh as a positive mesh and n negative meshes (its handles removed) onto n + 1."""

import os
from dataclasses import dataclass

import numpy as np

from ... import jsonutil
from ...core import api
from ...core import report as reporting
from ...core import sphere_keys, sphere_pieces
from .. import inputs, outputs
from ..errors import CommandError

NAME = "sphere"
HELP = "map meshes onto spheres (genus n: n + 1 pieces): a .blend with 'Sphere' shape keys, or OBJ files"
DESCRIPTION = (
    "Map every mesh of INPUT (a mesh file .obj .off .ply .stl, or a .blend: every mesh object) onto a sphere with "
    "no folds (every triangle positively oriented, spherical areas summing to 4 pi: checked on every result). "
    "OUT.blend gets one object per mesh with the shape key 'Sphere' (centred on the mesh, radius its RMS distance "
    "from the centre); OUT as a folder gets, per mesh, NAME.obj (its polygons as read) and NAME-sphere.obj (the "
    "same polygons on the unit sphere), and report.json. A closed genus-n mesh has its handles removed first: a "
    "genus-0 positive mesh and one genus-0 negative mesh per handle, each mapped onto its own sphere; OUT.blend then "
    "gets the mesh, a collection 'NAME spheres' with the pieces (each with its 'Sphere' key) and Boolean modifiers "
    "on the positive that make the mesh again, and a folder gets NAME-positive.obj, NAME-negative-I.obj and their "
    "-sphere.obj versions. Holes are closed for the map unless --refuse-holes. Nothing is written "
    "if any mesh fails; the exit code is then non-zero with a one-line reason."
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


@dataclass
class Entry:
    """One mapped mesh: its polygons as read and either one sphere map or its genus-n pieces."""
    name: str
    V: np.ndarray
    loops: np.ndarray
    sizes: np.ndarray
    result: dict
    positions: np.ndarray = None  # genus 0: the Sphere shape key positions (float32)
    flips: int = 0
    pieces: list = None  # genus n: sphere_pieces.Piece list, the positive first


def _sphere_mesh_file(path, options):
    """[Entry] for a mesh file."""
    try:
        V, loop_vertices, sizes = api.read_polygons(path)
        _, F, tri_polygon = api.read_mesh(path, polygons=True)
        name = os.path.splitext(os.path.basename(path))[0]
        usable = sizes >= 3
        if not usable.all():
            loop_vertices, sizes = loop_vertices[np.repeat(usable, sizes)], sizes[usable]
        if sphere_pieces.genus(V, F) > 0:
            result, pieces = sphere_pieces.genus_n_pieces(V, F, name, **options)
            return [Entry(name, V, loop_vertices, sizes, result, flips=sum(p.stored_flips for p in pieces),
                          pieces=pieces)]
        result = api.spherical_embedding(V, F, **options)
        result = reporting.polygon_findings(result, tri_polygon)
        if not result["bijective"]:
            raise RuntimeError("the sphere map is not a certified bijection: " + "; ".join(
                w["message"] for w in result["warnings"] if w["kind"] == "sphere_not_bijective"))
        positions, flips = sphere_keys.sphere_key_positions(V, result, name)
    except (ValueError, OSError, RuntimeError) as error:
        raise CommandError(inputs.prefixed(path, error)) from error
    return [Entry(name, V, loop_vertices, sizes, result, positions, flips)]


def _sphere_blend_file(path, options):
    """(plans, [Entry]) for every mesh object of a .blend; nothing written."""
    from ...blender import spheres

    objects = inputs.blend_mesh_objects(path, object_mode=True)
    plans, entries = [], []
    base = os.path.basename(path)
    for obj in objects:
        try:
            plan = spheres.read_sphere(obj, **options)
            spheres.compute_sphere(plan)
        except (ValueError, RuntimeError) as error:
            raise CommandError(inputs.prefixed(f"{base}:{obj.name}", error)) from error
        plans.append(plan)
        entries.append(Entry(obj.name, *inputs.mesh_polygons(obj.data), plan.result, plan.positions,
                             plan.stored_flips, plan.pieces))
    return plans, entries


def _unit_sphere_positions(V, result):
    """Per vertex of V its unit-sphere position (a vertex no face uses stays at the origin)."""
    P = np.zeros((len(V), 3))
    P[np.asarray(result["vertex_origin"])] = result["positions"]
    return P


def _stem(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _write_folder(folder, entries, records):
    os.makedirs(folder, exist_ok=True)
    no_seams = np.zeros((0, 2), dtype=np.int64)

    def write_pair(stem, V, loops, sizes, sphere):
        outputs.write_obj(os.path.join(folder, stem + ".obj"), [(stem, V, loops, sizes, no_seams)])
        outputs.write_obj(os.path.join(folder, stem + "-sphere.obj"),
                          [(stem + "-sphere", _unit_sphere_positions(V, sphere), loops, sizes, no_seams)])

    for entry in entries:
        if entry.pieces is None:
            write_pair(_stem(entry.name), entry.V, entry.loops, entry.sizes, entry.result)
            continue
        for index, piece in enumerate(entry.pieces):
            stem = _stem(entry.name) + ("-positive" if index == 0 else f"-negative-{index}")
            write_pair(stem, piece.vertices, piece.faces.reshape(-1), np.full(len(piece.faces), 3), piece.sphere)
    outputs.write_text(os.path.join(folder, "report.json"),
                       lambda stream: stream.write(jsonutil.dumps(records, indent=2) + "\n"))


def _new_blend_with_spheres(entries):
    """Replace Blender's main file by an empty scene holding one object per mesh: with its Sphere key (genus 0), or
    with the collection of its pieces (genus n)."""
    import bpy

    from ...blender import new_objects, spheres

    bpy.ops.wm.read_homefile(use_empty=True)
    for entry in entries:
        try:
            obj = new_objects.new_mesh_object(bpy.context.scene, entry.name, entry.V, entry.loops, entry.sizes)
            centre, _ = new_objects.local_frame(entry.V, entry.name)  # the mesh holds V - centre; so do the keys
            if entry.pieces is None:
                keyed = np.asarray(entry.positions, dtype=np.float64) - centre
                new_objects.add_shape_key(obj, spheres.SHAPE_KEY, keyed)
                continue
            local = [sphere_pieces.Piece(p.role, p.vertices - centre, p.faces,
                                         (np.asarray(p.key, dtype=np.float64) - centre).astype(np.float32),
                                         p.stored_flips, p.sphere) for p in entry.pieces]
            plan = spheres.SpherePlan(obj=obj, name=entry.name, arrays=None, options={}, counts=None,
                                      result=entry.result, pieces=local)
            spheres.write_pieces(plan, bpy.context.scene)
        except ValueError as error:
            raise CommandError(str(error)) from error


def pieces_record(name, path, out, entry):
    """The JSON record of a genus-n mesh: the removal's report and each piece's sphere certificate and metrics."""
    removal = entry.result["removal"]
    handles = [{k: v for k, v in h.items() if k != "loop"} for h in removal["handles"]]
    pieces = [{"role": p.role, "vertices": len(p.vertices), "faces": len(p.faces),
               "bijective": p.sphere["bijective"], "metrics": p.sphere["metrics"], "stored_flips": p.stored_flips}
              for p in entry.pieces]
    return jsonutil.to_jsonable({
        "name": name, "path": os.path.abspath(path), "output": os.path.abspath(out), "genus": removal["genus"],
        "bijective": entry.result["bijective"], "stored_flips": entry.flips, "kinds": removal["kinds"],
        "boolean_order": removal["boolean_order"], "reconstruction": removal["reconstruction"], "handles": handles,
        "pieces": pieces,
        "repairs": removal["repairs"], "warnings": removal["warnings"], "timings": removal["timings"]})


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
            plans, entries = _sphere_blend_file(args.path, options)
            names = [f"{os.path.basename(args.path)}:{entry.name}" for entry in entries]
        else:
            plans, entries = None, _sphere_mesh_file(args.path, options)
            names = [os.path.basename(args.path)]
    except inputs.InputError as error:
        raise CommandError(str(error)) from error

    records = [result_record(name, args.path, args.out, e.result, e.flips) if e.pieces is None
               else pieces_record(name, args.path, args.out, e) for name, e in zip(names, entries)]
    if to_blend:
        if plans is not None:
            from ...blender import spheres

            spheres.write_all(plans)
        else:
            _new_blend_with_spheres(entries)
        outputs.save_blend(args.out)
    else:
        _write_folder(args.out, entries, records)

    if args.json:
        out.write(jsonutil.dumps(records[0] if len(records) == 1 else records, indent=2) + "\n")
    else:
        lines = []
        for name, entry in zip(names, entries):
            if entry.pieces is None:
                summary, findings = sphere_keys.sphere_summary_line(entry.result, name, entry.flips), entry.result
            else:
                summary = sphere_pieces.pieces_summary_line(entry.result, entry.pieces, name)
                findings = entry.result["removal"]
            lines.extend(reporting.console_lines(reporting.report_lines(summary, findings, name)))
        lines.append(f"wrote {args.out}")
        out.write("\n".join(lines) + "\n")
    return 0
