# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap unwrap INPUT --out OUT: UVs for meshes of any genus (charts cut into disks, mapped, packed)."""

import os
from collections import namedtuple

import numpy as np

from ... import jsonutil, uvmaps
from ...core import report as reporting
from .. import inputs, options, outputs
from ..errors import CommandError

NAME = "unwrap"
HELP = "UV-unwrap a mesh file / .blend objects of any genus: write an OBJ with UVs or a .blend with a UV map"
DESCRIPTION = (
    "Unwrap INPUT (a mesh file .obj .off .ply .stl, or a .blend: every mesh object): cut every component into "
    "disk-shaped charts (automatically, or along the existing seams with --use-seams), map each chart to the plane "
    "and pack the charts into the unit square. OUT.obj gets the positions, one 'vt' per polygon corner, polygons "
    "as 'f v/vt ...' and one 'l a b' line element per seam edge; OUT.blend gets one object per mesh with a UV map "
    "and the seams marked. Mesh files written as OBJ are packed by genusmap's packer, everything else by "
    "Blender's Pack Islands. Nothing is written if any mesh fails; the exit code is then non-zero with a "
    "one-line reason."
)

OUTPUT_SUFFIXES = (".blend", ".obj")
# arrays: their content is in the output file
BULKY_KEYS = ("uv", "chart", "seams", "added_seams", "repair_seams", "cone_seams")

# One unwrapped mesh file: its polygons (``loops``/``sizes``, those with fewer than three corners left out), their
# per-loop UVs, the result, and the triangles it was computed on with each one's polygon (``polygon``: in ``sizes``'
# numbering; ``file_polygon``: the file's, for messages).
MeshPart = namedtuple("MeshPart", "name V loops sizes loop_uv result F polygon file_polygon")


def add_arguments(parser):
    from ...core import api

    parser.add_argument("path", metavar="INPUT", help="mesh file (.obj .off .ply .stl) or .blend file")
    parser.add_argument("--out", required=True, metavar="OUT",
                        help="output file: OUT.obj ('vt' per corner, 'f v/vt', seams as 'l' lines) or OUT.blend "
                             "(UV map and seams)")
    parser.add_argument("--json", action="store_true",
                        help="print a JSON report (metrics, charts, timings) instead of a summary per mesh")
    parser.add_argument("--method", choices=api.UNWRAP_METHODS, default="auto",
                        help="how charts are mapped: auto (flip-free low-distortion refinement, default), tutte, "
                             "mvc, harmonic (fixed circular boundary), conformal (spectral, no pins), bff (boundary "
                             "first flattening)")
    parser.add_argument("--iterations", type=options.whole_number(0, api.ITERATIONS_MAX),
                        default=api.ITERATIONS_DEFAULT, metavar="N",
                        help=f"maximum refinement iterations of the auto method (default {api.ITERATIONS_DEFAULT})")
    parser.add_argument("--margin", type=options.number(0.0, api.MARGIN_MAX, hi_open=True), default=0.01, metavar="M",
                        help="gap between packed charts, as a fraction of the unit square (default 0.01)")
    parser.add_argument("--angle-weight", type=options.number(0.0, api.CONFORMAL_WEIGHT_MAX), default=0.0, metavar="W",
                        help="auto method: weight of the conformal (angle) energy added to the symmetric Dirichlet "
                             "energy; larger keeps angles better at the cost of area (default 0; try 10-1000)")
    parser.add_argument("--target-distortion", type=options.number(0.0), default=4.4, metavar="E",
                        help="auto method: stop refining a chart once its symmetric Dirichlet energy is at most E "
                             "(4 is distortion-free; default 4.4, within 10%%; 0 refines until it stops improving)")
    parser.add_argument("--no-cone-seams", action="store_true",
                        help="do not cut to the points a flattening would stretch most, with automatic seams or on "
                             "top of --use-seams (default: cone seams where they keep the chart flip-free; off, the "
                             "charts are exactly the seams)")
    parser.add_argument("--max-stretch", type=options.number(1.0), default=4.0, metavar="S",
                        help="cone seams are added until no part of a chart is predicted to be scaled in length by "
                             "more than S or less than 1/S (default 4)")
    parser.add_argument("--link-holes", action="store_true",
                        help="with automatic seams, cut seams to every hole of the mesh (default: holes other than "
                             "each piece's longest stay holes inside the charts)")
    parser.add_argument("--use-seams", action="store_true",
                        help="use the existing seams as chart boundaries (.blend: marked seams; .obj: 'l' lines "
                             "as 'genusmap cut' writes them) and cut handles only where a chart is not a disk; "
                             "default: ignore them and cut automatically")


