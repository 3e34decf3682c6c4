# SPDX-License-Identifier: GPL-3.0-or-later
"""Meshes generated for the tests (numpy only, no bpy): used by tests/python and tests/blender alike.

Every generator returns ``(V, polygons)``: float64 (n,3) positions and int32 (k,3) triangles or (k,4) quads,
consistently oriented (outward on closed orientable surfaces).
"""

import math

import numpy as np


def voxel_quads(cells):
    """The boundary quads of a union of unit cubes at the integer ``cells`` (x, y, z), outward and counter-clockwise
    seen from outside. Cells that touch only along an edge or a corner make a non-manifold surface."""
    cells = set(map(tuple, cells))
    index, V, quads = {}, [], []

    def vertex(p):
        if p not in index:
            index[p] = len(V)
            V.append(p)
        return index[p]

    for x, y, z in sorted(cells):
        for axis in range(3):
            for side in (0, 1):
                step = [0, 0, 0]
                step[axis] = 1 if side else -1
                if (x + step[0], y + step[1], z + step[2]) in cells:
                    continue
                u, w = [a for a in range(3) if a != axis]
                corners = []
                for du, dw in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = [x, y, z]
                    p[axis] += side
                    p[u] += du
                    p[w] += dw
                    corners.append(vertex(tuple(p)))
                # (u, w, axis) is right-handed when u - axis = 1 (mod 3); the face looks along +axis when side = 1.
                # Reversed as a, d, c, b so that the diagonal a-c of triangulate_quads stays the same either way.
                if ((u - axis) % 3 == 1) != bool(side):
                    corners = [corners[0], corners[3], corners[2], corners[1]]
                quads.append(corners)
    return np.asarray(V, dtype=np.float64), np.asarray(quads, dtype=np.int32)


def voxel_triangles(cells):
    """``voxel_quads`` with each quad split into two triangles."""
    V, quads = voxel_quads(cells)
    return V, triangulate_quads(quads)[0]


def plate_cells(width, height, holes):
    """The cells of a one-cube-thick ``width`` x ``height`` plate without the ``holes`` (x, y): each hole inside the
    plate is a through hole, so the plate's surface has genus len(holes)."""
    return {(x, y, 0) for x in range(width) for y in range(height) if (x, y) not in set(holes)}


def genus3_plate_quads():
    """A 7 x 3 plate of cubes with three square through holes: a closed genus-3 surface of 68 quads."""
    return voxel_quads(plate_cells(7, 3, {(1, 1), (3, 1), (5, 1)}))


def triangulate_quads(quads):
    """Triangles (0,1,2), (0,2,3) of each quad, and the quad of each triangle."""
    quads = np.asarray(quads)
    F = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]], axis=1).reshape(-1, 3).astype(np.int32)
    return F, np.repeat(np.arange(len(quads), dtype=np.int32), 2)


def moebius_quads(around=24, across=3):
    """A Moebius strip of ``around`` x ``across`` quads (one half twist): one boundary loop, non-orientable."""
    V, index = [], {}
    for i in range(around):
        angle = 2 * math.pi * i / around
        for j in range(across + 1):
            s = j / across - 0.5
            V.append([(1 + s * math.cos(angle / 2)) * math.cos(angle), (1 + s * math.cos(angle / 2)) * math.sin(angle),
                      s * math.sin(angle / 2)])
            index[i, j] = len(V) - 1

    def at(i, j):
        return index[i, j] if i < around else index[0, across - j]  # the half twist glues j to across - j

    quads = [[at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)] for i in range(around) for j in range(across)]
    return np.asarray(V, dtype=np.float64), np.asarray(quads, dtype=np.int32)


