# SPDX-License-Identifier: GPL-3.0-or-later
"""Genus-n to genus-m morphs (Lee et al.): each mesh as a genus-0 positive minus (or plus) one genus-0 part per
handle; the positives morph through consistent sphere maps on one common mesh; the parts are pseudo negatives.

Schedule, as fractions u of the morph's time: the source's parts close (u in [0, a]), the positive morphs from the
source's to the target's (u in [a, b]), the target's parts open (u in [b, 1]); a phase with nothing to do takes no
time (how a part closes: closing_parts). A part closes by drawing its strip (the tunnel's wall between the two rims)
in to an hourglass while its rims stay on the positive: the hole narrows, the positive's own caps (which the part no
longer covers near the wall) becoming the membrane that grows in from the wall, and the part vanishes at the end of
the phase. Where the strip cannot be drawn in without crossing the part's caps (caps that bulge towards each other),
the caps are pushed out of the way; where neither works, the part vanishes at the end of the phase without narrowing
first. An opening part is the same backwards. The first and the last frame are the two decompositions' own exact
positives with their parts, open as the decompositions made them (a part's caps coincide with its positive's, and
the exact Booleans cut them away exactly): the common mesh traces the target only within the resolution, and its
chords may cross each other where the target is thin or curved, so the morphing positive takes part only strictly
between the ends.

Paired handles (core.paired_handles): a source handle and a target handle at corresponding places after
alignment (or named by the caller) are paired, as the seed pairs negatives: the hole stays open while the positive
morphs and moves and changes shape with it. Its wall is sewn into the morphing mesh (which then has one handle per
pair) rather than subtracted from it per frame, so that no in-between frame needs a Boolean; at the two ends the
pair's parts are held open on the exact positives like any part. Only the unpaired handles close and open, so a
phase with no unpaired handle takes no time. The "sphere" path pairs nothing: a round ball has no handles.

Landmarks (pairs of a source and a target vertex that must correspond) turn and warp the source positive's sphere
before the common mesh is built (native ``warp_to_landmarks``: a flow that is a bijection of the sphere by
construction), so that each landmark's source vertex and its partner become one vertex of the common mesh.

bpy-free: the add-on's Bake Morph writer and the command line both use it.
"""

import time
from dataclasses import dataclass

import numpy as np

from . import api
from . import arrays
from . import paired_handles
from . import sphere_pieces
from .closing_parts import closing, on_positive, with_free_strip
from .sphere_pieces import frame_topology
from .native import module

EASINGS = ("linear", "ease")
PATHS = ("linear", "sphere")
ALIGNMENT_SAMPLES = 1500
ALIGNMENT_ITERATIONS = 12
RESOLUTION_MIN = 1e-5
PAIR_MAX_GAP = 0.03  # paired handles whose morphing mesh ends further than this (of the diagonal) off the target
# near the rims are not paired (paired_handles.onto_target_rims: what is left where the rims' images stray)


