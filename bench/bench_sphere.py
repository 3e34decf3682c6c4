"""Benchmark: genus-0 spherical embeddings against one Cholesky solve of the same mesh's cotangent Laplacian.

For each mesh, in both modes: the time of genusmap.spherical_embedding (best of up to 5 runs within 5 s), its
stages, the certificate (bijective, flipped triangles) and the distortion (quasi-conformal mean, area distortion,
symmetric Dirichlet), with the ratio of the time to the floor (one Cholesky solve: symbolic analysis,
factorization and one solve, CHOLMOD when built with it) measured in the same run. Meshes: spot, spot
midpoint-subdivided to >= 250k and >= 1M faces, and generated hard cases (a 1e4 area range, needles, an 80:1
capsule).

usage: /usr/bin/python3 bench/bench_sphere.py [--no-big] [--modes conformal,area_balanced]
"""

import argparse
import os
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build")) / "python"))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "tests"))
import genusmap  # noqa: E402
from bench_analyze import midpoint_subdivide  # noqa: E402
from floor import laplacian_solve  # noqa: E402
import shapes  # noqa: E402

MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))


def best_time(function, runs=5, budget=5.0):
    best, spent, result = float("inf"), 0.0, None
    for _ in range(runs):
        start = time.perf_counter()
        result = function()
        elapsed = time.perf_counter() - start
        best, spent = min(best, elapsed), spent + elapsed
        if spent > budget:
            break
    return best, result


def run(name, V, F, modes):
    floor, backend = laplacian_solve(V, F, runs=3)
    for mode in modes:
        seconds, result = best_time(lambda: genusmap.spherical_embedding(V, F, mode=mode))
        m = result["metrics"]
        stages = " ".join(f"{k}={v:.3f}" for k, v in result["timings"].items() if v >= 0.0005)
        print(f"{name:24s} {len(F):>9,d} {mode:>13s} {seconds:>8.3f} {floor:>8.3f} {seconds / floor:>6.1f}x "
              f"{'yes' if result['bijective'] else 'NO':>4s} {m['flipped']:>5d} {m['quasi_conformal_mean']:>7.3f} "
              f"{m['area_distortion']:>9.3g} {m['symmetric_dirichlet']:>9.3g}  {stages}", flush=True)
    return backend


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-big", action="store_true", help="leave out the >= 250k and >= 1M face meshes")
    parser.add_argument("--modes", default="conformal,area_balanced")
    args = parser.parse_args()
    modes = args.modes.split(",")
    print("spherical_embedding against one Laplacian Cholesky solve of the same mesh (the floor)\n")
    print(f"{'mesh':24s} {'faces':>9s} {'mode':>13s} {'sphere s':>8s} {'floor s':>8s} {'ratio':>7s} "
          f"{'bij':>4s} {'flips':>5s} {'QC mean':>7s} {'area dist':>9s} {'sym Dir':>9s}  stages (s)")
    V, F = genusmap.read_mesh(MESHES / "spot.obj")
    backend = run("spot", V, F, modes)
    for name, (V2, F2) in [("graded sphere 1e4", shapes.graded_sphere(4, 1e4)),
                           ("needle sphere", shapes.needle_sphere(2, 7)),
                           ("capsule 80:1", shapes.capsule(80.0, along=320))]:
        run(name, V2, F2, modes)
    if not args.no_big:
        for target in (250_000, 1_000_000):
            Vb, Fb = V, F
            while len(Fb) < target:
                Vb, Fb = midpoint_subdivide(Vb, Fb)
            run(f"spot (subdivided)", Vb, Fb, modes)
    print(f"\nfloor backend: {backend}")


if __name__ == "__main__":
    main()
