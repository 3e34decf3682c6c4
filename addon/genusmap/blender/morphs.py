# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake Morph on Blender mesh objects: read two objects, compute the morph (never writes), then add it to the scene
in one step.

``read_morph`` reads the source and the target in world space (main thread), so that the morph goes from where the
source is to where the target is; ``compute_morph`` (bpy-free, any thread) runs ``core.morph.morph``;
``write_all`` adds every plan's collection (and its mesh sequence and glTF file, if asked for) or raises having
added nothing.

Landmarks: vertex groups ``gm_feature_<name>`` on both objects (``core.landmark_groups``), read by ``read_morph``
in the numbering of the vertex arrays it reads (``mesh_io`` keeps the mesh's own vertex order and count).

A morph's pieces (``core.morph``) become, in a collection ``<source> → <target> morph`` (every object at one
location, the centre of the whole morph, with its vertices relative to it: float32 keeps its precision far from the
world's origin):

- ``<...> positive``: the morphing positive, the common mesh of the two positives, with the shape keys ``Basis``
  (the source's positive) and ``Target`` (the target's), on the "sphere" path also ``Sphere`` (a round ball it
  passes through half-way), the keys' values keyframed per their ramps. Handles paired between the two sides are
  part of it (their walls sewn in, core.paired_handles), so it has one handle per pair.
- ``<...> source positive`` / ``<...> target positive``: a side's own exact positive (no shape key), for a side
  that has parts: its parts are combined with it, because the Booleans need the caps a part shares with its
  positive exactly, which the common mesh does not keep. One Exact Boolean modifier per run of parts of one
  operation (write_booleans), with the run's collection as its operand: Union, then Difference, as the core does.
- ``<...> <side> part <i>`` in the collections ``<...> <side> union parts`` / ``<...> <side> difference parts``
  inside ``<...> negatives`` (drawn as wire, hidden in renders): one object per part, with the shape keys
  ``Basis`` (open) and ``Closed``, keyframed per its ramp; a paired handle's part, in ``<...> <side> held ...
  parts``, has no key: it keeps its side's exact positive open at that end.

Each positive is shown (``hide_viewport`` / ``hide_render`` keyframed) exactly while the core's piece is present,
and each modifier is on (``show_viewport`` / ``show_render``) while its parts are (a side's parts share one span).
Switches are CONSTANT keyframes.

Time u in [0, 1] maps linearly onto the frame range; "linear" easing is keyframe interpolation LINEAR, "ease" is
SINE with EASE_IN_OUT, which is exactly the core's sine in/out per ramp.

glTF (``write_gltf``): Blender's own exporter writes the morph collection's objects with their shape keys as morph
targets and the keys' values as a sampled animation of the morph weights. glTF has no Booleans and no visibility
animation, so a glTF holds the pieces, not the evaluated frames: the parts are separate meshes and the three
positives are all shown.
"""

import os
import tempfile
import time
from dataclasses import dataclass, field

import bpy
import numpy as np
from mathutils import Matrix

from ..core import landmark_groups
from ..core import morph as morphing
from ..core.report import plural
from . import mesh_io, new_objects

ARROW = "\u2192"
# Blender keyframe (interpolation, easing) of each of the core's easings.
INTERPOLATION = {"linear": ("LINEAR", "AUTO"), "ease": ("SINE", "EASE_IN_OUT")}
SEQUENCE_NAME = "frame_{:04d}.ply"  # one file per frame of the range, numbered by the frame
GLTF_FORMATS = {".glb": "GLB", ".gltf": "GLTF_EMBEDDED"}  # the exporter's format of each extension (one file each)


@dataclass
class MorphPlan:
    name: str  # "<source> → <target>": messages and the names of everything added
    source_name: str
    target_name: str
    source: tuple  # (V, F): (n,3) float64 world-space positions, (m,3) int32 triangles
    target: tuple
    frame_start: int
    frame_end: int
    easing: str = "linear"
    path: str = "linear"  # "linear", or "sphere": through a round ball half-way
    resolution: float = 0.001  # the fraction of the target's bounding-box diagonal the resampled target may stray
    sequence: str = None  # a folder for frame_NNNN.ply of every frame, or None
    gltf: str = None  # a .glb / .gltf file for the pieces with their shape keys as morph targets, or None
    landmarks: np.ndarray = None  # (k, 2) int64 (source vertex, target vertex), or None: the core aligns by itself
    landmark_names: list = None  # the landmark name of each row of ``landmarks``
    pairing: str = "auto"  # handles paired by position ("auto"), not at all ("none"), or the (k,2) vertex pairs of
    # the objects' gm_hole_<name> groups
    notes: list = field(default_factory=list)  # [(level, text)] found while reading (groups skipped), for the report
    result: dict = None  # the core.morph.morph result, once computed
    seconds: float = 0.0  # the computation's wall time

    def frame(self, u):
        """The (fractional) frame of normalised time u."""
        return self.frame_start + u * (self.frame_end - self.frame_start)

    @property
    def frame_numbers(self):
        return list(range(self.frame_start, self.frame_end + 1))


def morph_name(source_name, target_name):
    return f"{source_name} {ARROW} {target_name}"


def world_arrays(obj):
    """``(V, F)`` of the mesh object ``obj`` in world space: its triangulated polygons, the positions moved by its
    world matrix (float64), the triangles' winding reversed under a mirroring matrix so they still face outwards."""
    arrays = mesh_io.read_object(obj)
    mesh_io.require_faces(obj, arrays, "morph")
    matrix = np.array(obj.matrix_world, dtype=np.float64)
    V = arrays.vertices @ matrix[:3, :3].T + matrix[:3, 3]
    F = arrays.triangles
    if np.linalg.det(matrix[:3, :3]) < 0.0:
        F = F[:, ::-1]
    return np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int32)


def check_frame_range(frame_start, frame_end):
    if frame_end <= frame_start:
        raise ValueError(f"the frame range {frame_start}-{frame_end} has no room for a morph: the end frame must come "
                         "after the start frame")


def check_sequence_folder(folder):
    """ValueError if ``folder`` (absolute) cannot hold the mesh sequence: it is a file, or its parent is missing."""
    if not os.path.isabs(folder):
        raise ValueError(f"the mesh sequence folder '{folder}' is relative; give an absolute folder (or save the "
                         ".blend first for a '//' folder)")
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise ValueError(f"the mesh sequence folder '{folder}' is a file")


def check_gltf_path(path):
    """ValueError if the glTF file ``path`` (absolute) cannot be written: not .glb / .gltf, a folder, or in a folder
    that does not exist."""
    if not os.path.isabs(path):
        raise ValueError(f"the glTF file '{path}' is relative; give an absolute path (or save the .blend first for a "
                         "'//' path)")
    extension = os.path.splitext(path)[1].lower()
    if extension not in GLTF_FORMATS:
        raise ValueError(f"the glTF file '{path}' must end in .glb (binary) or .gltf (JSON with the data embedded)")
    if os.path.isdir(path):
        raise ValueError(f"the glTF file '{path}' is a folder")
    if not os.path.isdir(os.path.dirname(path)):
        raise ValueError(f"the folder of the glTF file '{path}' does not exist")


def feature_groups(obj, prefix=landmark_groups.PREFIX):
    """``{group name: [(vertex, weight)]}`` of the ``gm_feature_*`` (or ``prefix``) vertex groups of the mesh object
    ``obj`` (object mode: the weights are the mesh's). Visits every vertex's groups once, and only when there is
    such a group."""
    wanted = {group.index: group.name for group in obj.vertex_groups
              if landmark_groups.feature_name(group.name, prefix) is not None}
    members = {name: [] for name in wanted.values()}
    if wanted:
        for vertex in obj.data.vertices:
            for element in vertex.groups:
                name = wanted.get(element.group)
                if name is not None:
                    members[name].append((vertex.index, element.weight))
    return members


def read_landmarks(source, target, source_arrays, target_arrays, prefix=landmark_groups.PREFIX):
    """``(pairs, names, notes)``: the landmarks of the objects' ``gm_feature_<name>`` groups (see
    ``core.landmark_groups``), a warning note per group skipped. The indices are the mesh's vertex indices, which
    are those of the arrays ``world_arrays`` read (``mesh_io`` reads every vertex in the mesh's order); checked."""
    for obj, arrays in ((source, source_arrays), (target, target_arrays)):
        if len(arrays[0]) != len(obj.data.vertices):
            raise RuntimeError(f"'{obj.name}': read {len(arrays[0])} of {len(obj.data.vertices)} vertices; the "
                               "landmarks' vertex indices would not match")
    pairs, names, warnings = landmark_groups.landmark_pairs(feature_groups(source, prefix),
                                                            feature_groups(target, prefix), source.name, target.name,
                                                            prefix)
    return pairs, names, [("WARNING", f"{morph_name(source.name, target.name)}: {text}") for text in warnings]


def read_morph(source, target, frame_start, frame_end, easing="linear", path="linear", resolution=0.001,
               sequence=None, gltf=None, use_landmarks=True, pairing="auto"):
    """A plan for the morph of the mesh object ``source`` into ``target`` over the frame range (main thread, writes
    nothing), with the landmarks of their ``gm_feature_<name>`` vertex groups when ``use_landmarks``, and the
    handles paired per ``pairing`` ("auto", "none", or "groups": by their ``gm_hole_<name>`` groups). Raises
    ValueError naming the problem: an object that is no mesh or has no faces, a frame range without two frames, a
    sequence folder that is a file, a glTF path that cannot be written."""
    for obj in (source, target):
        if obj.type != "MESH":
            raise ValueError(f"object '{obj.name}' is a {obj.type.lower()}, not a mesh")
    if source == target:
        raise ValueError(f"'{source.name}' cannot morph into itself: select a second mesh object as the target")
    check_frame_range(frame_start, frame_end)
    if sequence:
        check_sequence_folder(sequence)
    if gltf:
        check_gltf_path(gltf)
    source_arrays, target_arrays = world_arrays(source), world_arrays(target)
    pairs, names, notes = read_landmarks(source, target, source_arrays, target_arrays) if use_landmarks else \
        (None, None, [])
    if pairing == "groups":
        holes, _, hole_notes = read_landmarks(source, target, source_arrays, target_arrays,
                                              landmark_groups.HOLE_PREFIX)
        notes = notes + hole_notes
        if not len(holes):
            raise ValueError(f"{morph_name(source.name, target.name)}: pairing by vertex groups needs groups "
                             f"{landmark_groups.HOLE_PREFIX}<name> of the same name on both objects")
        pairing = holes
    return MorphPlan(name=morph_name(source.name, target.name), source_name=source.name, target_name=target.name,
                     source=source_arrays, target=target_arrays, frame_start=int(frame_start),
                     frame_end=int(frame_end), easing=easing, path=path, resolution=float(resolution),
                     sequence=sequence or None, gltf=gltf or None,
                     landmarks=pairs if pairs is not None and len(pairs) else None,
                     landmark_names=names if pairs is not None and len(pairs) else None, notes=notes,
                     pairing=pairing)


def compute_morph(plan, progress=None):
    """Run ``core.morph.morph`` on a plan (bpy-free) and store the result: the first and last frames evaluated (their
    genus and distances to the inputs go into the report), or every frame of the range when a mesh sequence is
    written. Raises ValueError / RuntimeError naming the objects (an open, non-orientable or several-shell mesh, a
    decomposition or frame that fails); ``api.Cancelled`` when ``progress`` returns False."""
    frames = len(plan.frame_numbers) if plan.sequence else 2
    clock = time.perf_counter()
    try:
        result = morphing.morph(plan.source, plan.target, frames=frames, resolution=plan.resolution,
                                easing=plan.easing, path=plan.path, progress=progress, landmarks=plan.landmarks,
                                pairs=plan.pairing)
    except (ValueError, RuntimeError) as error:
        text = named_inputs(str(error), plan)
        if plan.landmark_names:  # the core numbers the landmarks; say which is which
            text += f" (landmarks in order: {', '.join(plan.landmark_names)})"
        raise type(error)(f"{plan.name}: {text}") from error
    plan.seconds = time.perf_counter() - clock
    plan.result = result
    return result


def named_inputs(message, plan):
    """The core's message with its names of the inputs ('source', 'target') replaced by the objects' names."""
    return (message.replace("'source'", f"the source '{plan.source_name}'")
            .replace("'target'", f"the target '{plan.target_name}'"))


# ------------------------------------------------------------------------------------------ writing into Blender

class Added:
    """Everything a write adds (objects with their meshes, collections, actions), so that a failure removes it."""

    def __init__(self):
        self.objects, self.collections, self.actions = [], [], []

    def collection(self, name, parent):
        collection = bpy.data.collections.new(name)
        self.collections.append(collection)
        parent.children.link(collection)
        return collection

    def mesh_object(self, name, V, F, collection, origin):
        """A mesh object at ``origin`` with the world positions V stored relative to it."""
        local = np.asarray(V, dtype=np.float64) - origin
        new_objects.local_frame(local, name)  # refuses positions float32 cannot hold
        mesh = new_objects.new_mesh(name, local, np.asarray(F).reshape(-1), np.full(len(F), 3))
        obj = bpy.data.objects.new(name, mesh)
        obj.location = origin
        obj.matrix_world = Matrix.Translation(origin)  # also the world matrix now, not at the next depsgraph update
        self.objects.append(obj)
        collection.objects.link(obj)
        return obj

    def note_actions(self, *ids):
        """Remember the actions keyframe_insert made on these datablocks (objects, shape keys)."""
        for owner in ids:
            data = owner.animation_data if owner is not None else None
            if data is not None and data.action is not None and data.action not in self.actions:
                self.actions.append(data.action)

    def remove(self):
        for obj in reversed(self.objects):
            keys = obj.data.shape_keys if obj.type == "MESH" else None
            self.note_actions(obj, keys)
            new_objects.remove_object(obj)
        for collection in reversed(self.collections):
            bpy.data.collections.remove(collection)
        for action in self.actions:
            if action.users == 0:
                bpy.data.actions.remove(action)


def set_interpolation(id_data, data_path, interpolation, easing="AUTO"):
    """Give every keyframe of the F-curve ``data_path`` of ``id_data``'s action the interpolation and easing."""
    curve = id_data.animation_data.action.fcurves.find(data_path)
    for point in curve.keyframe_points:
        point.interpolation = interpolation
        point.easing = easing
    curve.update()


def keyframe_value(obj, key_block, points, plan):
    """Keyframe the shape key's value at the (u, value) ``points`` with the plan's easing; constant outside
    (Blender's default extrapolation). Two points at one frame make the value jump there instead."""
    interpolation, easing = INTERPOLATION[plan.easing]
    frames = [plan.frame(u) for u, _ in points]
    if any(f1 <= f0 for f0, f1 in zip(frames, frames[1:])):  # a ramp of no time: the last value from its frame on
        frames = [frames[-1] - 1.0, frames[-1]]
        points = [points[0], points[-1]]
        interpolation, easing = "CONSTANT", "AUTO"
    for frame, (_, value) in zip(frames, points):
        key_block.value = value
        key_block.keyframe_insert("value", frame=frame)
    set_interpolation(obj.data.shape_keys, key_block.path_from_id("value"), interpolation, easing)


def presence_switches(plan, piece):
    """[(frame, on)] keyframes that switch with the core's piece (``MorphPiece.is_present``) at the plan's whole
    frames: the first frame's state and each change; empty for a piece present throughout. Deriving them from the
    core keeps Blender's frames exactly the core's, whatever spans and ends a piece has."""
    present = morphing.piece_from_dict(piece).is_present
    span = max(plan.frame_end - plan.frame_start, 1)
    keys = []
    for frame in plan.frame_numbers:
        on = present((frame - plan.frame_start) / span)
        if not keys or keys[-1][1] != on:
            keys.append((frame, on))
    return [] if keys == [(plan.frame_start, True)] else keys


def keyframe_switch(owner, id_data, properties, keys, inverted=False):
    """Keyframe the boolean ``properties`` of ``owner`` (an object or a modifier of ``id_data``) per ``keys``
    [(frame, on)], CONSTANT interpolation; ``inverted`` for properties that hide (on: False)."""
    if not keys:
        return
    for frame, on in keys:
        for prop in properties:
            setattr(owner, prop, (not on) if inverted else on)
            owner.keyframe_insert(prop, frame=frame)
    for prop in properties:
        set_interpolation(id_data, owner.path_from_id(prop), "CONSTANT")


def write_positive(added, plan, piece, collection, origin):
    """The object of a positive piece: the morphing positive with its keys (``Target``, and ``Sphere`` on the
    sphere path), or a side's exact positive without; shown while the piece is present."""
    obj = added.mesh_object(f"{plan.name} {piece['name']}", piece["basis"], piece["faces"], collection, origin)
    if piece["key_name"]:
        u0, u1, v0, v1 = piece["ramp"]
        key = new_objects.add_shape_key(obj, piece["key_name"], piece["key"] - origin)
        keyframe_value(obj, key, [(u0, v0), (u1, v1)], plan)
        if piece.get("via") is not None:
            u0, um, u1 = piece["via_ramp"]
            via = new_objects.add_shape_key(obj, piece["via_name"], piece["via"] - origin)
            keyframe_value(obj, via, [(u0, 0.0), (um, 1.0), (u1, 0.0)], plan)
        added.note_actions(obj.data.shape_keys)
    keyframe_switch(obj, obj, ("hide_viewport", "hide_render"), presence_switches(plan, piece), inverted=True)
    added.note_actions(obj)
    return obj


def write_part(added, plan, part, collection, origin):
    """The object of a part: drawn as wire, hidden in renders, its ``Closed`` key keyframed (a paired handle's part,
    held open at its side's end, has no key)."""
    obj = added.mesh_object(f"{plan.name} {part['name']}", part["basis"], part["faces"], collection, origin)
    obj.display_type = "WIRE"
    obj.hide_render = True
    if not part["key_name"]:
        return obj
    u0, u1, v0, v1 = part["ramp"]
    closed = new_objects.add_shape_key(obj, part["key_name"], part["key"] - origin)
    keyframe_value(obj, closed, [(u0, v0), (u1, v1)], plan)
    added.note_actions(obj.data.shape_keys)
    return obj


def boolean_runs(parts):
    """The parts of one positive, in the order of their Booleans, as runs of the same operation and span (closing or
    opening parts, or paired handles' parts held open): [(role, parts)]."""
    runs = []
    for part in parts:
        if runs and runs[-1][0] == part["role"] and runs[-1][1][0].get("held", False) == part.get("held", False):
            runs[-1][1].append(part)
        else:
            runs.append((part["role"], [part]))
    return runs


def write_booleans(added, plan, positive, parts, negatives, origin):
    """The parts combined with one positive: per run of parts of the same operation (boolean_runs: a union run and a
    difference run, usually) a collection of their objects and one Exact Boolean modifier with that collection as
    its operand, on while the run's parts take part (a side's parts all share one span). One modifier per run, not
    per part: Blender's Exact solver takes a third of the time for all of a run's operands at once (couplingdown's
    nine parts, 59k faces: 36 s a frame instead of 109 s)."""
    runs = boolean_runs(parts)
    side = parts[0]["side"]
    for index, (role, members) in enumerate(runs):
        operation = "UNION" if role == "union" else "DIFFERENCE"
        held = " held" if members[0].get("held", False) else ""
        label = f"{side}{held} {role} parts" + (f" {index + 1}" if len(runs) > 2 else "")
        collection = added.collection(f"{plan.name} {label}", negatives)
        for part in members:
            write_part(added, plan, part, collection, origin)
        modifier = positive.modifiers.new(label, "BOOLEAN")
        modifier.operation = operation
        modifier.operand_type = "COLLECTION"
        modifier.collection = collection
        modifier.solver = "EXACT"
        modifier.use_self = True
        keyframe_switch(modifier, positive, ("show_viewport", "show_render"), presence_switches(plan, members[0]))
    added.note_actions(positive)


def morph_origin(pieces):
    """The one location of all the morph's objects: the bounding-box centre of every piece's positions. Blender
    stores vertices in float32, so world coordinates far from the origin would lose their precision; and every
    object sharing it keeps the float32 caps a part shares with its positive identical."""
    points = np.concatenate([np.concatenate([p["basis"], p["key"]]) for p in pieces])
    return 0.5 * points.min(axis=0) + 0.5 * points.max(axis=0)


def write_morph(plan, scene):
    """Write one plan's collection into ``scene`` (see the module's description); returns ``(collection, remove)``,
    ``remove`` a function that takes everything added away again. Raises ValueError / RuntimeError having added
    nothing."""
    pieces = plan.result["pieces"]
    added = Added()
    try:
        top = added.collection(f"{plan.name} morph", scene.collection)
        negatives = added.collection(f"{plan.name} negatives", top)
        origin = morph_origin(pieces)
        positives = {p["name"]: write_positive(added, plan, p, top, origin) for p in pieces if p["role"] == "positive"}
        parts = [p for p in pieces if p["role"] != "positive"]
        for part in parts:
            if part["positive"] not in positives:
                raise RuntimeError(f"{plan.name}: {part['name']} is combined with '{part['positive']}', which the "
                                   "morph does not have")
        for name, positive in positives.items():
            mine = [p for p in parts if p["positive"] == name]
            if mine:
                write_booleans(added, plan, positive, mine, negatives, origin)
    except BaseException:
        added.remove()
        raise
    return top, added.remove


# ------------------------------------------------------------------------------------------ mesh sequence

def ply_bytes(V, F, comment="genusmap morph frame"):
    """A binary little-endian PLY file of the triangle mesh (float32 positions, int32 indices)."""
    V = np.ascontiguousarray(V, dtype="<f4").reshape(-1, 3)
    F = np.asarray(F).reshape(-1, 3)
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"comment {comment}\n"
              f"element vertex {len(V)}\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n").encode("ascii")
    faces = np.empty(len(F), dtype=[("count", "u1"), ("vertices", "<i4", (3,))])
    faces["count"] = 3
    faces["vertices"] = F
    return header + V.tobytes() + faces.tobytes()


