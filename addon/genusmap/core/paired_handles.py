# SPDX-License-Identifier: GPL-3.0-or-later
"""Handles a morph keeps (core.morph): a handle of the source paired with one of the target (Lee et al. pair their
negatives), so that the hole moves and changes shape instead of closing and opening again.

A handle's part is two caps (faces the positive has too) and a strip (the tunnel's wall between the caps' rims);
the genus-n surface is the positive without the caps, with the strips. Pairing:

- **Cost** of a source part against a target part: the distance between their caps' centres (each surface centred
  at its area centre, scaled to unit area, the source turned by the alignment's shape turn) plus how far the caps'
  normals disagree, for the better of the two ways of matching the caps; parts cheaper than ``PAIR_MAX_COST`` are
  paired by an optimal assignment (native ``pair_by_cost``); the rest close or open as before (pseudo negatives).
- **Landmarks** per pair: each cap's centre and ``RIM_LANDMARKS`` points of its rim, matched along the two rims by
  arc length at the cyclic offset where the rims lie nearest each other. The positives' correspondence and the two
  parts' correspondence both meet them, so that the source caps map near the target caps in both.

Why the paired handles are glued into the morphing mesh rather than subtracted from it per frame (as the seed
does): the common meshes are overlays whose in-between shapes cross themselves at a few slivers, and corefinement
Booleans refuse operands that do. Instead the morphing mesh is the positives' common mesh without the paired caps,
with each pair's strip (from the parts' common mesh) sewn in along the rims. A rim is a chain of the source's rim
edges in both common meshes, split at different points; each mesh gets the other's points, so that both have the
same chain, and the chain's target positions are the positives' (the strip's rim follows the positive's morph).
Every common triangle lies in one source triangle, so the sewn mesh's source positions are the source surface
exactly; its target positions trace the target's positive and strips within the resolution, except near the rims:
the correspondences meet the target's rims only at the landmarks, and between them the rim's image strays onto the
target's caps or off them, which onto_target_rims corrects. bpy-free.
"""

import numpy as np

from .closing_parts import face_components, on_positive
from .native import module

PAIR_MAX_COST = 0.5  # in units of sqrt(area): caps further apart than this after alignment are not paired
NORMAL_WEIGHT = 0.5  # cost per unit of (1 - cos) between two caps' normals
RIM_LANDMARKS = 12  # landmark points per rim (each rim split to RIM_VERTICES first): more meet the rims closer, slower
RIM_VERTICES = 48  # a paired handle's rims are split until they have this many vertices or more
RIM_SAMPLES = 64  # arc-length samples per rim for finding the offset at which two rims correspond
ON_CHAIN = 1e-9  # a point this close (as a fraction of a rim edge) to an edge's end is that end


def half_edge_keys(F, n=None):
    """Every oriented edge (a, b) of the faces as one integer key a n + b (n: more than any vertex, by default the
    faces' own count), the keys of their reverses, and n."""
    F = np.asarray(F, dtype=np.int64)
    if n is None:
        n = int(F.max()) + 1 if F.size else 1
    a, b = F.ravel(), F[:, [1, 2, 0]].ravel()
    return a * n + b, b * n + a, n


def boundary_loops(F):
    """The boundary loops of a set of oriented faces, each as an array of vertices in the faces' orientation
    (interior on the left). Raises ValueError where the boundary touches itself at a vertex."""
    keys, reverse, n = half_edge_keys(F)
    outer = ~np.isin(reverse, keys)
    starts, ends = keys[outer] // n, keys[outer] % n
    if len(np.unique(starts)) != len(starts):
        raise ValueError("a cap's rim touches itself")
    nxt = dict(zip(starts.tolist(), ends.tolist()))
    loops = []
    while nxt:
        start, loop = next(iter(nxt)), []
        v = start
        while True:
            loop.append(v)
            v = nxt.pop(v)
            if v == start:
                break
        loops.append(np.array(loop, dtype=np.int64))
    return loops


def surface_frame(V, F):
    """Area centre and square root of the area (the frame sphere_alignment compares shapes in)."""
    X = V[F]
    areas = 0.5 * np.linalg.norm(np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0]), axis=1)
    return (areas[:, None] * X.mean(axis=1)).sum(axis=0) / areas.sum(), np.sqrt(areas.sum())


