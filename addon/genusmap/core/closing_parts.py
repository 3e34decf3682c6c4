# SPDX-License-Identifier: GPL-3.0-or-later
"""How a handle's part closes during a morph (core.morph): its strip (the tunnel's wall between the part's two rims)
drawn in to an hourglass around the tunnel's axis while the rims stay on the positive, the caps staying or pushed
out of the strip's way; the narrowest waist at which the part does not intersect itself. A difference part whose
strip cannot be drawn in (caps that bulge towards each other) is squeezed whole instead, by one affine map towards
its axis and out along it, its caps leaving the solid: the hole narrows to a needle all the same.

A part and its positive share the part's caps exactly (the decomposition gives them the same coordinates), so the
caps are told by position; the rest of the part is its strip. bpy-free.
"""

import numpy as np

from .native import module
from .sphere_pieces import frame_topology

PART_WAISTS = (0.02, 0.1, 0.3, 0.6)  # a closed part's strip, as a fraction of its open size (narrowest that fits)
PART_RINGS = 8  # levels of the strip coordinate whose centres a closing strip is drawn towards
PART_PROFILES = (1, 4)  # powers of the drawing-in profile along the strip (see drawn_in)


def matching_rows(A, B):
    """Per row of B, the last row of A equal to it (exact values), or -1 where none is."""
    A, B = np.asarray(A), np.asarray(B)
    if len(A) == 0 or len(B) == 0:
        return np.full(len(B), -1, dtype=np.int64)
    _, first, inverse = np.unique(np.concatenate([A[::-1], B]), axis=0, return_index=True, return_inverse=True)
    found = first[np.ravel(inverse)[len(A):]]
    return np.where(found < len(A), len(A) - 1 - found, -1)


def on_positive(PV, PF, positive):
    """Which vertices of a part are vertices of the positive too (its caps' and rims'), and which faces are the
    positive's faces (its caps), both by exact position: the decomposition gives caps the same coordinates in both."""
    OV, OF = positive
    shared = matching_rows(OV, PV)
    PF = np.asarray(PF, dtype=np.int64).reshape(-1, 3)
    corners = shared[PF]
    cap = (corners >= 0).all(axis=1) & (matching_rows(np.sort(np.asarray(OF).reshape(-1, 3), axis=1),
                                                      np.sort(corners, axis=1)) >= 0)
    return shared >= 0, cap


def with_free_strip(PV, PF, fixed, cap):
    """The part with a vertex inside every strip face whose corners are all fixed (on the positive), so that every
    strip face has a corner free to move: (V, F, fixed, cap)."""
    split = np.flatnonzero(~cap & fixed[PF].all(axis=1))
    if len(split) == 0:
        return PV, PF, fixed, cap
    centres = PV[PF[split]].mean(axis=1)
    new = np.arange(len(PV), len(PV) + len(split))
    kept = np.delete(PF, split, axis=0)
    a, b, c = PF[split, 0], PF[split, 1], PF[split, 2]
    fans = np.concatenate([np.stack([a, b, new], 1), np.stack([b, c, new], 1), np.stack([c, a, new], 1)])
    return (np.concatenate([PV, centres]), np.concatenate([kept, fans]).astype(np.int32),
            np.concatenate([fixed, np.zeros(len(split), dtype=bool)]),
            np.concatenate([np.delete(cap, split), np.zeros(3 * len(split), dtype=bool)]))


def strip_coordinate(V, F, fixed, cap):
    """A harmonic coordinate along the strip: 0 on one rim, 1 on the other (uniform weights, Jacobi iterations: a
    strip has a few hundred vertices). None unless the strip's fixed vertices form exactly two rims."""
    strip = F[~cap]
    edges = face_edges(strip)
    rim_edges = edges[fixed[edges].all(axis=1)]
    label = np.arange(len(V))
    for _ in range(len(V)):  # components of the rim-edge graph by label propagation
        lo = np.minimum(label[rim_edges[:, 0]], label[rim_edges[:, 1]])
        changed = (label[rim_edges[:, 0]] != lo) | (label[rim_edges[:, 1]] != lo)
        label[rim_edges[:, 0]] = np.minimum(label[rim_edges[:, 0]], lo)
        label[rim_edges[:, 1]] = np.minimum(label[rim_edges[:, 1]], lo)
        if not changed.any():
            break
    rim_vertices = np.unique(strip[fixed[strip]])
    rims = np.unique(label[rim_vertices])
    if len(rims) != 2:
        return None
    phi = np.full(len(V), 0.5)
    phi[rim_vertices] = (label[rim_vertices] == rims[1]).astype(float)
    free = ~fixed
    both = np.concatenate([edges, edges[:, ::-1]])
    degree = np.bincount(both[:, 0], minlength=len(V)).astype(float)
    for _ in range(2000):
        total = np.bincount(both[:, 0], weights=phi[both[:, 1]], minlength=len(V))
        new = np.where(free & (degree > 0), total / np.maximum(degree, 1.0), phi)
        if np.abs(new - phi).max() < 1e-6:
            phi = new
            break
        phi = new
    return phi