def write_atomically(path, write, suffix=".tmp"):
    """``write(temporary)`` writes the file under a temporary name (ending in ``suffix``) in ``path``'s folder, which
    is then renamed to ``path``: all of it or nothing, and a file there before is unchanged on failure."""
    handle, temporary = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=suffix,
                                         dir=os.path.dirname(path))
    os.close(handle)
    try:
        write(temporary)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):  # a failure's partial file (renamed away if it worked)
            os.unlink(temporary)


def write_file_atomically(path, data):
    """Write the bytes ``data`` to ``path`` (write_atomically)."""
    def write(temporary):
        with open(temporary, "wb") as stream:
            stream.write(data)

    write_atomically(path, write)


def write_sequence(folder, frames, numbers):
    """Write the frames [(V, F)] as ``folder``/frame_NNNN.ply, NNNN from ``numbers``; returns the paths and a
    function that removes them again. Files of an earlier sequence with the same numbers are replaced. Raises
    RuntimeError with the files of this run removed when one cannot be written."""
    if len(frames) != len(numbers):
        raise RuntimeError(f"{len(frames)} evaluated frames for {len(numbers)} frame numbers")
    written = []

    def remove():
        for path in written:
            if os.path.exists(path):
                os.unlink(path)

    try:
        os.makedirs(folder, exist_ok=True)
        for number, (V, F) in zip(numbers, frames):
            path = os.path.join(folder, SEQUENCE_NAME.format(number))
            write_file_atomically(path, ply_bytes(V, F, f"genusmap morph frame {number}"))
            written.append(path)
    except OSError as error:
        remove()
        raise RuntimeError(f"cannot write the mesh sequence in '{folder}': {error.strerror or error}") from error
    return written, remove