@dataclass
class MorphPiece:
    """One mesh of the morph: ``basis`` and the shape key ``key`` blended by ``value(u)`` (and on the sphere path the
    morphing positive's second key ``via``, by ``via_value(u)``)."""

    name: str
    role: str  # "positive", or the Boolean of a part: "difference" or "union"
    side: str  # "both" (the morphing positive); a part or positive of the "source" (closing) or "target" (opening)
    faces: np.ndarray  # (m,3) int32
    basis: np.ndarray  # (n,3) float64: the morphing positive's source shape, an exact positive, a part's open shape
    key: np.ndarray  # (n,3) float64: the morphing positive's target shape, a part's closed one (exact positive: basis)
    key_name: str  # "Target", "Closed", or "" for an exact positive (no shape key)
    ramp: tuple  # (u0, u1, v0, v1): the key's value goes from v0 at u0 to v1 at u1 (constant outside)
    present: tuple  # (u0, u1): the span it takes part in (ends included or not: see is_present)
    waist: float = 1.0  # a part's strip when closed, as a fraction of its open size (1: it vanishes open)
    caps_pushed: bool = False  # a part's caps move out of the way as it closes
    positive: str = ""  # a part: the name of the positive piece it is united with or subtracted from
    via: np.ndarray = None  # the morphing positive on the "sphere" path: a round ball it passes through
    via_name: str = ""  # "Sphere"
    via_ramp: tuple = ()  # (u0, um, u1): the via key's value rises from 0 at u0 to 1 at um and falls to 0 at u1
    held: bool = False  # a paired handle's part: open as its decomposition made it over its whole span, ends included

    def value(self, u, easing="linear"):
        u0, u1, v0, v1 = self.ramp
        return v0 + (v1 - v0) * ramp_weight(u, u0, u1, easing)

    def via_value(self, u, easing="linear"):
        if not self.via_ramp:
            return 0.0
        u0, um, u1 = self.via_ramp
        return ramp_weight(u, u0, um, easing) if u <= um else 1.0 - ramp_weight(u, um, u1, easing)

    def positions(self, u, easing="linear"):
        out = self.basis + self.value(u, easing) * (self.key - self.basis)
        if self.via is not None:
            out = out + self.via_value(u, easing) * (self.via - self.basis)
        return out

    def is_present(self, u):
        """Whether the piece is part of the morph at time u: a part while open or closing (a source part before u1,
        a target part after u0); the source's exact positive up to u1, the target's from u0, the morphing positive
        strictly between."""
        u0, u1 = self.present
        if self.held:
            return u0 <= u <= u1
        if self.role == "positive":
            if self.side == "source":
                return u <= u1
            if self.side == "target":
                return u >= u0
            return u0 < u < u1
        if self.side == "source":
            return u0 <= u < u1
        return u0 < u <= u1


def ramp_weight(u, u0, u1, easing):
    """0 before u0, 1 after u1, linear or sine in/out between (Blender's LINEAR and SINE EASE_IN_OUT keyframes)."""
    if u1 <= u0:
        w = 1.0 if u >= u1 else 0.0
    else:
        w = min(1.0, max(0.0, (u - u0) / (u1 - u0)))
    if easing == "ease":
        w = 0.5 - 0.5 * np.cos(np.pi * w)
    return w


def phases(source_parts, target_parts):
    """(a, b): the source's parts close over [0, a], the positive morphs over [a, b], the target's open over [b, 1]."""
    share = 0.25
    a = share if source_parts else 0.0
    b = 1.0 - share if target_parts else 1.0
    return a, b


def part_pieces(removal, side, a, b, label, paired=()):
    """The closing (side "source") or opening (side "target") parts of one decomposition as MorphPieces: open, the
    part as the decomposition made it; closed, as ``closing`` draws it in; in the order of their Booleans. A part
    in ``paired`` (indices) is held open instead, at its side's end (its handle is in the morphing mesh between)."""
    pieces = []
    for index, ((PV, PF), kind) in enumerate(zip(removal["negatives"], removal["kinds"])):
        if index in paired:
            span = (0.0, a) if side == "source" else (b, 1.0)
            pieces.append(MorphPiece(f"{label} part {index + 1}", kind, side, PF, PV, PV, "", (0.0, 0.0, 0.0, 0.0),
                                     span, positive=f"{label} positive", held=True))
            continue
        fixed, cap = on_positive(PV, PF, removal["positive"])
        PV, PF, fixed, cap = with_free_strip(PV, PF, fixed, cap)
        closed, waist, pushed = closing(PV, PF, fixed, cap, removal["positive"], kind == "union")
        if side == "source":
            ramp, present = (0.0, a, 0.0, 1.0), (0.0, a)
        else:
            ramp, present = (b, 1.0, 1.0, 0.0), (b, 1.0)
        pieces.append(MorphPiece(f"{label} part {index + 1}", kind, side, PF, PV, closed, "Closed", ramp, present,
                                 waist, pushed, f"{label} positive"))
    return [pieces[k] for k in boolean_order(removal)]


def boolean_order(removal):
    """The decomposition's parts (indices) in the order of their Booleans, as the decomposition applies them."""
    return [int(k) for k in removal["boolean_order"]]


