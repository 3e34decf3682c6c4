# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap morph SOURCE TARGET --out OUT.blend: morph a closed mesh of genus n into one of genus m (Lee et al.)
and bake it as Bake Morph does in Blender, optionally with every frame as a PLY file, the pieces as a glTF file and
the frames rendered as PNG files."""

import json
import os
import re
import time

from ... import jsonutil
from ...core import api
from ...core import landmark_groups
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
    "DIR/frame_0001.ply ... --gltf FILE.glb|.gltf exports the collection with Blender's glTF exporter for game "
    "engines: the pieces' shape keys as morph targets and their animation, without the Booleans (glTF cannot express "
    "them: the parts are separate meshes). --render DIR renders every frame, Booleans applied, as DIR/frame_0001.png "
    "... (Workbench, or Cycles on the CPU at --render-samples), with a camera framing the whole morph; the .blend "
    "keeps that camera. Landmarks: --landmarks FILE.json, a list of [source vertex, target vertex] pairs (the "
    "vertex indices of the files as read), or else, for two .blend inputs, their vertex groups gm_feature_<name> "
    "of the same name. Handles: --pairing auto (default) pairs a source handle with the target handle at the "
    "corresponding place, which then stays open through the morph; the others close or open; --hole-pairs "
    "FILE.json pairs the handles nearest each [source vertex, target vertex]. Every frame is evaluated and "
    "checked (closed, manifold, one shell; the first of the source's genus, the last of the target's). Nothing is "
    "written if the morph fails; the exit code is then non-zero with a one-line reason."
)
RENDER_SIZE = re.compile(r"^([1-9][0-9]*)x([1-9][0-9]*)$")
RENDER_SIZE_MAX = 8192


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
    parser.add_argument("--gltf", metavar="FILE.glb", help="also export the pieces with their shape keys as morph "
                        "targets and their animation as a .glb or .gltf file (without the Booleans: glTF has none)")
    parser.add_argument("--render", metavar="DIR", help="also render every frame as DIR/frame_NNNN.png")
    parser.add_argument("--render-engine", choices=("workbench", "cycles"), default="workbench",
                        help="workbench (default) or cycles (CPU, --render-samples samples)")
    parser.add_argument("--render-size", default="640x480", metavar="WxH", help="image size (default 640x480)")
    parser.add_argument("--render-samples", type=int, default=16, metavar="N",
                        help="Cycles samples per pixel (default 16)")
    parser.add_argument("--landmarks", metavar="FILE.json",
                        help="landmarks: a JSON list of [source vertex, target vertex] pairs")
    parser.add_argument("--pairing", choices=("auto", "none", "groups"), default="auto",
                        help="which handles of the source become which of the target (the rest close or open): "
                        "auto (by position after alignment), none, or groups (vertex groups gm_hole_<name> of the "
                        "same name on two .blend inputs; default auto)")
    parser.add_argument("--hole-pairs", metavar="FILE.json",
                        help="pair the handles nearest each [source vertex, target vertex] of a JSON list instead")
    parser.add_argument("--json", action="store_true", help="print a JSON report instead of a summary")


def read_input(path):
    """``(name, (V, F), groups)`` of one input: a mesh file's triangles, or the one mesh object of a .blend in world
    space with its ``gm_feature_*`` and ``gm_hole_*`` vertex groups ({name: [(vertex, weight)]}; None for a mesh
    file, which has none). CommandError naming the file when it cannot be used."""
    try:
        inputs.check_exists(path)
        kind = inputs.kind_of(path)
        if kind == "mesh":
            V, F = api.read_mesh(path)
            return os.path.splitext(os.path.basename(path))[0], (V, F), None
        from ...blender import morphs

        objects = inputs.blend_mesh_objects(path, object_mode=True)
        if len(objects) != 1:
            names = ", ".join(obj.name for obj in objects)
            raise inputs.InputError(f"{path}: {len(objects)} mesh objects ({names}); a morph takes one mesh per file "
                                    "(save each in its own .blend or export it as a mesh file)")
        groups = dict(morphs.feature_groups(objects[0]),
                      **morphs.feature_groups(objects[0], landmark_groups.HOLE_PREFIX))
        return objects[0].name, morphs.world_arrays(objects[0]), groups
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
    for option, folder in (("--sequence", args.sequence), ("--render", args.render)):
        if folder is None:
            continue
        if os.path.exists(folder) and not os.path.isdir(folder):
            raise UsageError(f"{option} {folder}: exists and is not a folder", command=NAME)
        for path in (args.source, args.target):
            if outputs.same_file(folder, path):
                raise UsageError(f"{option} {folder}: is an input", command=NAME)
    if args.gltf is not None:
        from ...blender import morphs

        outputs.check_outputs([args.gltf], [args.source, args.target, args.out])
        try:
            morphs.check_gltf_path(os.path.abspath(args.gltf))
        except ValueError as error:
            raise UsageError(f"--gltf {args.gltf}: {error}", command=NAME) from error
    args.render_size = render_size(args.render_size)
    if not 1 <= args.render_samples <= 4096:
        raise UsageError(f"--render-samples must be between 1 and 4096, got {args.render_samples}", command=NAME)


def render_size(text):
    """(width, height) of --render-size WxH; UsageError unless both are whole numbers from 1 to RENDER_SIZE_MAX."""
    match = RENDER_SIZE.match(text.strip().lower())
    if match is None or max(int(match.group(1)), int(match.group(2))) > RENDER_SIZE_MAX:
        raise UsageError(f"--render-size {text}: give WIDTHxHEIGHT in pixels, e.g. 640x480 (at most "
                         f"{RENDER_SIZE_MAX} each)", command=NAME)
    return int(match.group(1)), int(match.group(2))


def read_landmarks(args, source, target, groups, names):
    """``(pairs, names, warnings)`` of the morph's landmarks: the --landmarks file's pairs (named by their vertices),
    else those of the two .blend inputs' gm_feature_<name> vertex groups, else none (``pairs`` None). CommandError
    for a file that cannot be read or names a vertex the inputs do not have."""
    if args.landmarks is not None:
        pairs = read_vertex_pairs(args.landmarks,
                                  lambda pairs: morphing.landmark_pairs(pairs, len(source[0]), len(target[0])))
        return (pairs if len(pairs) else None), [f"{s}-{t}" for s, t in pairs.tolist()], []
    if groups[0] is None or groups[1] is None:
        return None, None, []
    pairs, found, warnings = landmark_groups.landmark_pairs(groups[0], groups[1], *names)
    return (pairs if len(pairs) else None), found, warnings


def read_vertex_pairs(path, check=lambda pairs: pairs):
    """The (k,2) [source vertex, target vertex] pairs of a JSON file, passed through ``check``; CommandError naming
    the file when it cannot be read or its pairs are refused."""
    try:
        with open(path, encoding="utf-8") as stream:
            return check(landmark_groups.parse_landmark_pairs(json.load(stream), path))
    except OSError as error:
        raise CommandError(f"{path}: cannot read it: {error.strerror or error}") from error
    except ValueError as error:  # json.JSONDecodeError is a ValueError too
        raise CommandError(inputs.prefixed(path, error)) from error


def read_hole_pairs(args, groups, names):
    """The morph's ``pairs``: "auto" or "none", or the (k,2) vertex pairs of --hole-pairs or of the .blend inputs'
    gm_hole_<name> groups (--pairing groups). CommandError for a file that cannot be read or groups that are not
    there."""
    if args.hole_pairs is not None:
        return read_vertex_pairs(args.hole_pairs)
    if args.pairing != "groups":
        return args.pairing
    if groups[0] is None or groups[1] is None:
        raise CommandError("--pairing groups reads vertex groups gm_hole_<name>: give two .blend inputs")
    pairs, _, _ = landmark_groups.landmark_pairs(groups[0], groups[1], *names, prefix=landmark_groups.HOLE_PREFIX)
    if not len(pairs):
        raise CommandError(f"--pairing groups: no vertex groups {landmark_groups.HOLE_PREFIX}<name> of the same name "
                           "on both inputs")
    return pairs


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
        "gltf": plan.gltf, "render": os.path.abspath(args.render) if args.render else None,
        "render_engine": args.render_engine if args.render else None,
        "landmarks": plan.landmarks.tolist() if plan.landmarks is not None else [],
        "landmark_names": plan.landmark_names or [],
        "easing": result["easing"], "path": result["path"], "resolution": args.resolution,
        "source_genus": metrics["source_genus"], "target_genus": metrics["target_genus"],
        "genus_first": frames[0]["genus"], "genus_last": frames[-1]["genus"],
        "hausdorff_first": metrics["hausdorff_first"], "hausdorff_last": metrics["hausdorff_last"],
        "all_closed_manifold": all(f["closed"] and f["manifold"] and f["shells"] == 1 for f in frames),
        "frame_topology": frames, "phases": result["phases"], "pieces": pieces,
        "pairs": result["pairs"], "pairing": metrics["pairing"],
        "correspondence": metrics["correspondence"], "timings": dict(result["timings"], total=seconds)})


def new_blend_with_morph(plan):
    """Replace Blender's main file by an empty scene over frames 1..N holding the baked morph; returns the morph's
    collection."""
    import bpy

    from ...blender import morphs

    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.frame_current = plan.frame_start, plan.frame_end, plan.frame_start
    try:
        collection, _ = morphs.write_morph(plan, scene)
    except (ValueError, RuntimeError) as error:
        raise CommandError(str(error)) from error
    scene.frame_set(plan.frame_start)
    return collection


def write_extras(args, plan, collection):
    """The outputs beside the .blend, in this order: the PLY sequence, the glTF file (from the scene's collection),
    the rendered frames (adding the camera, and a sun for Cycles, to the scene). Returns the functions that remove
    them again; CommandError having removed what it wrote when one fails."""
    import bpy

    from ...blender import morph_render, morphs

    undo = []
    try:
        morphs.write_files(plan, collection, undo)
        if args.render:
            scene = bpy.context.scene
            morph_render.setup_render(scene, collection, engine=args.render_engine, size=args.render_size,
                                      samples=args.render_samples)
            undo.append(morph_render.render_frames(scene, os.path.abspath(args.render), plan.frame_numbers))
    except (ValueError, RuntimeError) as error:
        for remove in reversed(undo):
            remove()
        raise CommandError(f"{error} (nothing was written)") from error
    return undo


def run(args, out):
    from ...blender import morphs

    check_arguments(args)
    clock = time.perf_counter()
    (source_name, source, source_groups), (target_name, target, target_groups) = (read_input(args.source),
                                                                                  read_input(args.target))
    plan = morphs.MorphPlan(name=morphs.morph_name(source_name, target_name), source_name=source_name,
                            target_name=target_name, source=source, target=target, frame_start=1,
                            frame_end=args.frames, easing=args.easing, path=args.path, resolution=args.resolution,
                            sequence=os.path.abspath(args.sequence) if args.sequence else None,
                            gltf=os.path.abspath(args.gltf) if args.gltf else None)
    plan.landmarks, plan.landmark_names, warnings = read_landmarks(args, source, target,
                                                                   (source_groups, target_groups),
                                                                   (source_name, target_name))
    plan.pairing = read_hole_pairs(args, (source_groups, target_groups), (source_name, target_name))
    try:
        # Every frame is evaluated (not only with --sequence), so that the report checks each one.
        result = morphing.morph(source, target, frames=args.frames, resolution=args.resolution, easing=args.easing,
                                path=args.path, landmarks=plan.landmarks, pairs=plan.pairing)
    except (ValueError, RuntimeError) as error:
        raise CommandError(f"{plan.name}: {morphs.named_inputs(inputs.one_line(error), plan)}") from error
    plan.result = result
    plan.seconds = time.perf_counter() - clock

    collection = new_blend_with_morph(plan)
    undo = write_extras(args, plan, collection)
    try:
        outputs.save_blend(args.out)
    except CommandError:
        for remove in reversed(undo):
            remove()
        raise
    seconds = time.perf_counter() - clock

    if args.json:
        report = record(args, (source_name, target_name), plan, seconds)
        report["landmark_warnings"] = warnings
        out.write(jsonutil.dumps(report, indent=2) + "\n")
        return 0
    lines = [morphs.summary_line(result, plan.name, plan.frame_start, plan.frame_end, seconds)]
    lines += [text for _, text in morphs.frame_warnings(result, plan.name, plan.frame_numbers)]
    lines += [f"warning: {text}" for text in warnings]
    frames = result["metrics"]["frames"]
    lines.append(f"frames: genus {frames[0]['genus']} first, {frames[-1]['genus']} last; "
                 f"{sum(f['closed'] and f['manifold'] and f['shells'] == 1 for f in frames)} of "
                 f"{reporting.plural(len(frames), 'frame')} closed manifold single shells")
    if plan.landmarks is not None:
        lines.append(f"{reporting.plural(len(plan.landmarks), 'landmark')} matched")
    if plan.sequence:
        lines.append(f"wrote {reporting.plural(len(frames), 'frame')} to {plan.sequence}")
    if plan.gltf:
        lines.append(f"wrote {plan.gltf} (the pieces with their shape keys as morph targets, without the Booleans)")
    if args.render:
        lines.append(f"rendered {reporting.plural(len(frames), 'frame')} to {os.path.abspath(args.render)}")
    lines.append(f"wrote {args.out}")
    out.write("\n".join(lines) + "\n")
    return 0
