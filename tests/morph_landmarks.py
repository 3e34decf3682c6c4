"""Landmark pairs for morph tests and benchmarks: vertices spread over the source's positive, each paired with the
target vertex near where the morph without landmarks takes it, moved a little, so the landmark warp has work to do
but the pairs stay in the same order on both shapes (as an artist's would)."""

import numpy as np


def positive_vertices(V, VP):
    """The vertices of V that are vertices of the positive VP (exactly: the decomposition keeps their positions)."""
    on = {tuple(p) for p in VP}
    return np.array([i for i, p in enumerate(V) if tuple(p) in on])


def spread_landmarks(result, source, target, k, shift, seed=0):
    """k source vertices spread over the source positive (farthest points), each paired with the target positive's
    vertex nearest to where the unlandmarked morph takes it, moved by up to ``shift`` of the target's diagonal."""
    rng = np.random.default_rng(seed)
    (VA, _), (VB, _) = result["positives"]
    on_source, on_target = positive_vertices(source[0], VA), positive_vertices(target[0], VB)
    positive = result["pieces"][0]
    chosen = [int(on_source[0])]
    distance = np.linalg.norm(source[0][on_source] - source[0][chosen[0]], axis=1)
    for _ in range(k - 1):
        chosen.append(int(on_source[np.argmax(distance)]))
        distance = np.minimum(distance, np.linalg.norm(source[0][on_source] - source[0][chosen[-1]], axis=1))
    diag = np.linalg.norm(np.ptp(target[0], axis=0))
    pairs = []
    for s in chosen:
        row = int(np.argmin(np.linalg.norm(positive["basis"] - source[0][s], axis=1)))
        wanted = positive["key"][row] + shift * diag * rng.normal(size=3) / np.sqrt(3.0)
        pairs.append((s, int(on_target[np.argmin(np.linalg.norm(target[0][on_target] - wanted, axis=1))])))
    return np.array(pairs)