def held_open(removal, held):
    """The decomposition's positive with only the ``held`` parts (indices) combined with it: what the morphing mesh
    with paired handles ends as, where the side's other handles are closed."""
    OV, OF = removal["positive"]
    steps = [(np.ascontiguousarray(removal["negatives"][k][0]), np.ascontiguousarray(removal["negatives"][k][1]),
              removal["kinds"][k] == "union") for k in boolean_order(removal) if k in held]
    out = module().solid_combination(np.ascontiguousarray(OV), np.ascontiguousarray(OF), steps)
    if not out["ok"]:
        raise ValueError(f"the target with only its paired handles cannot be built: {out['error']}")
    return np.asarray(out["V"]).reshape(-1, 3), np.asarray(out["F"], dtype=np.int32).reshape(-1, 3)


def mapped_surface(piece):
    """(V, F, sphere positions) of a piece, one sphere row per row of V: the sphere map's own numbering where its
    repair renumbered the piece's vertices."""
    sphere = piece.sphere
    if sphere["input_numbering"]:
        return piece.vertices, np.ascontiguousarray(sphere["faces"], dtype=np.int32), sphere["positions"]
    return (np.ascontiguousarray(piece.vertices[sphere["vertex_origin"]]),
            np.ascontiguousarray(sphere["faces"], dtype=np.int32), sphere["positions"])


def positive_rows(result, piece, vertex_count):
    """Per input vertex, its row in the positive's ``mapped_surface`` (-1: not on the positive: on a handle's wall,
    which a part carries, or merged away by a repair)."""
    origin = np.asarray(result["removal"]["positive_origin"])
    vertex_origin = np.asarray(piece.sphere["vertex_origin"])
    rows = np.full(vertex_count, -1, dtype=np.int64)
    on_input = origin[vertex_origin]
    keep = on_input >= 0
    rows[on_input[keep]] = np.flatnonzero(keep)
    return rows


def landmark_rows(landmarks, decomposed, counts):
    """The landmark pairs (input vertices of source and target) as rows of the two positives' mapped surfaces."""
    rows = [positive_rows(result, pieces[0], n) for (result, pieces), n in zip(decomposed, counts)]
    out = np.stack([rows[0][landmarks[:, 0]], rows[1][landmarks[:, 1]]], axis=1)
    for i, side in np.argwhere(out < 0):
        name = ("source", "target")[side]
        raise ValueError(f"landmark {i}: {name} vertex {int(landmarks[i, side])} lies on the wall of a handle the "
                         f"morph {'closes' if side == 0 else 'opens'} (a part, not the positive); pick a vertex off "
                         "the tunnel's wall")
    return np.ascontiguousarray(out, dtype=np.int32)


def landmark_check(landmarks, rows, correspondence, morphing_mesh, target, diag):
    """Per landmark, the morphing mesh's vertex that is the source's landmark vertex and how far its target position
    lies from the target's landmark vertex, over the target's diagonal."""
    _, _, T, origin = morphing_mesh
    source_vertex = np.asarray(correspondence["source_vertex"])
    common = np.full(int(source_vertex.max()) + 1, -1, dtype=np.int64)
    on_source = source_vertex >= 0
    common[source_vertex[on_source]] = np.flatnonzero(on_source)
    mine = np.full(len(source_vertex), -1, dtype=np.int64)
    mine[origin[origin >= 0]] = np.flatnonzero(origin >= 0)
    vertices = mine[common[rows[:, 0]]]
    moved = T[vertices]
    errors = np.linalg.norm(moved - target[landmarks[:, 1]], axis=1) / diag
    return {"count": len(landmarks), "vertices": vertices, "errors": errors,
            "max_error": float(errors.max()) if len(errors) else 0.0}


def single_shell(result, name):
    sphere = result["spheres"][0]
    if len(sphere["components"]) != 1:
        raise ValueError(f"'{name}' has {len(sphere['components'])} separate shells; a morph needs one closed shell "
                         "on each side (separate the pieces and morph them one by one)")


def surface_frame(V, F):
    """Area centre and the radius of the sphere of the same area."""
    centre, root_area = paired_handles.surface_frame(V, F)
    return centre, root_area / np.sqrt(4.0 * np.pi)


