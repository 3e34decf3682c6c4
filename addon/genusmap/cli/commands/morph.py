# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap morph SOURCE TARGET --out OUT.blend: morph a closed mesh of genus n into one of genus m (Lee et al.)
and bake it as Bake Morph does in Blender, optionally with every frame as a PLY file."""

import os
import time

from ... import jsonutil
from ...core import api
from ...core import morph as morphing
from ...core import report as reporting
from .. import inputs, outputs
from ..errors import CommandError, UsageError

NAME = "morph"
HELP = "morph a closed mesh of genus n into one of genus m: a .blend with the baked morph, optionally PLY frames"
DESCRIPTION = (
    "Morph SOURCE into TARGET (mesh files .obj .off .ply .stl, or .blend files holding one mesh object each, in world "
    "space), each one closed orientable shell of any genus: the source's handles close, its positive mesh morphs "
    "into the target's on one common mesh, the target's handles open. OUT.blend gets what Bake Morph makes in "
    "Blender, over frames 1 to --frames: a collection 'SOURCE → TARGET morph' with the morphing positive (shape keys "
    "Basis and Target, with --path sphere also Sphere, keyframed), the source's and target's own positives with "
    "Exact Boolean modifiers (one per run of parts of one operation), and the parts (shape keys Basis and Closed, "
    "keyframed) in "
    "'SOURCE → TARGET negatives'. --sequence DIR also writes every frame, the Booleans applied, as "
    "DIR/frame_0001.ply ... Every frame is evaluated and "
    "checked (closed, manifold, one shell; the first of the source's genus, the last of the target's). Nothing is "
    "written if the morph fails; the exit code is then non-zero with a one-line reason."
)


def add_arguments(parser):
    parser.add_argument("source", metavar="SOURCE", help="the mesh the morph starts from (mesh file or .blend)")
    parser.add_argument("target", metavar="TARGET", help="the mesh the morph ends at (mesh file or .blend)")
    parser.add_argument("--out", required=True, metavar="OUT.blend", help="the .blend to write the baked morph to")
    parser.add_argument("--frames", type=int, default=60, metavar="N", help="frames of the morph (default 60)")
    parser.add_argument("--sequence", metavar="DIR", help="also write every frame as DIR/frame_NNNN.ply")
    parser.add_argument("--easing", choices=morphing.EASINGS, default="linear",
                        help="linear (default) or ease: every phase starts and ends slowly (sine in/out)")
    parser.add_argument("--path", choices=morphing.PATHS, default="linear",
                        help="linear (default): every vertex of the positive on a straight line; sphere: through a "
                        "round ball half-way (for shapes far apart in pose or size)")
    parser.add_argument("--resolution", type=float, default=0.001, metavar="R",
                        help="how far the morph's end may stray from TARGET, a fraction of its bounding-box diagonal "
                        "(default 0.001)")
    parser.add_argument("--json", action="store_true", help="print a JSON report instead of a summary")


def read_input(path):
    """``(name, (V, F))`` of one input: a mesh file's triangles, or the one mesh object of a .blend in world space.
    CommandError naming the file when it cannot be used."""
    try:
        inputs.check_exists(path)
        kind = inputs.kind_of(path)
        if kind == "mesh":
            V, F = api.read_mesh(path)
            return os.path.splitext(os.path.basename(path))[0], (V, F)
        from ...blender import morphs

        objects = inputs.blend_mesh_objects(path, object_mode=True)
        if len(objects) != 1:
            names = ", ".join(obj.name for obj in objects)
            raise inputs.InputError(f"{path}: {len(objects)} mesh objects ({names}); a morph takes one mesh per file "
                                    "(save each in its own .blend or export it as a mesh file)")
        return objects[0].name, morphs.world_arrays(objects[0])
    except inputs.InputError as error:
        raise CommandError(str(error)) from error
    except (ValueError, OSError, RuntimeError) as error:
        raise CommandError(inputs.prefixed(path, error)) from error


def check_arguments(args):
    outputs.check_outputs([args.out], [args.source, args.target])
    if os.path.splitext(args.out)[1].lower() != ".blend":
        raise UsageError(f"--out {args.out}: the baked morph is written as a .blend (give OUT.blend)", command=NAME)
    if args.frames < 2:
        raise UsageError(f"--frames must be 2 or more, got {args.frames}", command=NAME)
    if not morphing.RESOLUTION_MIN <= args.resolution <= 0.1:
        raise UsageError(f"--resolution must be between {morphing.RESOLUTION_MIN} and 0.1, got {args.resolution}",
                         command=NAME)
    if args.sequence is not None:
        if os.path.exists(args.sequence) and not os.path.isdir(args.sequence):
            raise UsageError(f"--sequence {args.sequence}: exists and is not a folder", command=NAME)
        for path in (args.source, args.target):
            if outputs.same_file(args.sequence, path):
                raise UsageError(f"--sequence {args.sequence}: is an input", command=NAME)


def record(args, names, plan, seconds):
    """The JSON report: inputs, outputs, the genus and distances of the first and last frames, every frame's
    topology, the pieces, the common mesh and the times."""
    result = plan.result
    metrics = result["metrics"]
    frames = metrics["frames"]
    pieces = [{"name": p["name"], "role": p["role"], "side": p["side"], "vertices": len(p["basis"]),
               "faces": len(p["faces"]), "ramp": p["ramp"], "present": p["present"], "waist": p["waist"],
               "positive": p["positive"]}
              for p in result["pieces"]]
    return jsonutil.to_jsonable({
        "source": os.path.abspath(args.source), "target": os.path.abspath(args.target), "name": plan.name,
        "source_name": names[0], "target_name": names[1], "output": os.path.abspath(args.out),
        "sequence": os.path.abspath(args.sequence) if args.sequence else None, "frames": args.frames,
        "easing": result["easing"], "path": result["path"], "resolution": args.resolution,
        "source_genus": metrics["source_genus"], "target_genus": metrics["target_genus"],
        "genus_first": frames[0]["genus"], "genus_last": frames[-1]["genus"],
        "hausdorff_first": metrics["hausdorff_first"], "hausdorff_last": metrics["hausdorff_last"],
        "all_closed_manifold": all(f["closed"] and f["manifold"] and f["shells"] == 1 for f in frames),
        "frame_topology": frames, "phases": result["phases"], "pieces": pieces,
        "correspondence": metrics["correspondence"], "timings": dict(result["timings"], total=seconds)})


def new_blend_with_morph(plan):
    """Replace Blender's main file by an empty scene over frames 1..N holding the baked morph."""
    import bpy

    from ...blender import morphs

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.frame_current = plan.frame_start, plan.frame_end, plan.frame_start
    try:
        morphs.write_morph(plan, scene)
    except (ValueError, RuntimeError) as error:
        raise CommandError(str(error)) from error
    scene.frame_set(plan.frame_start)