# ------------------------------------------------------------------------------------------ glTF

def gltf_exporter():
    """Blender's glTF exporter operator, its bundled add-on (io_scene_gltf2) enabled for this session if it is not
    (it is on in factory settings, but a user may have turned it off). RuntimeError if the build has none."""
    if not hasattr(bpy.types, "EXPORT_SCENE_OT_gltf"):
        import addon_utils

        addon_utils.enable("io_scene_gltf2", default_set=False)
        if not hasattr(bpy.types, "EXPORT_SCENE_OT_gltf"):
            raise RuntimeError("Blender's glTF exporter (the add-on io_scene_gltf2) is not available")
    return bpy.ops.export_scene.gltf


def layer_collection_of(layer_collection, collection):
    """The layer collection of ``collection`` under ``layer_collection`` (depth first), or None."""
    if layer_collection.collection == collection:
        return layer_collection
    for child in layer_collection.children:
        found = layer_collection_of(child, collection)
        if found is not None:
            return found
    return None


def set_frame_range(scene, start, end):
    """Set the scene's frame range (in an order that Blender's clamping of start against end cannot undo)."""
    scene.frame_end = max(scene.frame_end, start)
    scene.frame_start = start
    scene.frame_end = end


def write_gltf(path, collection, animation_name, frame_range):
    """Export the objects of ``collection`` (nested ones too) with Blender's exporter into the .glb / .gltf file
    ``path``: their meshes without modifiers (glTF cannot express the Booleans), the shape keys as morph targets,
    the keys' values sampled per frame of ``frame_range`` (start, end) into one animation ``animation_name``.

    The exporter exports the active collection over the scene's frame range: this makes ``collection`` the active
    one and ``frame_range`` the scene's for the export, and afterwards restores them, the selection, the active
    object and the current frame. The file is written under a temporary name in its folder and renamed: on failure
    (RuntimeError) no file is left, and a file there before is unchanged. Returns a function that removes the file
    again."""
    context = bpy.context
    scene, view_layer = context.scene, context.view_layer
    layer = layer_collection_of(view_layer.layer_collection, collection)
    if layer is None:
        raise RuntimeError(f"the collection '{collection.name}' is not in the view layer '{view_layer.name}'")
    export = gltf_exporter()
    extension = os.path.splitext(path)[1].lower()
    selected = [obj for obj in view_layer.objects if obj.select_get()]
    active, active_layer = view_layer.objects.active, view_layer.active_layer_collection
    frame, subframe = scene.frame_current, scene.frame_subframe
    scene_range = scene.frame_start, scene.frame_end

    def write(temporary):
        result = export(filepath=temporary, check_existing=False, export_format=GLTF_FORMATS[extension],
                        use_selection=False, use_visible=False, use_renderable=False, use_active_scene=True,
                        use_active_collection=True, use_active_collection_with_nested=True,
                        export_apply=False, export_morph=True, export_morph_normal=True, export_animations=True,
                        export_frame_range=True, export_force_sampling=True, export_current_frame=False,
                        export_nla_strips=False, export_nla_strips_merged_animation_name=animation_name,
                        export_cameras=False, export_lights=False, will_save_settings=False)
        if result != {"FINISHED"}:
            raise RuntimeError(f"Blender's glTF exporter ended with {sorted(result)}")

    try:
        view_layer.active_layer_collection = layer
        set_frame_range(scene, *frame_range)
        write_atomically(path, write, suffix=extension)
    except (RuntimeError, OSError) as error:
        raise RuntimeError(f"cannot write the glTF file '{path}': {first_line(error)}") from error
    finally:
        restore_view_state(view_layer, active_layer, selected, active)
        set_frame_range(scene, *scene_range)
        scene.frame_set(frame, subframe=subframe)

    def remove():
        if os.path.exists(path):
            os.unlink(path)

    return remove