def ball(sphere, source, target, faces):
    """The common mesh as a round ball between the two shapes: centred half-way, of their mean radius (by area), the
    sphere turned so that each vertex lies as nearly as it can in its direction from both shapes' centres."""
    (cs, rs), (ct, rt) = surface_frame(source, faces), surface_frame(target, faces)
    ds = source - cs
    dt = target - ct
    d = np.concatenate([ds / np.maximum(np.linalg.norm(ds, axis=1), 1e-300)[:, None],
                        dt / np.maximum(np.linalg.norm(dt, axis=1), 1e-300)[:, None]])
    turn = paired_handles.kabsch(np.concatenate([sphere, sphere]), d)
    return 0.5 * (cs + ct) + 0.5 * (rs + rt) * sphere @ turn.T


def positive_pieces(morphing_mesh, sphere, exact, a, b, path):
    """The morphing positive (the common mesh (F, S, T) with its source and target positions, or with paired
    handles the common mesh with their strips sewn in (core.paired_handles); morphing over (a, b), on the
    "sphere" path through a round ball half-way) and each side's own positive (exact, no shape key), present at
    the side's end and while its parts close or open, with which the parts are combined: the common mesh traces the
    source exactly but the target only within the resolution, the Booleans need the caps the parts share with the
    positive exactly, and an end frame should be its input itself."""
    F, source, target = morphing_mesh
    morphing = MorphPiece("positive", "positive", "both", F, source, target, "Target", (a, b, 0.0, 1.0), (a, b))
    if path == "sphere":
        middle = 0.5 * (a + b)
        morphing.ramp = (middle, b, 0.0, 1.0)
        morphing.via, morphing.via_name, morphing.via_ramp = ball(sphere, source, target, F), "Sphere", (a, middle, b)
    pieces = [morphing]
    for side, (V, F) in zip(("source", "target"), exact):
        span = (0.0, a) if side == "source" else (b, 1.0)
        pieces.append(MorphPiece(f"{side} positive", "positive", side, F, V, V, "", (0.0, 0.0, 0.0, 0.0), span))
    return pieces


def hole_pairs(request, decomposed, source, target):
    """The pairing ``morph`` was asked for: "auto", "none", or [(source part, target part)] from (k,2) vertex pairs,
    each vertex standing for the part of its side nearest it."""
    if request is None or (isinstance(request, str) and request == "auto"):
        return "auto"
    if isinstance(request, str):
        if request != "none":
            raise ValueError(f"pairs must be None, 'auto', 'none' or (k,2) vertex pairs, not '{request}'")
        return "none"
    arr = arrays.index_array(request, 2, "pairs")
    out = []
    for side, (name, V) in enumerate((("source", source), ("target", target))):
        parts = decomposed[side][0]["removal"]["negatives"]
        column = arr[:, side]
        bad = np.flatnonzero((column < 0) | (column >= len(V)))
        if len(bad):
            raise ValueError(f"hole pair {int(bad[0])}: {name} vertex {int(column[bad[0]])} is out of range (the "
                             f"{name} has {len(V)} vertices)")
        if len(arr) and not parts:
            raise ValueError(f"hole pairs: the {name} has no handles to pair")
        nearest = [int(np.argmin([np.linalg.norm(PV - V[v], axis=1).min() for PV, _ in parts])) if parts else -1
                   for v in column.tolist()]
        values, counts = np.unique(nearest, return_counts=True)
        if (counts > 1).any():
            raise ValueError(f"hole pairs: two pairs name the same {name} handle ({int(values[counts > 1][0]) + 1})")
        out.append(nearest)
    return list(zip(out[0], out[1]))