def klein_quads(around=16, across=12):
    """A closed Klein bottle (figure-8 immersion) of quads: the seam at u = 2 pi glues v to -v (2 crosscaps)."""
    def point(i, j):
        u, v = 2 * math.pi * i / around, 2 * math.pi * j / across
        r = 2 + math.cos(u / 2) * math.sin(v) - math.sin(u / 2) * math.sin(2 * v)
        return [r * math.cos(u), r * math.sin(u), math.sin(u / 2) * math.sin(v) + math.cos(u / 2) * math.sin(2 * v)]

    V = [point(i, j) for i in range(around) for j in range(across)]

    def at(i, j):
        if i == around:
            i, j = 0, -j
        return i * across + j % across

    quads = [[at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)] for i in range(around) for j in range(across)]
    return np.asarray(V, dtype=np.float64), np.asarray(quads, dtype=np.int32)


def refined_cells(cells, factor):
    """Each cell split into ``factor``^3 cells: the same solid, its surface with ``factor``^2 times as many faces."""
    return {(factor * x + i, factor * y + j, factor * z + k) for x, y, z in cells for i in range(factor)
            for j in range(factor) for k in range(factor)}


def hole_grid_cells(columns, rows, thickness=1, factor=1):
    """A plate of ``thickness`` cubes with a ``columns`` x ``rows`` grid of square through holes, one cube wide and one
    cube apart, each cell refined by ``factor``: a closed surface of genus columns * rows."""
    holes = {(2 * i + 1, 2 * j + 1) for i in range(columns) for j in range(rows)}
    cells = {(x, y, z) for x in range(2 * columns + 1) for y in range(2 * rows + 1) for z in range(thickness)
             if (x, y) not in holes}
    return refined_cells(cells, factor)


def opened_quads(V, quads, size=1):
    """``quads`` without those of the lowest z plane that lie in the square [0, size) x [0, size): on a closed
    surface whose lowest plane covers that square (a ``hole_grid_cells`` plate) this opens one window, so the surface
    keeps its genus and gains one boundary loop."""
    V, quads = np.asarray(V), np.asarray(quads)
    corners = V[quads]
    low = V[:, 2].min()
    centre = corners.mean(axis=1)
    drop = np.all(corners[:, :, 2] == low, axis=1) & (centre[:, 0] < size) & (centre[:, 1] < size)
    return quads[~drop]


def lattice_cells(n, factor=1):
    """A 3D grid of bars: n x n x n unit cubes' edges as bars one cell thick (cells with at least two even
    coordinates in a (2n+1)^3 block), each cell refined by ``factor``. Genus 3n(n+1)^2 - (n+1)^3 + 1."""
    cells = {(x, y, z) for x in range(2 * n + 1) for y in range(2 * n + 1) for z in range(2 * n + 1)
             if (x % 2 == 0) + (y % 2 == 0) + (z % 2 == 0) >= 2}
    return refined_cells(cells, factor)


def icosphere(level=2):
    """A unit icosahedron subdivided ``level`` times (each triangle into four), vertices pushed onto the sphere."""
    t = (1.0 + math.sqrt(5.0)) / 2.0
    V = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    V = [np.asarray(v, dtype=np.float64) / np.linalg.norm(v) for v in V]
    F = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        middle, refined = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in middle:
                p = V[a] + V[b]
                middle[key] = len(V)
                V.append(p / np.linalg.norm(p))
            return middle[key]

        for a, b, c in F:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            refined += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        F = refined
    return np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int32)


def needle_sphere(level=2, splits=8):
    """An icosphere whose first triangle is split at its centroid ``splits`` times over (each time the newest three
    triangles): needle triangles and a range of triangle areas of about 3**splits : 1."""
    V, F = icosphere(level)
    V, F = list(V), [tuple(f) for f in F]
    newest = [0]
    for _ in range(splits):
        fresh = []
        for t in newest:
            a, b, c = F[t]
            centre = len(V)
            V.append((V[a] + V[b] + V[c]) / 3.0)
            F[t] = (a, b, centre)
            F.append((b, c, centre))
            F.append((c, a, centre))
            fresh += [t, len(F) - 2, len(F) - 1]
        newest = fresh
    return np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int32)