def run(args, out):
    from ...blender import morphs

    check_arguments(args)
    clock = time.perf_counter()
    (source_name, source), (target_name, target) = read_input(args.source), read_input(args.target)
    plan = morphs.MorphPlan(name=morphs.morph_name(source_name, target_name), source_name=source_name,
                            target_name=target_name, source=source, target=target, frame_start=1,
                            frame_end=args.frames, easing=args.easing, path=args.path, resolution=args.resolution,
                            sequence=os.path.abspath(args.sequence) if args.sequence else None)
    try:
        # Every frame is evaluated (not only with --sequence), so that the report checks each one.
        result = morphing.morph(source, target, frames=args.frames, resolution=args.resolution, easing=args.easing,
                                path=args.path)
    except (ValueError, RuntimeError) as error:
        raise CommandError(f"{plan.name}: {morphs.named_inputs(inputs.one_line(error), plan)}") from error
    plan.result = result
    plan.seconds = time.perf_counter() - clock

    new_blend_with_morph(plan)
    remove_sequence = None
    if plan.sequence:
        try:
            _, remove_sequence = morphs.write_sequence(plan.sequence, result["frames"], plan.frame_numbers)
        except RuntimeError as error:
            raise CommandError(f"{error} (nothing was written)") from error
    try:
        outputs.save_blend(args.out)
    except CommandError:
        if remove_sequence is not None:
            remove_sequence()
        raise
    seconds = time.perf_counter() - clock

    if args.json:
        out.write(jsonutil.dumps(record(args, (source_name, target_name), plan, seconds), indent=2) + "\n")
        return 0
    lines = [morphs.summary_line(result, plan.name, plan.frame_start, plan.frame_end, seconds)]
    lines += [text for _, text in morphs.frame_warnings(result, plan.name, plan.frame_numbers)]
    frames = result["metrics"]["frames"]
    lines.append(f"frames: genus {frames[0]['genus']} first, {frames[-1]['genus']} last; "
                 f"{sum(f['closed'] and f['manifold'] and f['shells'] == 1 for f in frames)} of "
                 f"{reporting.plural(len(frames), 'frame')} closed manifold single shells")
    if plan.sequence:
        lines.append(f"wrote {reporting.plural(len(frames), 'frame')} to {plan.sequence}")
    lines.append(f"wrote {args.out}")
    out.write("\n".join(lines) + "\n")
    return 0