def paired_correspondence(decomposed, alignment, rows, resolution, request):
    """The positives' common mesh and the morphing mesh with the requested handles paired: (correspondence, (F, S, T,
    origin), pairs, note, gap). Pairing that cannot be built (a rim that does not fit, landmarks the warp or the common
    mesh refuse, a sewn mesh that is not one closed manifold shell of one handle per pair) falls back to none, and so
    does an automatic pairing whose morphing mesh ends more than PAIR_MAX_GAP of the ``target``'s diagonal off it (pairs
    the caller named are kept then), ``note`` saying why; ``gap``: that distance (None unpaired), from the target with
    only the paired handles (held_open: the target's other handles are closed then)."""
    (rs, ps), (rt, pt) = decomposed
    turn = np.asarray(alignment["shape_turn"])
    pairs, note = ([], "") if request == "none" else paired_handles.plan_pairs(decomposed, turn, request)
    if pairs:
        try:
            maps = [paired_handles.side_maps(pairs, pieces, side, mapped_surface)
                    for side, (_, pieces) in enumerate(decomposed)]
            frames = [paired_handles.surface_frame(*r["removal"]["positive"]) for r in (rs, rt)]
            landmarks = paired_handles.pair_landmarks(pairs, maps, turn, frames)
            taken = [set(rows[:, 0].tolist()), set(rows[:, 1].tolist())]
            extra = [(a, b) for positive_rows, _, _ in landmarks for a, b in positive_rows.tolist()
                     if a not in taken[0] and b not in taken[1]]
            both = np.concatenate([rows, np.array(extra, dtype=np.int32).reshape(-1, 2)]).astype(np.int32)
            corr = module().morph_correspondence(*maps[0]["map"], *maps[1]["map"], alignment["rotation"],
                                                 resolution, -1, both, paired_handles.rim_rows(maps, pairs))
            if not corr["bijective"]:
                raise ValueError("the common mesh with the handles' landmarks is not a bijection of the sphere")
            mesh = paired_handles.sewn_positive(corr, maps, pairs, landmarks, resolution)
            shape = frame_topology(mesh[1], mesh[0])
            if not (shape["closed"] and shape["manifold"] and shape["shells"] == 1 and
                    shape["genus"] == len(pairs)):
                raise ValueError(f"the sewn mesh is not one closed manifold shell of genus {len(pairs)} ({shape})")
            end = held_open(rt["removal"], {p["target"] for p in pairs})
            gap = relative_hausdorff(mesh[2], mesh[0], *end, samples=100)
            if gap > PAIR_MAX_GAP:
                why = (f"the morphing mesh would end {100 * gap:.1f}% of the diagonal off the target near the paired "
                       f"rims (more than {100 * PAIR_MAX_GAP:.0f}%)")
                if isinstance(request, str):
                    raise ValueError(why)
                note = f"paired as asked, but {why}; the last frame is the target itself"
            return corr, mesh, pairs, note, gap
        except (ValueError, RuntimeError) as error:  # the native steps' refusals: a failed pairing is no failed morph
            note = f"the handles were not paired: {error}"
            pairs = []
    A, B = mapped_surface(ps[0]), mapped_surface(pt[0])
    corr = module().morph_correspondence(*A, *B, alignment["rotation"], resolution, -1, rows)
    S = np.ascontiguousarray(corr["source"]).reshape(-1, 3)
    mesh = (np.ascontiguousarray(corr["faces"], dtype=np.int32).reshape(-1, 3), S,
            np.ascontiguousarray(corr["target"]).reshape(-1, 3), np.arange(len(S)))
    return corr, mesh, pairs, note, None


def evaluate_frame(pieces, u, easing):
    """The morph at time u: the positive present then, with the parts present united or subtracted in order (CGAL
    corefinement). Returns (V, F) or raises RuntimeError."""
    positive = next(p for p in pieces if p.role == "positive" and p.is_present(u))
    PV, PF = np.ascontiguousarray(positive.positions(u, easing)), positive.faces
    parts = [p for p in pieces if p.role != "positive" and p.is_present(u)]  # in the order of their Booleans
    if not parts:
        return PV, np.ascontiguousarray(PF)
    steps = [(np.ascontiguousarray(p.positions(u, easing)), p.faces, p.role == "union") for p in parts]
    out = module().solid_combination(PV, PF, steps)
    if not out["ok"]:
        raise RuntimeError(f"the Booleans of the morph at u = {u:.3f} failed: {out['error']}")
    return np.asarray(out["V"]).reshape(-1, 3), np.asarray(out["F"], dtype=np.int32).reshape(-1, 3)


def face_diagonal(V, F):
    """The bounding-box diagonal of the vertices the faces F use (a vertex no face uses, left out whatever its
    coordinates, sets no scale)."""
    used = V[np.unique(F)]
    return float(np.linalg.norm(used.max(axis=0) - used.min(axis=0)))