def handle_of(PV, PF, positive):
    """One part's caps as the pairing sees them: per cap its faces (rows of PF), its rim (vertices of the part, the
    cap's boundary in the cap's orientation), a centre vertex (inside the cap, farthest from the rim; -1 if the cap
    has none), its area-weighted normal and its centroid; and the strip faces. None if a part does not have two caps
    with one simple rim each."""
    fixed, cap = on_positive(PV, PF, positive)
    cap_faces = np.flatnonzero(cap)
    if len(cap_faces) == 0:
        return None
    labels = face_components(PF[cap_faces])
    caps = []
    for label in np.unique(labels):
        faces = cap_faces[labels == label]
        try:
            loops = boundary_loops(PF[faces])
        except ValueError:
            return None
        if len(loops) != 1:
            return None
        rim = loops[0]
        X = PV[PF[faces]]
        cross = np.cross(X[:, 1] - X[:, 0], X[:, 2] - X[:, 0])
        inner = np.setdiff1d(np.unique(PF[faces]), rim)
        centre = -1
        if len(inner):
            gap = np.min(np.linalg.norm(PV[inner][:, None] - PV[rim][None], axis=2), axis=1)
            centre = int(inner[np.argmax(gap)])
        caps.append({"faces": faces, "rim": rim, "centre": centre,
                     "normal": cross.sum(axis=0) / max(np.linalg.norm(cross.sum(axis=0)), 1e-300),
                     "centroid": X.mean(axis=1).mean(axis=0)})
    if len(caps) != 2:
        return None
    return {"vertices": PV, "faces": PF, "caps": caps, "strip": np.flatnonzero(~cap)}


def handles_of(removal):
    """handle_of for every part of a decomposition (None for a part that cannot be paired)."""
    return [handle_of(PV, PF, removal["positive"]) for PV, PF in removal["negatives"]]


def cap_cost(source_cap, target_cap, source_frame, target_frame, turn):
    (cs, ss), (ct, st) = source_frame, target_frame
    x = turn @ ((source_cap["centroid"] - cs) / ss)
    y = (target_cap["centroid"] - ct) / st
    agree = float(np.dot(turn @ source_cap["normal"], target_cap["normal"]))
    return float(np.linalg.norm(x - y)) + NORMAL_WEIGHT * (1.0 - agree)


def pair_cost(source, target, source_frame, target_frame, turn):
    """(cost, swapped): the mean cap cost of the better way of matching the two parts' caps (swapped: source cap 0
    with target cap 1)."""
    costs = [[cap_cost(a, b, source_frame, target_frame, turn) for b in target["caps"]] for a in source["caps"]]
    straight, swapped = 0.5 * (costs[0][0] + costs[1][1]), 0.5 * (costs[0][1] + costs[1][0])
    return (straight, False) if straight <= swapped else (swapped, True)


def automatic_pairs(source_handles, target_handles, source_frame, target_frame, turn):
    """[(source part, target part, swapped, cost)] by optimal assignment of pair_cost below PAIR_MAX_COST."""
    cost = np.full((len(source_handles), len(target_handles)), 10.0 * PAIR_MAX_COST)
    swaps = np.zeros(cost.shape, dtype=bool)
    for i, a in enumerate(source_handles):
        for j, b in enumerate(target_handles):
            if a is not None and b is not None:
                cost[i, j], swaps[i, j] = pair_cost(a, b, source_frame, target_frame, turn)
    pairs = module().pair_by_cost(cost, PAIR_MAX_COST) if cost.size else np.zeros((0, 2), dtype=np.int32)
    return [(int(i), int(j), bool(swaps[i, j]), float(cost[i, j])) for i, j in pairs]


def arc_fractions(P):
    """Per vertex of a closed polyline its arc-length fraction from the first, in [0, 1)."""
    lengths = np.linalg.norm(np.roll(P, -1, axis=0) - P, axis=1)
    total = lengths.sum()
    return np.concatenate([[0.0], np.cumsum(lengths)[:-1]]) / max(total, 1e-300)


def closed_point(P, fractions, f):
    """Points of the closed polyline P (its vertices at arc ``fractions``) at arc fractions f."""
    knots = np.concatenate([fractions, [1.0]])
    closed = np.concatenate([P, P[:1]])
    return np.stack([np.interp(np.asarray(f) % 1.0, knots, closed[:, k]) for k in range(3)], axis=1)


def nearest_fraction(fractions, f):
    """The index of the arc fraction nearest f, around the loop."""
    return int(np.argmin(np.abs((fractions - f + 0.5) % 1.0 - 0.5)))