def capsule(length=20.0, radius=1.0, around=16, along=80):
    """A closed tube of ``length`` and ``radius`` (``along`` rings of ``around`` vertices) closed by a cone vertex
    at each end: a long thin genus-0 limb."""
    V = [(0.0, 0.0, -radius)]
    for i in range(along):
        z = length * i / (along - 1)
        for j in range(around):
            a = 2.0 * math.pi * j / around
            V.append((radius * math.cos(a), radius * math.sin(a), z))
    V.append((0.0, 0.0, length + radius))
    F = []
    ring = lambda i, j: 1 + i * around + (j % around)  # noqa: E731
    for j in range(around):
        F.append((0, ring(0, j + 1), ring(0, j)))
        F.append((len(V) - 1, ring(along - 1, j), ring(along - 1, j + 1)))
    for i in range(along - 1):
        for j in range(around):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            F += [(a, b, c), (a, c, d)]
    return np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int32)


def cad_cylinder(around=32, radius=1.0, height=10.0):
    """A cylinder as CAD exports write it: one ring of long side triangles (each ``height`` long and about a
    ``around``-th of the circumference wide) and a flat fan on each end, so every bit of its curvature sits at the
    rims of its end caps."""
    a = 2.0 * math.pi * np.arange(around) / around
    ring = np.c_[radius * np.cos(a), radius * np.sin(a)]
    V = np.vstack([np.c_[ring, np.zeros(around)], np.c_[ring, np.full(around, height)], [[0, 0, 0], [0, 0, height]]])
    F = []
    for i in range(around):
        j = (i + 1) % around
        F += [(i, j, around + j), (i, around + j, around + i)]  # the side
        F += [(j, i, 2 * around), (around + i, around + j, 2 * around + 1)]  # the ends
    return V.astype(np.float64), np.asarray(F, dtype=np.int32)


def graded_sphere(level=3, area_ratio=1e4):
    """An icosphere with its vertices moved along the sphere by a Mobius transformation, so its triangles (all
    well shaped) shrink towards the south pole: the largest is about ``area_ratio`` times the smallest."""
    V, F = icosphere(level)
    t = (area_ratio ** 0.25 - 1.0) / (area_ratio ** 0.25 + 1.0)  # (1 + t) / (1 - t) = area_ratio^(1/4)
    c = np.array([0.0, 0.0, t])
    y = V + c
    V = (1.0 - t * t) * y / np.sum(y * y, axis=1, keepdims=True) + c
    return V / np.linalg.norm(V, axis=1, keepdims=True), F


def star_cells(arm):
    """A cube with six arms of ``arm`` cubes along the axes (a coarse genus-0 shape with six long limbs)."""
    cells = {(0, 0, 0)}
    for axis in range(3):
        for sign in (-1, 1):
            for k in range(1, arm + 1):
                cell = [0, 0, 0]
                cell[axis] = sign * k
                cells.add(tuple(cell))
    return cells


def animal_cells(leg, body=6):
    """A 6 x 3 x 3 block body with four legs and a tail of ``leg`` cubes and a neck of half that: a coarse animal."""
    cells = {(x, y, z) for x in range(body) for y in range(3) for z in range(3)}
    for x, y in ((0, 0), (body - 1, 0), (0, 2), (body - 1, 2)):
        cells |= {(x, y, -k) for k in range(1, leg + 1)}
    cells |= {(body - 1 + k, 1, 2) for k in range(1, leg + 1)}
    cells |= {(-k, 1, 2) for k in range(1, leg // 2 + 1)}
    return cells


def midpoint_subdivide(V, F):
    """Every triangle split in four at its edge midpoints: the same surface, four times the triangles."""
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mid = (len(V) + inverse).reshape(3, -1).T  # per face: midpoints of edges 01, 12, 20
    V2 = np.vstack([V, 0.5 * (V[unique[:, 0]] + V[unique[:, 1]])])
    a, b, c = F.T
    m01, m12, m20 = mid.T
    F2 = np.concatenate([np.stack(t, axis=1) for t in
                         ((a, m01, m20), (m01, b, m12), (m20, m12, c), (m01, m12, m20))])
    return V2, F2.astype(np.int32)
