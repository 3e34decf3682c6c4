# SPDX-License-Identifier: GPL-3.0-or-later
"""A genus-n mesh as n + 1 spheres (Lee et al.): the positive mesh and one negative mesh per handle, each with the
float32 positions of its own ``Sphere`` shape key, checked the way a single sphere is. bpy-free: the add-on's writer
and the command line both use it."""

from dataclasses import dataclass

import numpy as np

from . import api
from . import sphere_keys
from .report import plural


@dataclass
class Piece:
    role: str  # "positive", "difference" or "union"
    vertices: np.ndarray  # (n,3) float64, the caller's frame
    faces: np.ndarray  # (m,3) int32
    key: np.ndarray  # (n,3) float32 sphere positions (centred on the piece, its RMS radius)
    stored_flips: int  # triangles not positive in those float32 positions
    sphere: dict  # the spherical_embedding result of the piece
    mode: str = "conformal"  # the mode its sphere was mapped in


def genus(V, F):
    """Total genus of the mesh's orientable components (``api.analyze``)."""
    return int(sum(c["genus"] for c in api.analyze(V, F)["components"] if c["orientable"]))


def frame_topology(V, F):
    """Closed, manifold (nothing to repair), shells and genus of a solid, e.g. a morph's frame (``api.analyze``)."""
    report = api.analyze(V, F)
    return {"closed": bool(report["closed"]), "manifold": not report["repairs"], "shells": len(report["components"]),
            "genus": int(report["genus"]), "orientable": bool(report["orientable"]),
            "repairs": [r.get("kind", str(r)) if isinstance(r, dict) else str(r) for r in report["repairs"]]}


def genus_n_pieces(V, F, name, mode="conformal", iterations=None, progress=None, holes="fill"):
    """``api.genus_n_sphere`` of ``V``, ``F`` (``holes`` as there) and its pieces with their shape key positions:
    ``(result, pieces)``, the positive first. Raises ValueError / RuntimeError naming ``name`` when a handle cannot
    be removed, the reconstruction check fails or some piece's sphere map is not a certified bijection."""
    try:
        result = api.genus_n_sphere(V, F, mode=mode, iterations=iterations, progress=progress, holes=holes)
    except (ValueError, RuntimeError) as error:
        raise type(error)(f"'{name}': {error}") from error
    removal = result["removal"]
    if not removal["reconstruction"]["ok"]:
        raise RuntimeError(f"'{name}': the positive and negative meshes do not make the mesh again: "
                           f"{removal['reconstruction']['error']}")
    if not result["bijective"]:
        raise RuntimeError(f"'{name}': a piece's sphere map is not a certified bijection")
    roles = ["positive"] + list(removal["kinds"])
    pieces = []
    for index, (role, (PV, PF)) in enumerate(zip(roles, [removal["positive"]] + list(removal["negatives"]))):
        sphere = result["spheres"][index]
        key, flips = sphere_keys.sphere_key_positions(PV, sphere, name)
        used = mode
        if flips and mode != "area_balanced":
            # a triangle too thin for the float32 key at the piece's place: the area-balanced map spreads it
            again = api.spherical_embedding(PV, PF, mode="area_balanced", iterations=iterations)
            again_key, again_flips = sphere_keys.sphere_key_positions(PV, again, name)
            if again["bijective"] and again_flips < flips:
                sphere, key, flips, used = again, again_key, again_flips, "area_balanced"
                result["spheres"][index] = again
        pieces.append(Piece(role, PV, PF, key, flips, sphere, used))
    return result, pieces


def pieces_summary_line(result, pieces, name=None):
    """One line for a genus-n sphere set: pieces, certificates, reconstruction, cap creases, float32 flips."""
    removal = result["removal"]
    kinds = removal["kinds"]
    rec = removal["reconstruction"]
    handles = removal["handles"]
    parts = [f"genus {removal['genus']}: 1 positive + {plural(len(kinds), 'negative')} "
             f"({kinds.count('difference')} difference, {kinds.count('union')} union)",
             f"{plural(len(pieces), 'sphere')} " + ("bijective" if result["bijective"] else "NOT all bijective")]
    if rec["computed"]:
        parts.append(f"reconstruction genus {rec['genus']}, within {100.0 * rec['hausdorff_ratio']:.2g}% of the "
                     "diagonal")
    if handles:
        crease = np.degrees(np.mean([h["rim_dihedral"] for h in handles]))
        fan = np.degrees(np.mean([h["fan_rim_dihedral"] for h in handles]))
        parts.append(f"cap crease {crease:.0f} deg (flat fans {fan:.0f} deg)")
    flips = sum(p.stored_flips for p in pieces)
    if flips:
        parts.append(f"{plural(flips, 'triangle')} flipped in float32")
    text = ", ".join(parts)
    return f"{name}: {text}" if name else text
