# SPDX-License-Identifier: GPL-3.0-or-later
"""From a ``spherical_embedding`` result to what an object stores: sphere positions per vertex of the user's mesh,
sized and placed so that a shape key morphs the object into its sphere in place, checked as float32 (what a shape
key holds). bpy-free: the add-on's writer and the command line both use it."""

import numpy as np

from .report import plural


def sphere_frame(V):
    """Centre and radius of an object's sphere: the centroid of its vertices and their RMS distance from it (a
    single point, or no vertices: radius 1)."""
    V = np.asarray(V, dtype=np.float64)
    if len(V) == 0:
        return np.zeros(3), 1.0
    centre = V.mean(axis=0)
    radius = float(np.sqrt(np.mean(np.sum((V - centre) ** 2, axis=1))))
    return centre, radius if radius > 0.0 and np.isfinite(radius) else 1.0


def chordal_flips(P, F, centre=None):
    """Triangles of ``F`` whose chordal triangle over the points ``P`` (around ``centre``) is not positively
    oriented against the outward normal."""
    P = np.asarray(P, dtype=np.float64)
    if centre is not None:
        P = P - np.asarray(centre, dtype=np.float64)
    F = np.asarray(F)
    det = np.einsum("ij,ij->i", P[F[:, 0]], np.cross(P[F[:, 1]], P[F[:, 2]]))
    return int(np.count_nonzero(~(det > 0.0)))


def sphere_key_positions(V, result, name="mesh"):
    """Per vertex of ``V`` (the arrays ``spherical_embedding`` was given) its sphere position in ``V``'s frame, as
    float32 values, and how many triangles are not positive in those float32 positions. Each component's sphere is
    centred on that component's vertices with their RMS distance as radius (``sphere_frame``), so a shape key morphs
    every piece into its own sphere in place. A vertex no face uses keeps its own position. Raises ValueError naming
    ``name`` when the repair split a vertex into several sphere points (a non-manifold vertex: one shape key cannot hold
    both)."""
    V = np.asarray(V, dtype=np.float64)
    origin = np.asarray(result["vertex_origin"])
    counts = np.bincount(origin, minlength=len(V))
    if np.any(counts > 1):
        vertex = int(np.flatnonzero(counts > 1)[0])
        raise ValueError(f"'{name}': vertex {vertex} (and {plural(int(np.count_nonzero(counts > 1)) - 1, 'other')}) "
                         "is split by the repair into several surface points (a non-manifold vertex), so it has no "
                         "single sphere position; separate the pieces that meet there first")
    P = np.asarray(result["positions"], dtype=np.float64)
    component = np.asarray(result["vertex_component"])
    faces = np.asarray(result["faces"])
    face_component = component[faces[:, 0]]
    positions = V.copy()
    frames = {}
    for c in np.unique(component):
        rows = np.flatnonzero(component == c)
        frames[c] = sphere_frame(V[origin[rows]])
        positions[origin[rows]] = frames[c][0] + frames[c][1] * P[rows]
    stored = positions.astype(np.float32)
    flips = 0
    for c, (centre, _) in frames.items():
        own = origin[faces[face_component == c]]
        flips += chordal_flips(stored.astype(np.float64), own, centre=np.float32(centre).astype(np.float64))
    return stored, flips


def sphere_summary_line(result, name=None, stored_flips=None):
    """One line for a sphere map: components, certificate, distortion, and the triangles flipped once stored."""
    metrics = result["metrics"]
    parts = [plural(len(result["components"]), "sphere"),
             "bijective" if result["bijective"] else "NOT a certified bijection",
             f"quasi-conformal {metrics['quasi_conformal_mean']:.3g}",
             f"area distortion {metrics['area_distortion']:.3g}"]
    if stored_flips:
        parts.append(f"{plural(stored_flips, 'triangle')} flipped in float32")
    text = ", ".join(parts)
    return f"{name}: {text}" if name else text