def _settings(args):
    return uvmaps.UnwrapSettings(method=args.method, iterations=args.iterations, keep_holes=not args.link_holes,
                                 angle_weight=args.angle_weight, cone_seams=not args.no_cone_seams,
                                 max_stretch=args.max_stretch, target_distortion=args.target_distortion)


def _unwrap_mesh_file(path, args, pack):
    """[MeshPart] for a mesh file (one entry)."""
    from ...core import api

    try:
        V, loop_vertices, sizes = api.read_polygons(path)
        _, F, tri_polygon = api.read_mesh(path, polygons=True)
        seam_pairs = None
        if args.use_seams:
            if not path.lower().endswith(".obj"):
                raise ValueError("--use-seams: this file type cannot store seams (use a .blend, or an OBJ with "
                                 "'l' line elements as 'genusmap cut' writes them)")
            seam_pairs = uvmaps.read_obj_seams(path)
        result = api.unwrap(V, F, seams=seam_pairs, tri_polygon=tri_polygon, pack=pack, margin=args.margin,
                            **_settings(args).api_options())
    except (ValueError, OSError, RuntimeError) as error:
        raise CommandError(inputs.prefixed(path, error)) from error
    usable = sizes >= 3  # polygons with fewer than three vertices make no face (read_mesh skipped them too)
    polygon = tri_polygon
    if not usable.all():
        loop_vertices, sizes = loop_vertices[np.repeat(usable, sizes)], sizes[usable]
        polygon = (np.cumsum(usable) - 1)[tri_polygon].astype(np.int32)  # renumbered without the skipped ones
    loop_uv, missing = uvmaps.polygon_loop_uvs(loop_vertices, sizes, F, polygon, result["uv"])
    if missing.any():
        raise CommandError(f"{path}: {int(missing.sum())} polygon corner(s) got no UV (first: corner "
                           f"{int(np.flatnonzero(missing)[0])}); the file's polygons and triangles disagree")
    name = os.path.splitext(os.path.basename(path))[0]
    return [MeshPart(name, V, loop_vertices, sizes, loop_uv, result, F, polygon, tri_polygon)]


def _measure_stored(part, loop_uv):
    """Re-measure ``part.result`` in place on ``loop_uv`` (L, 2), the per-loop UVs exactly as written."""
    stored = uvmaps.polygon_corner_uvs(part.loops, part.sizes, part.F, part.polygon, loop_uv)
    part.result.update(uvmaps.measure_stored_uvs(part.result, part.V, part.F, stored, polygon_of=part.file_polygon))


def _unwrap_blend_file(path, args):
    """Computed plans for every mesh object of a .blend (sorted by name, one per mesh datablock), all faces;
    nothing packed or written yet."""
    from ...blender import unwrapping

    objects = inputs.blend_mesh_objects(path, object_mode=True)  # saved in edit mode: unwrap the whole mesh
    base = os.path.basename(path)
    plans = []
    for obj in objects:
        try:
            plan = unwrapping.plan_unwrap(obj, seams_mode="existing" if args.use_seams else "cut", selected_only=False)
            unwrapping.compute(plan, _settings(args))
        except (ValueError, RuntimeError) as error:
            raise CommandError(inputs.prefixed(f"{base}:{obj.name}", error)) from error
        plans.append(plan)
    return plans


def _packed_blend_parts(path, plans, margin):
    """OBJ parts (name, V, loop_vertices, sizes, seam pairs, loop_uv) of computed plans, packed by Blender."""
    import bpy

    from ...blender import unwrapping

    try:
        packed = unwrapping.pack_with_blender(bpy.context, [unwrapping.pack_part(plan) for plan in plans],
                                              margin=margin)
    except RuntimeError as error:
        raise CommandError(f"{path}: packing failed: {inputs.one_line(error)}") from error
    parts = []
    for plan, uv in zip(plans, packed):
        plan.loop_uv[plan.loop_mask] = uv
        unwrapping.measure_stored(plan, plan.loop_uv)  # the OBJ holds these values exactly
        V, loop_vertices, sizes = inputs.mesh_polygons(plan.obj.data)
        parts.append((plan.obj.name, V, loop_vertices, sizes, plan.data.arrays.edges[plan.use_seam], plan.loop_uv))
    return parts