def rim_pairs(source_points, target_points):
    """[(i, j)] on two corresponding rims (loops in the same orientation; points in the aligned frames):
    RIM_LANDMARKS source vertices i evenly spread by arc length, each with the target vertex j nearest (by arc
    length) to where it falls at the best cyclic offset; no vertex twice."""
    fs, ft = arc_fractions(source_points), arc_fractions(target_points)
    samples = np.arange(RIM_SAMPLES) / RIM_SAMPLES
    a, b = closed_point(source_points, fs, samples), closed_point(target_points, ft, samples)
    gaps = [np.sum((a - np.roll(b, -k, axis=0)) ** 2) for k in range(RIM_SAMPLES)]
    offset = int(np.argmin(gaps)) / RIM_SAMPLES
    count = min(RIM_LANDMARKS, len(source_points), len(target_points))
    out, used_s, used_t = [], set(), set()
    for k in range(count):
        i = nearest_fraction(fs, k / count)
        j = nearest_fraction(ft, fs[i] + offset)
        if i not in used_s and j not in used_t:
            used_s.add(i)
            used_t.add(j)
            out.append((i, j))
    return out


def rim_parameters(R, X):
    """Per point of X (on the closed polyline R), tau = k + s: on the segment from R[k] to R[k+1] at fraction s;
    and the distance to the polyline."""
    A, B = R, np.roll(R, -1, axis=0)
    d = B - A
    s = np.einsum("nkj,kj->nk", X[:, None] - A[None], d) / np.maximum(np.einsum("kj,kj->k", d, d), 1e-300)
    s = np.clip(s, 0.0, 1.0)
    gap = np.linalg.norm(X[:, None] - (A[None] + s[..., None] * d[None]), axis=2)
    k = np.argmin(gap, axis=1)
    tau = k + s[np.arange(len(X)), k]
    tau = np.where(np.abs(tau - np.round(tau)) < ON_CHAIN, np.round(tau), tau) % len(R)
    return tau, gap[np.arange(len(X)), k]


def chain_point(R, tau):
    """The point of the closed polyline R at tau (rim_parameters)."""
    k = np.floor(tau).astype(np.int64) % len(R)
    s = (tau - np.floor(tau))[:, None]
    return R[k] + s * (R[(k + 1) % len(R)] - R[k])


def split_faces(F, inserts, arrays):
    """Faces with points inserted on their edges: ``inserts`` maps (face, slot) (the edge from corner slot to the
    next) to the new vertices on it, in order from that corner. A face with points on one edge is fanned from the
    opposite corner; one with points on more edges gets a vertex at its centre (the mean of its corners in each of
    ``arrays``, the per-vertex positions) and is fanned from there. Returns (faces, parent face per new face, arrays
    with the centres appended)."""
    split = sorted({f for f, _ in inserts})
    untouched = np.setdiff1d(np.arange(len(F)), split)
    faces, parents = [F[untouched]], [untouched]
    count = len(arrays[0])
    centres = [[] for _ in arrays]
    for f in split:
        face = F[f].tolist()
        ring = []
        for k in range(3):
            ring.append(face[k])
            ring += inserts.get((f, k), [])
        slots = [k for k in range(3) if (f, k) in inserts]
        if len(slots) == 1:
            apex = face[(slots[0] + 2) % 3]
            start = ring.index(apex)
            ring = ring[start:] + ring[:start]
            new = [[apex, ring[i], ring[i + 1]] for i in range(1, len(ring) - 1)]
        else:
            apex = count
            count += 1
            for c, X in zip(centres, arrays):
                c.append(X[face].mean(axis=0))
            new = [[apex, ring[i], ring[(i + 1) % len(ring)]] for i in range(len(ring))]
        faces.append(np.array(new, dtype=np.int64))
        parents.append(np.full(len(new), f))
    arrays = [np.concatenate([X, np.array(c).reshape(-1, X.shape[1])]) if c else X for X, c in zip(arrays, centres)]
    return np.concatenate(faces).astype(np.int64), np.concatenate(parents), arrays