def relative_hausdorff(VA, FA, VB, FB, samples=200):
    """Symmetric Hausdorff distance over the bounding-box diagonal of (VB, FB) (face_diagonal), sampled ``samples`` to
    a diagonal."""
    diag = face_diagonal(VB, FB)
    return module().hausdorff_distance(np.ascontiguousarray(VA), FA, np.ascontiguousarray(VB), FB,
                                       diag / samples) / diag


def morph(source, target, frames=5, resolution=0.001, easing="linear", path="linear", progress=None,
          landmarks=None, pairs=None):
    """Morph a closed mesh of genus n into one of genus m (Lee et al.), as pieces with shape keys and as frames with
    the Booleans applied.

    ``source`` and ``target`` are ``(V, F)`` pairs, each one closed orientable shell. Both are decomposed
    (``genus_n_sphere``: a genus-0 positive and one genus-0 part per handle, every sphere map certified); the two
    positives' spheres are aligned (the rotation that best pairs the two shapes, centred and scaled, from their own
    orientation and from their principal axes) and resampled onto one common mesh: the source positive's triangles
    with the target's vertices inserted and refined until the target positions trace the target within
    ``resolution`` times its bounding-box diagonal. The source's handles close first (each part's strip drawn in,
    see the module's notes), then the positive morphs, then the target's handles open; ``easing`` ("linear" or
    "ease": sine in/out per phase); ``path``: "linear" (every vertex on a straight line) or "sphere" (the positive
    inflates into a round ball half-way and deflates into the target: shapes far apart in pose or size do not pass
    through a collapsed in-between). ``landmarks``: an optional (k,2) array of (source vertex, target vertex) pairs
    that must correspond: the source's sphere is turned and warped (the flow of a smooth field, a bijection of
    the sphere by construction) so that each source landmark's vertex morphs exactly onto its target vertex; the
    vertices must lie on the positives (not on the wall of a handle's tunnel). ``pairs``: None or "auto" (pair
    handles at corresponding places after alignment, see paired_handles), "none", or a (k,2) array of (source
    vertex, target vertex), each pair naming the two handles nearest its vertices.

    Returns a dict: ``pieces``, in the order of their Booleans after the positives (per piece ``name, role``
    ("positive", "difference" or "union"), ``side``, ``faces`` (m,3), ``basis`` and ``key`` (n,3) positions and
    ``key_name`` ("Target", "Closed", or "" for no key), ``ramp`` (u0, u1, v0, v1: the key's value v0 at u0 to v1 at
    u1), ``present`` (see ``MorphPiece.is_present``), ``waist`` (a part's strip when closed over its open size; 1:
    it does not narrow but vanishes open), ``caps_pushed`` and ``positive`` (a part: the positive piece it is
    combined with), ``held``). The first piece is the morphing positive (side "both": the common mesh, with the
    paired handles' walls sewn in; ``key`` its target
    shape; on the sphere path also ``via`` (the ball), ``via_name`` ("Sphere") and ``via_ramp`` (u0, um, u1: its
    value 0 at u0, 1 at um, 0 at u1), present strictly inside its span); then each side's own exact positive
    (side "source" or "target", present at its end and while its parts are), which each part names. ``positives``:
    the two decompositions' own positives (V, F); ``phases`` (a, b); ``times`` the u of each evaluated frame
    (``frames`` evenly spread, 0 for none) and ``frames`` their ``(V, F)`` with the Booleans applied (CGAL
    corefinement); ``pairs``: [(source part, target part)] paired (their parts ``held``: open at their side's end,
    no key); ``metrics`` (``hausdorff_first`` and ``hausdorff_last``: of the first and last frame to source and
    target over their diagonals, ``hausdorff_last`` None when the one frame is the source; ``source_genus,
    target_genus``; per frame ``genus, shells, closed, manifold``;
    ``correspondence``: the alignment's residual and start and the common mesh's vertices, insertions,
    refinements and certificate; ``landmarks``: ``count``, per landmark the morphing mesh's ``vertices`` and
    ``errors`` (its end position from the target's landmark vertex over the target's diagonal), ``max_error``,
    and the warp's ``steps``, ``largest_move`` (radians) and ``worst_inverse`` (its inverse's error at the
    landmarks)); ``pairs`` (per pair ``source``, ``target``, ``cost``)
    and ``pairing`` (``mode``, ``note``: why nothing was paired where it could have been, ``warning``: whether the
    note reports a pairing undone or kept off the target (not the sphere path's), and with pairs
    ``target_gap``: the morphing mesh's target shape from the target with only its paired handles open, over its
    diagonal, and ``rims_carried``: of the paired rims, how many the correspondence carries onto their partners
    whole (see paired_handles.onto_target_rims)); ``timings``.
    ``progress(fraction, stage)`` may return False to cancel (``Cancelled``). Raises ValueError for bad arrays, open
    or non-orientable meshes, more than one shell or landmarks that cannot be met; RuntimeError when a
    decomposition or a frame's Booleans fail.
    """
    timings = {}
    frames = arrays.int_option("frames", frames, 0, 10_000)
    resolution = arrays.float_option("resolution", resolution, RESOLUTION_MIN, 0.1)
    easing = arrays.choice_option("easing", easing, EASINGS)
    path = arrays.choice_option("path", path, PATHS)
    if progress is not None and not callable(progress):
        raise ValueError("progress must be callable (fraction, stage) -> bool")

    def report(fraction, stage):
        if progress is not None and progress(fraction, stage) is False:
            raise api.Cancelled("morph was cancelled")

    def part(start, share):
        if progress is None:
            return None
        return lambda fraction, stage: progress(start + share * fraction, stage)

    (VS, FS), (VT, FT) = [(arrays.positions(V), arrays.faces(F)) for V, F in (source, target)]
    landmarks = np.zeros((0, 2), dtype=np.int32) if landmarks is None else landmark_pairs(landmarks, len(VS), len(VT))
    clock = time.perf_counter()
    decomposed = []
    for index, (name, V, F) in enumerate((("source", VS, FS), ("target", VT, FT))):
        # a morph's frames are solids: a mesh with holes is refused, not closed
        result, pieces = sphere_pieces.genus_n_pieces(V, F, name, progress=part(0.35 * index, 0.35), holes="refuse")
        single_shell(result, name)
        decomposed.append((result, pieces))
    timings["decomposition"] = time.perf_counter() - clock
    requested = hole_pairs(pairs, decomposed, VS, VT)

    report(0.7, "correspondence")
    clock = time.perf_counter()
    (rs, ps), (rt, pt) = decomposed
    A, B = mapped_surface(ps[0]), mapped_surface(pt[0])
    rows = landmark_rows(landmarks, decomposed, (len(VS), len(VT)))
    alignment = module().sphere_alignment(*A, *B, ALIGNMENT_SAMPLES, ALIGNMENT_ITERATIONS)
    request = "none" if path == "sphere" else requested
    corr, mesh, paired, pairing_note, gap = paired_correspondence(decomposed, alignment, rows, resolution, request)
    if path == "sphere" and requested != "none" and rs["removal"]["negatives"] and rt["removal"]["negatives"]:
        pairing_note = "the sphere path passes through a ball, which has no handles: every handle closes and opens"
    timings["correspondence"] = time.perf_counter() - clock
    if not corr["bijective"]:
        raise RuntimeError("the common mesh of the two positives is not a bijection of the sphere")

    held = [{p["source"] for p in paired}, {p["target"] for p in paired}]
    a, b = phases([k for k in range(len(rs["removal"]["negatives"])) if k not in held[0]],
                  [k for k in range(len(rt["removal"]["negatives"])) if k not in held[1]])
    exact_positives = [(A[0], A[1]), (B[0], B[1])]
    sphere = np.ascontiguousarray(corr["sphere"]).reshape(-1, 3)
    pieces = positive_pieces(mesh[:3], sphere, exact_positives, a, b, path)
    clock = time.perf_counter()
    pieces += part_pieces(rs["removal"], "source", a, b, "source", held[0])
    pieces += part_pieces(rt["removal"], "target", a, b, "target", held[1])
    timings["parts"] = time.perf_counter() - clock

    clock = time.perf_counter()
    times = list(np.linspace(0.0, 1.0, frames)) if frames > 1 else ([0.0] if frames == 1 else [])
    evaluated, per_frame = [], []
    for k, u in enumerate(times):
        report(0.8 + 0.2 * k / max(1, len(times)), "frames")
        V, F = evaluate_frame(pieces, u, easing)
        evaluated.append((V, F))
        per_frame.append(frame_topology(V, F))
    timings["frames"] = time.perf_counter() - clock

    metrics = {"source_genus": int(rs["removal"]["genus"]), "target_genus": int(rt["removal"]["genus"]),
               "frames": per_frame,
               "correspondence": {key: corr[key] for key in ("inserted", "merged", "skipped", "edge_splits", "flips",
                                                             "refined", "bijective", "min_det", "area_sum")}}
    metrics["correspondence"].update({key: alignment[key] for key in ("residual", "start")})
    metrics["correspondence"]["vertices"] = len(pieces[0].basis)
    metrics["pairs"] = [{"source": p["source"], "target": p["target"], "cost": p["cost"]} for p in paired]
    metrics["pairing"] = {"mode": requested if isinstance(requested, str) else "given", "note": pairing_note,
                          "warning": bool(pairing_note) and path != "sphere"}
    if paired:
        metrics["pairing"]["target_gap"] = gap
        metrics["pairing"]["rims_carried"] = sum(not why for why in corr["landmark_warp"]["rims_skipped"])
    diag = face_diagonal(VT, FT)
    metrics["landmarks"] = landmark_check(landmarks, rows, corr, mesh, VT, diag)
    metrics["landmarks"].update({key: corr["landmark_warp"][key] for key in ("steps", "largest_move", "worst_inverse")})
    if evaluated:
        clock = time.perf_counter()
        metrics["hausdorff_first"] = relative_hausdorff(*evaluated[0], VS, FS)
        # one frame is the source only: no frame is the target's
        metrics["hausdorff_last"] = relative_hausdorff(*evaluated[-1], VT, FT) if times[-1] == 1.0 else None
        timings["hausdorff"] = time.perf_counter() - clock
    report(1.0, "done")
    return {"pieces": [piece_dict(p) for p in pieces], "phases": (a, b), "times": times, "frames": evaluated,
            "pairs": [(p["source"], p["target"]) for p in paired],
            "metrics": metrics, "timings": timings, "easing": easing, "path": path, "positives": exact_positives}