def face_components(F):
    """Component label per face (faces joined through shared vertices), by label propagation over the faces."""
    label = np.arange(len(F))
    vertex_label = np.full(F.max() + 1 if len(F) else 0, len(F))
    while True:
        np.minimum.at(vertex_label, F.ravel(), np.repeat(label, 3))
        new = vertex_label[F].min(axis=1)
        if np.array_equal(new, label):
            return label
        label = new


def face_edges(F):
    """The three edges of every face, (3m, 2)."""
    return np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])


def rims_of(V, F, fixed, cap, phi):
    """The strip's two rims (vertex arrays, the rim at phi = 0 first) and their centres, or None unless both have
    vertices."""
    strip = F[~cap]
    rim = np.unique(strip[fixed[strip]])
    rims = (rim[phi[rim] < 0.5], rim[phi[rim] >= 0.5])
    if min(len(r) for r in rims) == 0:
        return None
    return rims, [V[r].mean(axis=0) for r in rims]


def caps_pushed_out(V, F, fixed, cap, phi):
    """The part's cap vertices moved out of the slab between the caps, along the line between the rims' centres: a
    cap's part that bulges towards the other cap is mirrored outwards, and every cap vertex is pushed out by a dome
    from 0 at its rim to a quarter of the rims' distance at the axis. The rims stay. Returns the new positions, or
    None unless the caps are two pieces, one on each rim."""
    out = V.copy()
    found = rims_of(V, F, fixed, cap, phi)
    if found is None:
        return None
    rims, centre = found
    on_rim = np.zeros(len(V), dtype=bool)
    on_rim[np.concatenate(rims)] = True
    gap = np.linalg.norm(centre[1] - centre[0])
    caps = F[cap]
    label = face_components(caps)
    if not gap > 0.0 or len(np.unique(label)) != 2:
        return None
    inward = ((centre[1] - centre[0]) / gap, (centre[0] - centre[1]) / gap)
    for piece in np.unique(label):
        vertices = np.unique(caps[label == piece])
        touching = vertices[on_rim[vertices]]
        if len(touching) == 0:
            return None
        side = int(np.round(phi[touching].mean()))
        mine = vertices[~on_rim[vertices]]
        radius = np.linalg.norm(V[rims[side]] - centre[side], axis=1).max()
        d = V[mine] - centre[side]
        along = d @ inward[side]
        radial = np.linalg.norm(d - np.outer(along, inward[side]), axis=1)
        dome = 0.25 * gap * np.clip(1.0 - radial / max(radius, 1e-300), 0.0, 1.0)
        out[mine] -= np.outer(2.0 * np.maximum(along, 0.0) + dome, inward[side])
    return out


def drawn_in(V, caps, fixed, phi, waist, profile):
    """The part with its strip drawn in to an hourglass: every strip vertex off the rims moves towards the centre of
    its ring around the tunnel (a level of the strip coordinate phi), by a factor from 1 at the rims to `waist`
    half-way, 1 - (1 - waist) sin(pi phi)^profile (a higher profile keeps the strip on the wall longer near the rims
    and draws in its middle). The caps (and the rims) are where `caps` puts them: V itself, the caps then staying on
    the positive's caps, which the Booleans cut away exactly, or caps_pushed_out(V, ...), out of the strip's way. The
    rims stay: the positive's own caps, which a closing hole uncovers, are the faces of the membrane that grows in
    from the tunnel's wall."""
    free = ~fixed
    out = caps.copy()
    # ring centres: the mean of each level's vertices, interpolated linearly in the coordinate between levels, so
    # that neighbours on either side of a level's edge move towards nearly the same point
    levels = np.clip((phi[free] * PART_RINGS).astype(int), 0, PART_RINGS - 1)
    counts = np.bincount(levels, minlength=PART_RINGS)
    sums = np.stack([np.bincount(levels, weights=V[free][:, k], minlength=PART_RINGS) for k in range(3)], axis=1)
    filled = counts > 0
    middles = (np.arange(PART_RINGS)[filled] + 0.5) / PART_RINGS
    centres = sums[filled] / counts[filled][:, None]
    ring_centre = np.stack([np.interp(phi[free], middles, centres[:, k]) for k in range(3)], axis=1)
    factor = 1.0 - (1.0 - waist) * np.sin(np.pi * phi[free]) ** profile
    out[free] = ring_centre + factor[:, None] * (V[free] - ring_centre)
    return out