def edge_slots(F, edges):
    """(a, b) -> (face, slot) of each of the oriented ``edges`` that is an edge of the faces (slot k: from corner k
    to the next)."""
    keys, _, n = half_edge_keys(F)
    order = np.argsort(keys)
    wanted = np.array([a * n + b for a, b in edges], dtype=np.int64)
    at = np.minimum(np.searchsorted(keys, wanted, sorter=order), len(keys) - 1)
    out = {}
    for (a, b), k, w in zip(edges, order[at].tolist(), wanted.tolist()):
        if keys[k] == w:
            out[(a, b)] = (k // 3, k % 3)
    return out


class Sewing:
    """A mesh (faces, source and target positions) whose boundary loops lie on the rims, with each boundary vertex's
    (rim, tau); ``add_points`` splits its boundary edges at the rims' other points."""

    def __init__(self, F, S, T, rims, tolerance):
        self.F, self.S, self.T = F, S, T
        loops = boundary_loops(F)
        self.rim_of = {}  # boundary vertex -> (rim, tau)
        for loop in loops:
            best = None
            for r, R in enumerate(rims):
                tau, gap = rim_parameters(R, S[loop])
                if best is None or gap.max() < best[2].max():
                    best = (r, tau, gap)
            r, tau, gap = best
            if gap.max() > tolerance:
                raise ValueError(f"a boundary loop of the sewn pieces lies {gap.max():.3g} off every rim")
            for v, t in zip(loop.tolist(), tau.tolist()):
                self.rim_of[v] = (r, t)
        self.loops = loops

    def points(self, r):
        return sorted(t for rr, t in self.rim_of.values() if rr == r)

    def add_points(self, wanted, rims):
        """Split the boundary edges at every (rim, tau) in ``wanted`` not already a vertex; the new vertices'
        targets are interpolated along their edge."""
        edges = [(u, v) for loop in self.loops for u, v in zip(loop.tolist(), np.roll(loop, -1).tolist())]
        corners = edge_slots(self.F, edges)
        inserts = {}  # (face, edge slot) -> [new vertex], ordered from the edge's first corner
        S, T = [self.S], [self.T]
        count = len(self.S)
        for loop in self.loops:
            for u, v in zip(loop.tolist(), np.roll(loop, -1).tolist()):
                (r, tu), (_, tv) = self.rim_of[u], self.rim_of[v]
                m = len(rims[r])
                step = (tv - tu + 0.5 * m) % m - 0.5 * m
                ts = np.array(wanted[r])
                lam = ((ts - tu + 0.5 * m) % m - 0.5 * m) / step if step != 0.0 else np.zeros(0)
                inside = np.flatnonzero((lam > ON_CHAIN) & (lam < 1.0 - ON_CHAIN))
                if len(inside) == 0:
                    continue
                order = inside[np.argsort(lam[inside])]
                new = list(range(count, count + len(order)))
                count += len(order)
                S.append(chain_point(rims[r], ts[order]))
                T.append(self.T[u] + lam[order, None] * (self.T[v] - self.T[u]))
                for x, t in zip(new, ts[order].tolist()):
                    self.rim_of[x] = (r, t)
                inserts[corners[(u, v)]] = new
        self.S, self.T = np.concatenate(S), np.concatenate(T)
        self.F, _, (self.S, self.T) = split_faces(self.F, inserts, [self.S, self.T])
        self.loops = boundary_loops(self.F)


def sew(positive, strips, rims, tolerance):
    """The positives' common mesh without the paired caps, with the strips sewn in along the rims.

    ``positive`` and each of ``strips`` are (F, S, T): faces and source and target positions, boundaries on the
    ``rims`` (closed polylines of source positions, in the source caps' orientation). Returns (F, S, T, origin):
    the rim points are the same vertices in both, at their exact place on the source rim, with the positive's
    target positions; each strip oriented to match the positive; ``origin`` per vertex its vertex in ``positive``
    (-1: a strip's, or added by a split). Also (rim, tau) per vertex: the rim it is on (-1: none) and where
    (rim_parameters). Raises ValueError where the pieces do not fit."""
    P = Sewing(*positive, rims, tolerance)
    n = len(positive[1])
    Q = [Sewing(*strip, rims, tolerance) for strip in strips]
    tol = ON_CHAIN
    wanted = []
    for r in range(len(rims)):
        merged = []
        for t in sorted(P.points(r) + [t for q in Q for t in q.points(r)]):
            if not merged or t - merged[-1] > tol:
                merged.append(t)
        if len(merged) > 1 and merged[-1] - merged[0] > len(rims[r]) - tol:
            merged.pop()
        wanted.append(merged)
    P.add_points(wanted, rims)
    for q in Q:
        q.add_points(wanted, rims)
    used = np.unique(P.F)
    index = np.full(len(P.S), -1, dtype=np.int64)
    index[used] = np.arange(len(used))
    S, T = [P.S[used]], [P.T[used]]
    faces = [index[P.F]]
    at_rim = {}
    for v, (r, t) in P.rim_of.items():
        if index[v] >= 0:
            at_rim[(r, round(t / tol))] = index[v]
    count = len(used)
    bound = len(used) + sum(len(q.S) for q in Q)  # more than any vertex of the sewn mesh
    positive_edges = half_edge_keys(faces[0], bound)[0]
    for q in Q:
        mapping = np.full(len(q.S), -1, dtype=np.int64)
        on_rim = np.zeros(len(q.S), dtype=bool)
        for v, (r, t) in q.rim_of.items():
            key = (r, round(t / tol))
            if key not in at_rim:
                near = [k for k in at_rim if k[0] == r and abs(k[1] - key[1]) <= 2]
                if not near:
                    raise ValueError("a strip's rim point has no partner on the positive")
                key = near[0]
            mapping[v] = at_rim[key]
            on_rim[v] = True
        free = np.flatnonzero(~on_rim & np.isin(np.arange(len(q.S)), q.F))
        mapping[free] = np.arange(count, count + len(free))
        count += len(free)
        S.append(q.S[free])
        T.append(q.T[free])
        F = mapping[q.F]
        if np.isin(half_edge_keys(F, bound)[0], positive_edges).any():  # runs along the positive's rims
            F = F[:, ::-1]
        faces.append(F)
    S, T = np.concatenate(S), np.concatenate(T)
    for v, (r, t) in P.rim_of.items():  # rim points exactly on the source rim in both
        if index[v] >= 0:
            S[index[v]] = chain_point(rims[r], np.array([t]))[0]
    origin = np.full(len(S), -1, dtype=np.int64)
    origin[:len(used)] = np.where(used < n, used, -1)
    rim, tau = np.full(len(S), -1, dtype=np.int64), np.zeros(len(S))
    for v, (r, t) in P.rim_of.items():
        if index[v] >= 0:
            rim[index[v]], tau[index[v]] = r, t
    return np.ascontiguousarray(np.concatenate(faces), dtype=np.int32), S, T, origin, (rim, tau)


def mapped_rows(piece):
    """Per vertex of a piece, its row in the piece's sphere map (core.morph.mapped_surface; -1: merged away)."""
    sphere = piece.sphere
    n = len(piece.vertices)
    if sphere["input_numbering"]:
        return np.arange(n)
    origin = np.asarray(sphere["vertex_origin"])
    rows = np.full(n, -1, dtype=np.int64)
    rows[origin] = np.arange(len(origin))
    return rows


def vertex_rows(piece):
    """Position -> row in ``piece``'s sphere map, for every vertex of the piece (a part's caps are told on its
    positive by exact position)."""
    rows = mapped_rows(piece)
    return {tuple(p): int(rows[i]) for i, p in enumerate(piece.vertices.tolist())}


def rows_at(index, points):
    """The rows (vertex_rows) of points that are vertices."""
    return np.array([index[tuple(p)] for p in points.tolist()], dtype=np.int64)


def face_lookup(mapped_faces):
    """Sorted corners -> row, for every face of a sphere map."""
    return {tuple(sorted(f)): k for k, f in enumerate(np.asarray(mapped_faces).tolist())}


def face_labels(lookup, faces, label, labels):
    """Set ``labels`` of the faces (face_lookup) that are ``faces`` (corners as rows of the same map)."""
    for f in faces.tolist():
        k = lookup.get(tuple(sorted(f)), -1)
        if k < 0:
            raise ValueError("a cap face is not a face of the sphere map")
        labels[k] = label


def split_rims(surface, labels, chains, pieces):
    """The map (V, F, P) with every edge of each closed chain of rows split into ``pieces`` (per chain) equal parts:
    on the edge's chord in V (the same surface), on its great arc in P (the same sphere triangulation). The faces'
    ``labels`` pass to their pieces. Returns (surface, labels, chains with their new rows in order)."""
    V, F, P = surface
    F = np.asarray(F, dtype=np.int64)
    slots = edge_slots(F, [e for chain in chains for a, b in zip(chain.tolist(), np.roll(chain, -1).tolist())
                           for e in ((a, b), (b, a))])
    inserts, newV, newP, out = {}, [], [], []
    count = len(V)
    for chain, k in zip(chains, pieces):
        longer = []
        for a, b in zip(chain.tolist(), np.roll(chain, -1).tolist()):
            longer.append(a)
            if k < 2:
                continue
            t = (np.arange(1, k) / k)[:, None]
            new = list(range(count, count + k - 1))
            count += k - 1
            newV.append(V[a] + t * (V[b] - V[a]))
            q = P[a] + t * (P[b] - P[a])
            newP.append(q / np.linalg.norm(q, axis=1)[:, None])
            for edge, order in (((a, b), new), ((b, a), new[::-1])):
                if edge not in slots:
                    raise ValueError("a rim edge is not an edge of the sphere map")
                inserts[slots[edge]] = order
            longer += new
        out.append(np.array(longer, dtype=np.int64))
    if newV:
        V, P = np.concatenate([V] + newV), np.concatenate([P] + newP)
    F, parents, (V, P) = split_faces(F, inserts, [V, P])
    P = P / np.linalg.norm(P, axis=1)[:, None]
    return (np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int32), np.ascontiguousarray(P)), \
        labels[parents], out


