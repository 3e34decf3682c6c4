"""Benchmark: read and analyse a >= 1M-face mesh, time per stage, against a numpy floor in the same run.

The mesh is a shared genus-1 mesh (rocker-arm, 20k faces) refined by midpoint subdivision (1 -> 4 triangles) until
it has at least --faces faces, written as binary PLY, then read back with genusmap.read_mesh and analysed.
The floor is numpy computing only the Euler characteristic of the same triangles (sort + unique of the edges):
the least any exact topology count has to do. Prints seconds per stage and ratios.

usage: /usr/bin/python3 bench/bench_analyze.py [--mesh PATH] [--faces N] [--repeat K]
"""

import argparse
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build")) / "python"))
sys.path.insert(0, str(ROOT / "tests"))
import genusmap  # noqa: E402
from shapes import midpoint_subdivide  # noqa: E402,F401  (bench_cut, bench_unwrap, bench_sphere import it from here)


def write_binary_ply(path, V, F):
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(V)}\nproperty float x\n"
              f"property float y\nproperty float z\nelement face {len(F)}\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    face_records = np.zeros(len(F), dtype=[("n", "u1"), ("v", "<i4", (3,))])
    face_records["n"] = 3
    face_records["v"] = F
    with open(path, "wb") as out:
        out.write(header)
        out.write(V.astype("<f4").tobytes())
        out.write(face_records.tobytes())


def euler_floor(V, F):
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    keys = edges[:, 0].astype(np.int64) << 32 | edges[:, 1]
    return len(np.unique(F)) - len(np.unique(keys)) + len(F)


def best_of(k, fn):
    times, result = [], None
    for _ in range(k):
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
    return min(times), result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mesh", default=str(ROOT.parent / "shared" / "meshes" / "rocker-arm.obj"))
    parser.add_argument("--faces", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    V, F = genusmap.read_mesh(args.mesh)
    while len(F) < args.faces:
        V, F = midpoint_subdivide(V, F)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "big.ply")
        write_binary_ply(path, V, F)
        size_mb = os.path.getsize(path) / 1e6
        t_read, (V, F) = best_of(args.repeat, lambda: genusmap.read_mesh(path))
    t_analyze, report = best_of(args.repeat, lambda: genusmap.analyze(V, F))
    t_floor, chi = best_of(args.repeat, lambda: euler_floor(V, F))
    assert chi == report["euler_characteristic"], (chi, report["euler_characteristic"])

    print(f"mesh: {pathlib.Path(args.mesh).name} subdivided to {len(V):,} vertices, {len(F):,} faces "
          f"({size_mb:.0f} MB binary PLY); genus {report['genus']}, chi {report['euler_characteristic']}")
    print(f"{'stage':<28}{'seconds':>10}")
    print(f"{'read_mesh (OpenMesh PLY)':<28}{t_read:>10.3f}")
    for stage, seconds in report["timings"].items():
        print(f"{'  analyze: ' + stage:<28}{seconds:>10.3f}")
    print(f"{'analyze (total)':<28}{t_analyze:>10.3f}")
    print(f"{'floor: numpy Euler only':<28}{t_floor:>10.3f}")
    print(f"ratio analyze / floor: {t_analyze / t_floor:.2f}x   (analyze also validates, repairs, orients, "
          f"builds the half-edge mesh and walks boundaries)")
    print(f"analysis at 1M faces: {t_analyze * 1e6 / len(F):.3f} s per million faces (target well under 2 s)")


if __name__ == "__main__":
    main()