def restore_view_state(view_layer, active_layer, selected, active):
    """Make ``active_layer`` the active collection, exactly the objects ``selected`` selected and ``active`` the
    active object again (each only if it changed)."""
    if view_layer.active_layer_collection != active_layer:
        view_layer.active_layer_collection = active_layer
    chosen = set(selected)
    for obj in view_layer.objects:
        if obj.select_get() != (obj in chosen):
            obj.select_set(obj in chosen)
    if view_layer.objects.active != active:
        view_layer.objects.active = active


def first_line(error):
    """The first line of an error's text (Blender's operator errors carry a traceback after it)."""
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__


# ------------------------------------------------------------------------------------------ all plans, reports

def write_files(plan, collection, undo):
    """Write the plan's mesh sequence and its glTF file (from ``collection``, the plan's morph in the scene), in that
    order, appending to ``undo`` a function that removes each again."""
    if plan.sequence:
        undo.append(write_sequence(plan.sequence, plan.result["frames"], plan.frame_numbers)[1])
    if plan.gltf:
        undo.append(write_gltf(plan.gltf, collection, f"{plan.name} morph", (plan.frame_start, plan.frame_end)))


def write_all(plans, scene):
    """Add every plan's collection (and write its mesh sequence and its glTF file, the latter once the collection is
    in the scene), or raise having added and written nothing."""
    for plan in plans:
        if plan.result is None:
            raise RuntimeError(f"{plan.name}: not computed yet")
    undo = []
    try:
        for plan in plans:
            collection, remove = write_morph(plan, scene)
            undo.append(remove)
            write_files(plan, collection, undo)
    except BaseException:
        for remove in reversed(undo):
            remove()
        raise
    scene.frame_set(scene.frame_current)  # show the keyframed values of the current frame