def rim_pieces(length):
    """Parts each edge of a rim of ``length`` vertices is split into so that it has at least RIM_VERTICES."""
    return max(1, int(np.ceil(RIM_VERTICES / max(length, 1))))


def cap_points(handle):
    """The positions of a handle's cap vertices (the positive's own), as a set of tuples."""
    return {tuple(p) for cap in handle["caps"] for p in handle["vertices"][handle["faces"][cap["faces"]]]
            .reshape(-1, 3).tolist()}


def apart(chosen, source_handles, target_handles):
    """The pairs of ``chosen`` (cheapest first) whose caps touch no cheaper pair's caps on either side, and the
    others: two paired handles whose caps share a vertex (neighbouring holes whose strips meet) would sew two strips
    to one vertex, which no manifold mesh has."""
    kept, dropped, taken = [], [], (set(), set())
    for pair in sorted(chosen, key=lambda p: p[3]):
        points = cap_points(source_handles[pair[0]]), cap_points(target_handles[pair[1]])
        if points[0] & taken[0] or points[1] & taken[1]:
            dropped.append(pair)
            continue
        kept.append(pair)
        taken[0].update(points[0])
        taken[1].update(points[1])
    return kept, dropped


def plan_pairs(decomposed, turn, request):
    """The handles to pair: ([dict(source, target, swapped, cost, source_handle, target_handle)], note). ``request``:
    "auto" (automatic_pairs, less those whose caps touch a cheaper pair's, see apart; ``note`` says how many), "none",
    or a list of (source part, target part) (ValueError where two of them touch)."""
    (rs, ps), (rt, pt) = decomposed
    hs, ht = handles_of(rs["removal"]), handles_of(rt["removal"])
    fs, ft = surface_frame(*rs["removal"]["positive"]), surface_frame(*rt["removal"]["positive"])
    note = ""
    if isinstance(request, str):
        chosen = [] if request == "none" else automatic_pairs(hs, ht, fs, ft, turn)
        chosen, dropped = apart(chosen, hs, ht)
        if dropped:
            note = (f"{len(dropped)} more handle{'s' if len(dropped) > 1 else ''} could pair but touch a paired "
                    f"one's caps; they close and open")
    else:
        chosen = []
        for i, j in request:
            if hs[i] is None or ht[j] is None:
                raise ValueError(f"handle pair ({i + 1}, {j + 1}): a part has no two caps with one rim each")
            cost, swapped = pair_cost(hs[i], ht[j], fs, ft, turn)
            chosen.append((i, j, swapped, cost))
        _, dropped = apart(chosen, hs, ht)
        if dropped:
            i, j = dropped[0][:2]
            raise ValueError(f"handle pair ({i + 1}, {j + 1}): its caps touch another pair's; pair one of the two")
    return [{"source": i, "target": j, "swapped": swapped, "cost": cost, "source_handle": hs[i],
             "target_handle": ht[j]} for i, j, swapped, cost in chosen], note


