# SPDX-License-Identifier: GPL-3.0-or-later
"""Smooth closed shapes of higher genus with long thin parts, generated for the unwrap quality tests (numpy only).

Each shape is an implicit surface f(p) = 0 (f < 0 inside) built from signed distances (ellipsoids, capsules, tori,
boxes) joined by a smooth minimum, meshed by marching tetrahedra on a regular grid (each cube split into the six
tetrahedra around its main diagonal, so neighbouring cubes share their faces' diagonals and the surface is closed and
manifold), then relaxed: a few steps of Laplacian smoothing, each followed by a projection back onto f = 0.

Every generator returns ``(V, F)``: float64 (n,3) positions and int32 (m,3) triangles, outward oriented.
"""

import numpy as np

# The six tetrahedra of a unit cube around its diagonal (0,0,0)-(1,1,1): corner offsets along each axis order.
_AXIS_ORDERS = ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0))


def _tetrahedra(shape):
    """Per tetrahedron of the grid of ``shape`` points, its four point indices (Freudenthal triangulation)."""
    nx, ny, nz = shape
    i, j, k = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), np.arange(nz - 1), indexing="ij")
    base = np.stack([i.ravel(), j.ravel(), k.ravel()], 1)
    tets = []
    for order in _AXIS_ORDERS:
        corners = [base.copy()]
        step = base.copy()
        for axis in order:
            step = step.copy()
            step[:, axis] += 1
            corners.append(step)
        tets.append(np.stack([(c[:, 0] * ny + c[:, 1]) * nz + c[:, 2] for c in corners], 1))
    return np.concatenate(tets)


