"""Benchmark: handle removal (genusmap.remove_handles) against one Cholesky solve of the same mesh's cotangent
Laplacian, on the closed genus-n shared meshes, three of them subdivided to 144k-321k faces, and generated plates with a
grid of holes (genus 4 to 25, and 100 and 144 a voxel between holes).

Per mesh: the time of remove_handles without and with the reconstruction check (the CGAL corefinement Booleans and
the Hausdorff sampling), the ratio of the first to the floor (one Cholesky solve: symbolic analysis, factorization,
one solve; CHOLMOD when built with it) measured in the same run, the ratio per handle, the parts (difference /
union), rounds, the reconstruction's genus and distance, and the mean crease across the caps' rims (Poisson caps
against flat fans on the same rims). The issue's target: at most 10x the floor for g <= 10, growing no worse than
linearly in g (the "per handle" column stays flat).

usage: /usr/bin/python3 bench/bench_handles.py [--quick]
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
sys.path.insert(0, str(ROOT / "tests"))
import genusmap  # noqa: E402
from floor import laplacian_solve  # noqa: E402
import shapes  # noqa: E402

BIG = [("fertility.off", 2), ("eight.off", 4), ("rocker-arm.obj", 2)]  # midpoint subdivisions: 144k to 321k faces

MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))
SHARED = ["bob_small.ply", "eight.off", "3holes.off", "knot2.off", "fertility.off", "rocker-arm.obj",
          "couplingdown.off"]


def timed(function):
    start = time.perf_counter()
    result = function()
    return time.perf_counter() - start, result


def run(name, V, F):
    floor, backend = laplacian_solve(V, F, runs=3)
    seconds, result = timed(lambda: genusmap.remove_handles(V, F, reconstruction=False))
    checked, full = timed(lambda: genusmap.remove_handles(V, F))
    g = result["genus"]
    kinds = result["kinds"]
    rounds = 1 + max([h["round"] for h in result["handles"]] or [0])
    rec = full["reconstruction"]
    crease = np.degrees(np.mean([h["rim_dihedral"] for h in result["handles"]] or [0.0]))
    fan = np.degrees(np.mean([h["fan_rim_dihedral"] for h in result["handles"]] or [0.0]))
    ratio = seconds / floor
    print(f"{name:22s} {len(F):>8,d} {g:>3d} {seconds:>8.3f} {checked:>8.3f} {floor:>8.4f} {ratio:>7.1f}x "
          f"{ratio / max(g, 1):>6.2f}x {kinds.count('difference'):>4d}/{kinds.count('union'):<4d} {rounds:>6d} "
          f"{rec['genus']:>5d} {rec['hausdorff_ratio']:>9.1e} {crease:>6.1f} {fan:>6.1f}", flush=True)
    return backend


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the shared meshes up to genus 3")
    args = parser.parse_args()
    print("remove_handles against one Laplacian Cholesky solve of the same mesh (the floor)\n")
    print(f"{'mesh':22s} {'faces':>8s} {'g':>3s} {'remove s':>8s} {'+check s':>8s} {'floor s':>8s} {'ratio':>8s} "
          f"{'per g':>7s} {'diff/union':>9s} {'rounds':>6s} {'rec g':>5s} {'Hausdorff':>9s} {'crease':>6s} "
          f"{'fans':>6s}")
    backend = None
    for name in SHARED[:3] if args.quick else SHARED:
        V, F = genusmap.read_mesh(str(MESHES / name))
        backend = run(name, V, F)
    if not args.quick:
        for name, times in BIG:
            V, F = genusmap.read_mesh(str(MESHES / name))
            for _ in range(times):
                V, F = shapes.midpoint_subdivide(V, F)
            run(f"{name} (x{4 ** times})", V, F)
        for n in (2, 3, 4, 5):
            V, F = shapes.voxel_triangles(shapes.hole_grid_cells(n, n, factor=2))
            run(f"hole grid {n}x{n} (x2)", V, F)
        for n in (10, 12):  # a voxel between holes: the crowded grids whose last handles need other loops
            V, F = shapes.voxel_triangles(shapes.hole_grid_cells(n, n))
            run(f"hole grid {n}x{n}", V, F)
    print(f"\nfloor backend: {backend}; ratio = remove s / floor s; crease and fans in degrees")


if __name__ == "__main__":
    main()