def side_maps(pairs, pieces, side, mapped_surface):
    """One side's sphere maps with the paired handles' rims split to RIM_VERTICES or more: the positive's map with
    its face labels (2 h + c for cap c of pair h, -1 elsewhere) and, per pair, the part's map with its labels (-1 on
    the strip) and each cap's rim as rows of both maps (in the cap's orientation)."""
    key = "source" if side == 0 else "target"
    positive = mapped_surface(pieces[0])
    labels = np.full(len(positive[1]), -1, dtype=np.int64)
    on_positive_map, positive_faces = vertex_rows(pieces[0]), face_lookup(positive[1])
    chains, parts = [], []
    for h, pair in enumerate(pairs):
        handle, piece = pair[f"{key}_handle"], pieces[1 + pair[key]]
        part = mapped_surface(piece)
        part_labels = np.full(len(part[1]), -1, dtype=np.int64)
        rows = mapped_rows(piece)
        part_chains, centres = [], []
        part_faces = face_lookup(part[1])
        for c, cap in enumerate(handle["caps"]):
            corners = handle["faces"][cap["faces"]]
            face_labels(positive_faces, rows_at(on_positive_map, handle["vertices"][corners.ravel()]).reshape(-1, 3),
                        2 * h + c, labels)
            face_labels(part_faces, rows[corners], 2 * h + c, part_labels)
            chains.append(rows_at(on_positive_map, handle["vertices"][cap["rim"]]))
            part_chains.append(rows[cap["rim"]])
            centre = cap["centre"]
            centres.append((rows_at(on_positive_map, handle["vertices"][[centre]])[0], rows[centre])
                           if centre >= 0 else None)
        part, part_labels, part_chains = split_rims(part, part_labels, part_chains,
                                                    [rim_pieces(len(r)) for r in part_chains])
        parts.append({"map": part, "labels": part_labels, "rims": part_chains, "centres": centres})
    positive, labels, chains = split_rims(positive, labels, chains, [rim_pieces(len(r)) for r in chains])
    for h, part in enumerate(parts):
        part["positive_rims"] = chains[2 * h:2 * h + 2]
    return {"map": positive, "labels": labels, "parts": parts}