def summary_line(result, name, frame_start, frame_end, seconds=None):
    """One line for a morph: genus first → last, the pieces, the frame range, the distances of the first and last
    frames to the inputs, the time."""
    metrics = result["metrics"]
    morphing = next(p for p in result["pieces"] if p["role"] == "positive" and p["side"] == "both")
    parts = [p for p in result["pieces"] if p["role"] != "positive" and not p.get("held", False)]
    closing = sum(p["side"] == "source" for p in parts)
    opening = len(parts) - closing
    path = " through a sphere" if result.get("path") == "sphere" else ""
    paired = len(result.get("pairs", ()))
    kept = f", {plural(paired, 'handle')} kept open" if paired else ""
    text = (f"{name}: genus {metrics['source_genus']} {ARROW} {metrics['target_genus']}, a positive of "
            f"{plural(len(morphing['basis']), 'vertex', 'vertices')}{path} + {plural(len(parts), 'part')} "
            f"({closing} closing, {opening} opening){kept}, frames {frame_start}-{frame_end} ({result['easing']})")
    if "hausdorff_first" in metrics:
        last = metrics["hausdorff_last"]
        text += (f", first/last frame within {100.0 * metrics['hausdorff_first']:.2g}% / "
                 f"{'-' if last is None else f'{100.0 * last:.2g}%'} of the diagonal of source/target")
    if seconds is not None:
        text += f", {seconds:.1f} s"
    return text


