"""Benchmark: Cut Handles per mesh, against the tree-cotree cut graph and one Cholesky solve (the floor).

For each mesh: time per stage (field, Reeb graph, loops, smoothing, joining, verification), seam length divided by
sqrt(surface area) for Reeb + min-cut (Lee loops and Para-Graph meridians) and for the tree-cotree cut graph, and
the time of one Cholesky solve (analysis, factorization, one solve) of the same mesh's cotangent Laplacian (CHOLMOD
when built with it) in the same run.
Boundaries are linked by geodesic paths (default) and, for comparison, in Para-Graph's parameter domain.
Includes a >= 1M-face mesh (rocker-arm, genus 1, midpoint-subdivided), then generated high-genus shapes (plates with
an n x n grid of through holes, coarse and refined, and lattices of bars): the loop stage's time per genus x faces,
which stays flat where the loop search is near-linear in g x F.

usage: /usr/bin/python3 bench/bench_cut.py [--big-faces N] [--no-big] [--no-high-genus]
"""

import argparse
import os
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build")) / "python"))
sys.path.insert(0, str(ROOT / "bench"))
import genusmap  # noqa: E402
from bench_analyze import midpoint_subdivide  # noqa: E402
from floor import laplacian_solve  # noqa: E402

sys.path.insert(0, str(ROOT / "tests"))
from shapes import hole_grid_cells, lattice_cells, triangulate_quads, voxel_quads  # noqa: E402

MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))
NAMES = ["bob_small.ply", "eight.off", "couplingdown.off", "3holes.off", "fertility.off", "knot2.off",
         "rocker-arm.obj", "double-torus-3-holes.off", "elephant-with-holes.off", "holes.off", "spot.obj"]


def area(V, F):
    return 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum()


def run(name, V, F):
    scale = np.sqrt(area(V, F))
    floor, backend = laplacian_solve(V, F)
    rows = {}
    for label, kwargs in (("lee", {"mode": "lee"}), ("paragraph", {"mode": "paragraph"}),
                          ("param-join", {"mode": "lee", "join": "parameter"}), ("tree-cotree", {"tree_cotree": True})):
        t = time.perf_counter()
        r = genusmap.cut_handles(V, F, **kwargs)
        rows[label] = (time.perf_counter() - t, r)
    total, lee = rows["lee"]
    methods = ",".join(sorted({c["method"] for c in lee["components"]}))
    stages = {k: v for k, v in lee["timings"].items()
              if k in ("field", "reeb", "loops", "smoothing", "joining", "verify")}
    print(f"{name:26s} {len(F):>9,} {methods:>12s} "
          + " ".join(f"{rows[k][1]['seam_length'] / scale:>8.3f}"
                   for k in ("lee", "paragraph", "param-join", "tree-cotree"))
          + f" {total:>8.3f} {floor:>8.3f} {total / floor:>7.1f}x  "
          + " ".join(f"{k}={v:.3f}" for k, v in stages.items()))
    return backend


def high_genus():
    """The loop stage on generated shapes of growing genus: seconds and nanoseconds per genus x faces."""
    print(f"\n{'generated shape':26s} {'faces':>9s} {'genus':>6s} {'method':>12s} {'loops':>6s} {'cut s':>8s} "
          f"{'loops s':>8s} {'ns/(g*F)':>9s}")
    shapes = [(f"{n}x{n} hole grid" + (f" refined x{k}" if k > 1 else ""), hole_grid_cells(n, n, factor=k))
              for n, k in ((5, 1), (10, 1), (14, 1), (20, 1), (10, 2), (14, 2))]
    shapes += [(f"lattice {n}", lattice_cells(n)) for n in (2, 3, 4)]
    for name, cells in shapes:
        V, quads = voxel_quads(cells)
        F = triangulate_quads(quads)[0]
        t = time.perf_counter()
        r = genusmap.cut_handles(V, F)
        total = time.perf_counter() - t
        c = r["components"][0]
        loops = r["timings"].get("loops", 0.0)
        print(f"{name:26s} {len(F):>9,} {c['genus']:>6d} {c['method']:>12s} {c['loops']:>6d} {total:>8.3f} "
              f"{loops:>8.3f} {1e9 * loops / (c['genus'] * len(F)):>9.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--big-faces", type=int, default=1_000_000)
    parser.add_argument("--no-big", action="store_true")
    parser.add_argument("--no-high-genus", action="store_true")
    args = parser.parse_args()
    print("seam length / sqrt(area): Reeb + min-cut with Lee loops, with Para-Graph meridians, Lee loops with")
    print("Para-Graph's parameter-domain linking (p-join), and the tree-cotree cut graph;")
    print("time of the default cut (Lee) against one Laplacian Cholesky solve of the same mesh (the floor)\n")
    print(f"{'mesh':26s} {'faces':>9s} {'method':>12s} {'lee':>8s} {'paragr.':>8s} {'p-join':>8s} {'cotree':>8s} "
          f"{'cut s':>8s} {'floor s':>8s} {'ratio':>8s}  stages (s)")
    backend = None
    for name in NAMES:
        V, F = genusmap.read_mesh(MESHES / name)
        backend = run(name, V, F)
    if not args.no_big:
        V, F = genusmap.read_mesh(MESHES / "rocker-arm.obj")
        while len(F) < args.big_faces:
            V, F = midpoint_subdivide(V, F)
        run("rocker-arm (subdivided)", V, F)
    print(f"\nsolver: {backend}")
    if not args.no_high_genus:
        high_genus()


if __name__ == "__main__":
    main()