def pair_landmarks(pairs, maps, turn, frames):
    """Per pair, its landmarks as (k,2) rows of the two positives' maps and of the two parts' maps (both caps'
    centres and rim points, rim_pairs), and per cap the rim points' positions (i, j) in the two rim chains."""
    (cs, ss), (ct, st) = frames
    out = []
    for h, pair in enumerate(pairs):
        a, b = maps[0]["parts"][h], maps[1]["parts"][h]
        positive_rows, part_rows, matches = [], [], []
        for c in range(2):
            d = 1 - c if pair["swapped"] else c
            if a["centres"][c] is not None and b["centres"][d] is not None:
                positive_rows.append((a["centres"][c][0], b["centres"][d][0]))
                part_rows.append((a["centres"][c][1], b["centres"][d][1]))
            ra, rb = a["positive_rims"][c], b["positive_rims"][d]
            xs = ((maps[0]["map"][0][ra] - cs) / ss) @ turn.T
            xt = (maps[1]["map"][0][rb] - ct) / st
            matches.append(rim_pairs(xs, xt))
            for i, j in matches[-1]:
                positive_rows.append((ra[i], rb[j]))
                part_rows.append((a["rims"][c][i], b["rims"][d][j]))
        out.append((np.array(positive_rows, dtype=np.int32), np.array(part_rows, dtype=np.int32), matches))
    return out


def kabsch(X, Y):
    """The proper rotation R minimising sum |R x - y|^2."""
    u, _, vt = np.linalg.svd(Y.T @ X)
    return u @ np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))]) @ vt


def rim_rows(maps, pairs, h=None):
    """The rims a correspondence carries onto their partners (native warp_rims): of every pair on the positives'
    maps, or of pair h's two caps on its parts' maps, as (source rows, target rows, target centre row or -1)."""
    out = []
    for k in (range(len(pairs)) if h is None else [h]):
        a, b = maps[0]["parts"][k], maps[1]["parts"][k]
        rims, column = ("positive_rims", 0) if h is None else ("rims", 1)
        for c in range(2):
            d = 1 - c if pairs[k]["swapped"] else c
            centre = b["centres"][d][column] if b["centres"][d] is not None else -1
            out.append((a[rims][c].tolist(), b[rims][d].tolist(), int(centre)))
    return out


def strip_of(h, maps, pairs, rows, resolution):
    """Pair h's strip as (F, S, T): the source part's strip faces of the two parts' common mesh (landmarks met, rims
    carried onto rims), with source and target positions."""
    A, B = maps[0]["parts"][h]["map"], maps[1]["parts"][h]["map"]
    rotation = kabsch(A[2][rows[:, 0]], B[2][rows[:, 1]])
    common = module().morph_correspondence(*A, *B, rotation, resolution, -1, rows, rim_rows(maps, pairs, h))
    if not common["bijective"]:
        raise ValueError("the parts' common mesh is not a bijection of the sphere")
    F = np.asarray(common["faces"]).reshape(-1, 3)
    keep = maps[0]["parts"][h]["labels"][np.asarray(common["source_face"])] < 0
    return F[keep], np.asarray(common["source"]).reshape(-1, 3), np.asarray(common["target"]).reshape(-1, 3)