def marching_tetrahedra(f, lo, hi, h):
    """The surface f = 0 over the box [lo, hi] sampled every ``h``: (V, F), outward (f < 0 inside)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    shape = tuple(int(np.ceil((hi[a] - lo[a]) / h)) + 1 for a in range(3))
    axes = [lo[a] + h * np.arange(shape[a]) for a in range(3)]
    P = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    value = f(P)
    value[value == 0.0] = 1e-12  # no grid point exactly on the surface: every crossing is inside an edge
    inside = value < 0.0
    tets = _tetrahedra(shape)
    count = inside[tets].sum(1)
    tets = tets[(count > 0) & (count < 4)]
    keys, outward = [], []  # per triangle: its three edge keys, a direction from inside to outside

    def edge(a, b):
        return np.minimum(a, b) * len(P) + np.maximum(a, b)

    ins = inside[tets]
    # order each tetrahedron's corners inside first (stable), so the cases below read fixed columns
    order = np.argsort(~ins, axis=1, kind="stable")
    T = np.take_along_axis(tets, order, 1)
    n_in = ins.sum(1)
    for lone_inside, rows in ((True, n_in == 1), (False, n_in == 3)):
        t = T[rows]
        lone, rest = (t[:, 0], t[:, 1:]) if lone_inside else (t[:, 3], t[:, :3])
        keys.append(np.stack([edge(lone, rest[:, q]) for q in range(3)], 1))
        direction = P[rest].mean(1) - P[lone]
        outward.append(direction if lone_inside else -direction)
    t = T[n_in == 2]
    a, b, c, d = t[:, 0], t[:, 1], t[:, 2], t[:, 3]
    quad = np.stack([edge(a, c), edge(a, d), edge(b, d), edge(b, c)], 1)
    direction = P[t[:, 2:]].mean(1) - P[t[:, :2]].mean(1)
    keys += [quad[:, [0, 1, 2]], quad[:, [0, 2, 3]]]
    outward += [direction, direction]
    keys = np.concatenate(keys)
    outward = np.concatenate(outward)
    unique, F = np.unique(keys, return_inverse=True)
    F = F.reshape(-1, 3)
    ea, eb = unique // len(P), unique % len(P)
    s = value[ea] / (value[ea] - value[eb])
    V = P[ea] + s[:, None] * (P[eb] - P[ea])
    # Orientation from the edges' midpoints: those triangles are never degenerate and turn the same way as the
    # crossing points' (which can nearly coincide where the surface passes close to a grid point).
    M = 0.5 * (P[ea] + P[eb])
    normal = np.cross(M[F[:, 1]] - M[F[:, 0]], M[F[:, 2]] - M[F[:, 0]])
    flip = (normal * outward).sum(1) < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    return V, F.astype(np.int32)


def _gradient(f, V, h):
    g = np.empty_like(V)
    for a in range(3):
        e = np.zeros(3)
        e[a] = h
        g[:, a] = (f(V + e) - f(V - e)) / (2 * h)
    return g


def relax(f, V, F, steps=8, weight=0.5):
    """Laplacian smoothing steps, each followed by two Newton steps back onto f = 0."""
    n = len(V)
    edges = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    degree = np.bincount(edges[:, 0], minlength=n).astype(float)
    scale = np.linalg.norm(V.max(0) - V.min(0))
    for _ in range(steps):
        mean = np.zeros_like(V)
        np.add.at(mean, edges[:, 0], V[edges[:, 1]])
        V = V + weight * (mean / degree[:, None] - V)
        for _ in range(2):
            g = _gradient(f, V, 1e-6 * scale)
            V = V - (f(V) / np.maximum((g * g).sum(1), 1e-30))[:, None] * g
    return V


def mesh(f, lo, hi, h, steps=8):
    V, F = marching_tetrahedra(f, lo, hi, h)
    return relax(f, V, F, steps), F


# Signed distances (exact or close to it) and their smooth union.

def smooth_union(d, k):
    """Polynomial smooth minimum of the distances in ``d`` with blend radius ``k``."""
    out = d[0]
    for e in d[1:]:
        t = np.clip(0.5 + 0.5 * (e - out) / k, 0.0, 1.0)
        out = e * (1 - t) + out * t - k * t * (1 - t)
    return out


def ellipsoid(p, centre, radii):
    q = (p - centre) / radii
    r = np.linalg.norm(q, axis=1)
    return (r - 1.0) * np.min(radii)


def capsule(p, a, b, r):
    a, b = np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    t = np.clip(((p - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1) - r


def torus(p, centre, normal_axis, R, r):
    """A torus around ``centre`` whose axis is coordinate axis ``normal_axis``."""
    q = p - centre
    plane = [a for a in range(3) if a != normal_axis]
    ring = np.hypot(q[:, plane[0]], q[:, plane[1]]) - R
    return np.hypot(ring, q[:, normal_axis]) - r


def rounded_box(p, centre, half, r):
    q = np.abs(p - centre) - (np.asarray(half, float) - r)
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(1), 0.0) - r


# The shapes.

def animal(h=0.05, leg=1.25, radius=0.065):
    """A genus-2 "animal": an ellipsoid torso, four thin legs ``leg`` long of tube ``radius``, a neck and head, a
    tail, and two thin handles arching over its back."""
    def f(p):
        parts = [ellipsoid(p, np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.36, 0.34]))]
        for x in (-0.6, 0.6):
            for y in (-0.17, 0.17):
                parts.append(capsule(p, (x, y, -0.1), (x + 0.05, 1.3 * y, -0.1 - leg), radius))
        parts.append(capsule(p, (0.85, 0.0, 0.1), (1.3, 0.0, 0.62), 0.11))
        parts.append(ellipsoid(p, np.array([1.42, 0.0, 0.7]), np.array([0.26, 0.15, 0.15])))
        parts.append(capsule(p, (-0.95, 0.0, 0.05), (-1.8, 0.0, 0.25), 0.05))
        for x in (-0.42, 0.42):
            parts.append(torus(p, np.array([x, 0.0, 0.3]), 1, 0.26, 0.055))
        return smooth_union(parts, 0.06)
    return mesh(f, (-2.0, -0.6, -0.3 - leg), (1.8, 0.6, 1.0), h)


def pretzel(h=0.04):
    """A genus-3 pretzel: three thin rings (tube radius 0.09, ring radius 0.5) fused where they overlap."""
    def f(p):
        rings = [torus(p, np.array([cx, cy, 0.0]), 2, 0.5, 0.09) for cx, cy in ((-0.75, 0.0), (0.75, 0.0), (0.0, 0.8))]
        return smooth_union(rings, 0.08)
    return mesh(f, (-1.45, -0.65, -0.2), (1.45, 1.45, 0.2), h)


def tube_with_handles(h=0.04):
    """A genus-2 tube: a long capsule (radius 0.28) with two thin handles (tube radius 0.07) standing on it."""
    def f(p):
        parts = [capsule(p, (-1.6, 0.0, 0.0), (1.6, 0.0, 0.0), 0.28)]
        for x in (-0.75, 0.75):
            parts.append(torus(p, np.array([x, 0.0, 0.28]), 1, 0.42, 0.07))
        return smooth_union(parts, 0.05)
    return mesh(f, (-1.95, -0.4, -0.35), (1.95, 0.4, 0.85), h)


def holed_block(centres, half, h, radius=0.45):
    """A rounded block of half-sizes ``half`` with a round through hole of ``radius`` along z at each x of
    ``centres``: a CAD-like part of genus len(centres)."""
    half = np.asarray(half, dtype=float)

    def f(p):
        block = rounded_box(p, np.zeros(3), tuple(half), 0.15)
        holes = [np.hypot(p[:, 0] - x, p[:, 1]) - radius for x in centres]
        return np.maximum(block, -np.min(np.stack(holes), 0))
    return mesh(f, tuple(-half - 0.3), tuple(half + 0.3), h, steps=4)


def genus3_part(h=0.2):
    """A coarse CAD-like genus-3 part: a rounded block with three round through holes. About 5k triangles at the
    default ``h``, 2.5k at 0.3."""
    return holed_block((-1.35, 0.0, 1.35), (2.2, 0.9, 0.4), h)


def punched(V, F, holes, rings=1, seed=0):
    """The surface with ``holes`` holes punched at random vertices (``seed``): each removes the faces within ``rings``
    edge rings of the vertex; unused vertices are dropped. Holes that meet make larger, ragged ones (like a scan's)."""
    rng = np.random.default_rng(seed)
    inside = np.zeros(len(V), bool)
    inside[rng.choice(len(V), holes, replace=False)] = True
    drop = inside[F].any(1)
    for _ in range(rings - 1):
        inside[F[drop].ravel()] = True
        drop = inside[F].any(1)
    kept = F[~drop]
    used = np.unique(kept)
    index = np.full(len(V), -1, np.int64)
    index[used] = np.arange(len(used))
    return V[used], index[kept].astype(np.int32)