def landmark_pairs(landmarks, source_count, target_count):
    """(k,2) int32 (source vertex, target vertex) pairs, each vertex in range and used once on its side."""
    arr = arrays.index_array(landmarks, 2, "landmarks")
    for side, (name, count) in enumerate((("source", source_count), ("target", target_count))):
        column = arr[:, side]
        bad = np.flatnonzero((column < 0) | (column >= count))
        if len(bad):
            raise ValueError(f"landmark {int(bad[0])}: {name} vertex {int(column[bad[0]])} is out of range (the "
                             f"{name} has {count} vertices)")
        values, counts = np.unique(column, return_counts=True)
        if (counts > 1).any():
            vertex = int(values[np.argmax(counts > 1)])
            raise ValueError(f"landmarks: {name} vertex {vertex} is used by more than one landmark")
    return arr


def frame_at(result, u):
    """The morph of a ``morph`` result at time u in [0, 1] as (V, F), the Booleans applied (CGAL corefinement)."""
    u = arrays.float_option("u", u, 0.0, 1.0)
    pieces = [piece_from_dict(d) for d in result["pieces"]]
    return evaluate_frame(pieces, u, result["easing"])


def piece_dict(piece):
    return {"name": piece.name, "role": piece.role, "side": piece.side, "faces": piece.faces, "basis": piece.basis,
            "key": piece.key, "key_name": piece.key_name, "ramp": piece.ramp, "present": piece.present,
            "waist": piece.waist, "caps_pushed": piece.caps_pushed, "positive": piece.positive, "via": piece.via,
            "via_name": piece.via_name, "via_ramp": piece.via_ramp, "held": piece.held}


def piece_from_dict(d):
    return MorphPiece(d["name"], d["role"], d["side"], d["faces"], d["basis"], d["key"], d["key_name"],
                      tuple(d["ramp"]), tuple(d["present"]), d.get("waist", 1.0), d.get("caps_pushed", False),
                      d.get("positive", ""), d.get("via"), d.get("via_name", ""), tuple(d.get("via_ramp", ())),
                      d.get("held", False))