def sewn_positive(correspondence, maps, pairs, landmarks, resolution):
    """The morphing mesh with the pairs' handles (module notes): (F, S, T, origin) (sew), its target rims moved
    onto the target's (onto_target_rims)."""
    V = maps[0]["map"][0]
    rims = [V[r] for part in maps[0]["parts"] for r in part["positive_rims"]]
    strips = [strip_of(h, maps, pairs, part_rows, resolution) for h, (_, part_rows, _) in enumerate(landmarks)]
    F = np.asarray(correspondence["faces"]).reshape(-1, 3)
    keep = maps[0]["labels"][np.asarray(correspondence["source_face"])] < 0
    S = np.asarray(correspondence["source"]).reshape(-1, 3)
    T = np.asarray(correspondence["target"]).reshape(-1, 3)
    diag = float(np.linalg.norm(S.max(axis=0) - S.min(axis=0)))
    F, S, T, origin, at_rim = sew((F[keep], S, T), strips, rims, 1e-7 * diag)
    carried = [not why for why in correspondence["landmark_warp"]["rims_skipped"]]
    return F, S, onto_target_rims(T, at_rim, maps, pairs, landmarks, carried), origin


def on_triangles(X, V, F, tolerance):
    """Which points of X lie within ``tolerance`` of one of the triangles F of V (the native AABB tree query)."""
    if len(X) == 0:
        return np.zeros(0, dtype=bool)
    return module().distances_to_triangles(np.ascontiguousarray(X, dtype=np.float64),
                                           np.ascontiguousarray(V, dtype=np.float64),
                                           np.ascontiguousarray(F, dtype=np.int32)) <= tolerance


def onto_target_rims(T, at_rim, maps, pairs, landmarks, carried=None):
    """The morphing mesh's target positions with each paired rim on the target's rim and nothing on the target's
    caps. Where the correspondence carried a rim onto its partner (``carried``, per rim 2 h + c: a band of the
    native warp_rims), its vertices lie on the target rim and the points the common mesh added between them nearly
    so: each goes to the nearest point of the target rim. Elsewhere the correspondence meets the rim only at its
    landmarks, and between them the source rim's image strays onto the target's caps or off them: each rim point
    goes where its arc fraction falls on the target rim (piecewise linear between the landmarks' fractions). In both
    cases a vertex whose target lies on a target cap goes to the nearest point of that cap's rim. This changes the
    target shape only, and only there."""
    rim, tau = at_rim
    carried = [False] * (2 * len(pairs)) if carried is None else carried
    VA, VB = maps[0]["map"][0], maps[1]["map"][0]
    T = T.copy()
    diag = float(np.linalg.norm(np.ptp(VB, axis=0)))
    for h, pair in enumerate(pairs):
        for c in range(2):
            d = 1 - c if pair["swapped"] else c
            ra, rb = maps[0]["parts"][h]["positive_rims"][c], maps[1]["parts"][h]["positive_rims"][d]
            fs, ft = arc_fractions(VA[ra]), arc_fractions(VB[rb])
            mine = np.flatnonzero(rim == 2 * h + c)
            matches = sorted((fs[i], ft[j]) for i, j in landmarks[h][2][c])
            if carried[2 * h + c]:
                T[mine] = chain_point(VB[rb], rim_parameters(VB[rb], T[mine])[0])
            elif len(matches) < 3:
                continue
            else:
                x = np.array([m[0] for m in matches])
                y = np.unwrap(np.array([m[1] for m in matches]) * 2.0 * np.pi) / (2.0 * np.pi)
                xs, ys = np.concatenate([x - 1.0, x, x + 1.0]), np.concatenate([y - 1.0, y, y + 1.0])
                k = np.floor(tau[mine]).astype(np.int64) % len(ra)
                ahead = np.where(k + 1 < len(ra), fs[(k + 1) % len(ra)], 1.0)
                source_fraction = fs[k] + (tau[mine] - np.floor(tau[mine])) * (ahead - fs[k])
                T[mine] = closed_point(VB[rb], ft, np.interp(source_fraction, xs, ys))
            cap = maps[1]["map"][1][maps[1]["labels"] == 2 * h + d]
            corners = VB[cap]
            lo, hi = corners.reshape(-1, 3).min(axis=0), corners.reshape(-1, 3).max(axis=0)
            near = np.flatnonzero(np.all((T >= lo - 1e-9 * diag) & (T <= hi + 1e-9 * diag), axis=1) & (rim < 0))
            on_cap = near[on_triangles(T[near], VB, cap, 1e-9 * diag)]
            if len(on_cap):
                where, _ = rim_parameters(VB[rb], T[on_cap])
                T[on_cap] = chain_point(VB[rb], where)
    return T