def _new_blend_with_meshes(parts, margin):
    """Replace Blender's main file by an empty scene with one object per MeshPart: polygons, UV map, seams; the UVs
    packed by Blender's Pack Islands, and each result re-measured on its UV map as stored."""
    import bpy

    from ...blender import new_objects, unwrapping

    bpy.ops.wm.read_homefile(use_empty=True)
    unit_uvs = uvmaps.unit_scaled_uvs([part.loop_uv for part in parts])
    packed = unwrapping.pack_with_blender(
        bpy.context, [unwrapping.PackPart(part.V, part.loops, part.sizes, uv) for part, uv in zip(parts, unit_uvs)],
        margin=margin)
    for part, uv in zip(parts, packed):
        try:
            obj = new_objects.new_mesh_object(bpy.context.scene, part.name, part.V, part.loops, part.sizes,
                                              seam_pairs=part.result["seams"], loop_uv=uv,
                                              uv_name=unwrapping.DEFAULT_LAYER)
        except ValueError as error:
            raise CommandError(str(error)) from error
        layer = obj.data.uv_layers[unwrapping.DEFAULT_LAYER]
        stored = np.empty(len(layer.data) * 2, dtype=np.float32)
        layer.data.foreach_get("uv", stored)
        _measure_stored(part, stored.reshape(-1, 2))


def result_record(name, path, out, result):
    """The JSON record of one unwrapped mesh: metrics, charts, cut, repairs, warnings and timings (UVs and seams as
    counts: they are in the output file)."""
    result = jsonutil.to_jsonable(result)
    record = {"name": name, "path": os.path.abspath(path), "output": os.path.abspath(out),
              "seam_edges": len(result.get("seams", [])), "added_seam_edges": len(result.get("added_seams", []))}
    record.update((key, value) for key, value in result.items() if key not in record and key not in BULKY_KEYS)
    return record


def run(args, out):
    outputs.check_outputs([args.out], [args.path])  # first: whatever else is wrong, the input is never written
    try:
        kind = inputs.input_and_output(args.path, args.out, OUTPUT_SUFFIXES)
    except inputs.InputError as error:
        raise CommandError(str(error)) from error
    suffix = os.path.splitext(args.out)[1].lower()
    if kind == "blend":
        try:
            plans = _unwrap_blend_file(args.path, args)
        except inputs.InputError as error:
            raise CommandError(str(error)) from error
        names = [f"{os.path.basename(args.path)}:{plan.name}" for plan in plans]
        results = [plan.result for plan in plans]
        modes = [plan.seams_mode for plan in plans]
    else:
        # OBJ output of a mesh file: genusmap's packer; .blend output: Blender's (after the file is set up).
        plans, parts = None, _unwrap_mesh_file(args.path, args, pack=suffix == ".obj")
        names = [os.path.basename(args.path)]
        results = [part.result for part in parts]
        modes = ["existing" if args.use_seams else "automatic"]

    # Everything is computed; now pack (Blender's packer) and write.
    if suffix == ".obj":
        if plans is not None:
            obj_parts = _packed_blend_parts(args.path, plans, args.margin)
        else:
            for part in parts:
                _measure_stored(part, part.loop_uv)  # the OBJ writer writes these values exactly (repr)
            obj_parts = [(p.name, p.V, p.loops, p.sizes, p.result["seams"], p.loop_uv) for p in parts]
        outputs.write_obj(args.out, obj_parts)
    else:
        import bpy

        from ...blender import unwrapping

        try:
            if plans is not None:
                unwrapping.write_plans(bpy.context, plans, margin=args.margin, mark_seams=True)
            else:
                _new_blend_with_meshes(parts, args.margin)
        except RuntimeError as error:
            raise CommandError(f"{args.path}: {inputs.one_line(error)}") from error
        outputs.save_blend(args.out)

    if args.json:
        records = [result_record(name, args.path, args.out, result) for name, result in zip(names, results)]
        out.write(jsonutil.dumps(records[0] if len(records) == 1 else records, indent=2) + "\n")
    else:
        lines = []
        for name, result, mode in zip(names, results, modes):
            lines.extend(reporting.console_lines(uvmaps.unwrap_report_lines(result, name, seams_mode=mode)))
        lines.append(f"wrote {args.out}")
        out.write("\n".join(lines) + "\n")
    return 0