def frame_warnings(result, name, numbers):
    """Warnings for evaluated frames that are not closed, manifold, one shell, or at the ends not of the inputs'
    genus."""
    metrics = result["metrics"]
    frames = metrics["frames"]
    lines = []
    for number, frame in zip(numbers, frames):
        if not (frame["closed"] and frame["manifold"] and frame["shells"] == 1):
            lines.append(("WARNING", f"{name}: frame {number} is not one closed manifold shell ("
                                     f"{plural(frame['shells'], 'shell')}, closed {frame['closed']}, manifold "
                                     f"{frame['manifold']})"))
    if frames:
        for frame, genus, which in ((frames[0], metrics["source_genus"], "first"),
                                    (frames[-1], metrics["target_genus"], "last")):
            if frame["genus"] != genus:
                lines.append(("WARNING", f"{name}: the {which} frame has genus {frame['genus']}, not {genus}"))
    return lines


def report_lines(plan):
    """The report of one baked morph: the summary line, warnings, where the mesh sequence went."""
    numbers = plan.frame_numbers if plan.sequence else [plan.frame_start, plan.frame_end]
    lines = [("INFO", summary_line(plan.result, plan.name, plan.frame_start, plan.frame_end, plan.seconds))]
    lines += frame_warnings(plan.result, plan.name, numbers)
    if plan.landmarks is not None:
        names = ", ".join(plan.landmark_names) if plan.landmark_names else ""
        lines.append(("INFO", f"{plan.name}: {plural(len(plan.landmarks), 'landmark')} matched" +
                      (f" ({names})" if names else "")))
    lines += list(plan.notes)
    pairing = plan.result["metrics"].get("pairing", {})
    if pairing.get("note"):
        lines.append(("WARNING" if pairing["warning"] else "INFO", f"{plan.name}: {pairing['note']}"))
    if plan.sequence:
        lines.append(("INFO", f"{plan.name}: wrote {plural(len(numbers), 'frame')} to {plan.sequence}"))
    if plan.gltf:
        lines.append(("INFO", f"{plan.name}: wrote the pieces with their shape keys as morph targets to {plan.gltf} "
                              "(without the Booleans, which glTF cannot express)"))
    return lines