def squeezed(V, F, fixed, cap, phi, waist):
    """The part under one affine map: squeezed towards the line through its rims' centres to `waist` of its width,
    and stretched along it so far that both caps leave the solid beyond the positive's caps (a difference part's
    caps clear the domes they shared with the positive, whether those bulge out or in). An affine map, and every
    blend of it with the identity, is a bijection of space, so the part never comes to intersect itself on the way.
    None unless the strip has two rims."""
    found = rims_of(V, F, fixed, cap, phi)
    if found is None:
        return None
    c0, c1 = found[1]
    length = float(np.linalg.norm(c1 - c0))
    if not length > 0.0:
        return None
    axis, middle = (c1 - c0) / length, 0.5 * (c0 + c1)
    d = V - middle
    along = d @ axis
    radial = d - np.outer(along, axis)
    # How far out along the axis the caps must go. A squeezed cap point moves in by (1 - waist) of its distance from
    # the axis and out by (stretch - 1) of its distance along it: it stays outside the positive's cap if that
    # outward move beats the cap's slope times the inward one (steep caps near the rims need a long stretch), and
    # beats the domes' depth (caps that bulge in, or out, from their rims' planes at +-length / 2).
    caps = F[cap]
    out_of_plane = np.abs(np.abs(along) - 0.5 * length)
    dome = float(out_of_plane[np.unique(caps)].max())
    edges = face_edges(caps)
    width = np.linalg.norm(radial, axis=1)
    d_width = np.abs(width[edges[:, 0]] - width[edges[:, 1]])
    d_along = np.abs(np.abs(along[edges[:, 0]]) - np.abs(along[edges[:, 1]]))
    # bounded: a cap edge along the axis would ask for an endless stretch
    slope = min(float((d_along / np.maximum(d_width, 1e-12 * length)).max()), 20.0)
    near = max(0.5 * length - dome, 0.1 * length)  # the smallest distance of a cap point from the middle
    outward = max(dome + 0.05 * length, slope * (1.0 - waist) * float(width.max())) * 1.25
    stretch = 1.0 + outward / near
    return middle + waist * radial + np.outer(stretch * along, axis)


def closing(V, F, fixed, cap, positive, union):
    """How the part closes: (closed positions, waist, caps moved) for the narrowest waist of PART_WAISTS at which,
    with the caps staying or pushed out and one of PART_PROFILES, the closed part and the one half-way there
    intersect themselves nowhere, and, with pushed caps (which leave the positive's caps and may touch its surface
    beyond the rims), the positive (V, F) united with (`union`) or less the part in both states is a solid (CGAL);
    else, for a difference part, squeezed whole to the narrowest waist (``squeezed``) if the positive less it, a
    tenth, half-way and all the way there, is one shell with the hole still through it; (V, 1.0, False) if none of
    that works or the strip has not two rims: the part then stays open until it vanishes."""
    native = module()
    phi = strip_coordinate(V, F, fixed, cap)
    if phi is None:
        return V, 1.0, False

    def combines(states, hole=False):
        """Whether the positive united with (or less) the part in every state is a solid; with `hole`, one shell of
        genus 1, the hole still through it."""
        for state in states:
            out = native.solid_combination(positive[0], positive[1], [(state, F, union)])
            if not out["ok"]:
                return False
            if hole:
                topology = frame_topology(np.asarray(out["V"]).reshape(-1, 3), np.asarray(out["F"]).reshape(-1, 3))
                if not topology["manifold"] or topology["shells"] != 1 or topology["genus"] != 1:
                    return False
        return True

    pushed = caps_pushed_out(V, F, fixed, cap, phi)  # None where the caps cannot be pushed
    for waist in PART_WAISTS:
        for push_caps, caps in ((False, V), (True, pushed)):
            if caps is None:
                continue
            for profile in PART_PROFILES:
                closed = drawn_in(V, caps, fixed, phi, waist, profile)
                half = 0.5 * (V + closed)
                if native.self_intersects(closed, F) or native.self_intersects(half, F):
                    continue
                if push_caps and not combines((half, closed)):
                    continue
                return closed, waist, push_caps
    if not union:
        closed = squeezed(V, F, fixed, cap, phi, PART_WAISTS[0])
        if closed is not None and combines([V + w * (closed - V) for w in (0.1, 0.5, 1.0)], hole=True):
            return closed, PART_WAISTS[0], True
    return V, 1.0, False
