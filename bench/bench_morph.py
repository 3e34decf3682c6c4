"""Benchmark: genus-n -> genus-m morphs (genusmap.morph) against one Cholesky solve of the larger mesh's cotangent
Laplacian, on the issue's pairs of shared meshes and one pair of subdivided meshes of more than 100k faces each.

Per pair: the set-up time (both decompositions with their certified spheres; the correspondence: alignment, common mesh,
refinement; how each part closes), the ratio of the set-up to the floor measured in the same run, the common mesh's
vertices, the time of one frame's Booleans (CGAL corefinement of the positive with the parts present, at the middle of
the closing phase, or of the opening phase when the source has no handle), and the Hausdorff distances of the first and
last frames to source and target over their diagonals (targets 0.2% and 0.5%), with the genus of every frame. Then each
pair again with 12 landmarks (tests/morph_landmarks.py): the correspondence's time with the landmark warp. The handles
paired (source part -> target part) and the morphing mesh's target gap (its target shape from the target, over the
diagonal, with only the paired handles open) and how many paired rims the correspondence carries onto their partners
whole are printed per pair, and each small pair with paired handles again without pairing (pairs="none") for the time it
costs.

usage: /usr/bin/python3 bench/bench_morph.py [--quick]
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
from genusmap.core import morph as morphs  # noqa: E402
from floor import laplacian_solve  # noqa: E402
import shapes  # noqa: E402
from morph_landmarks import spread_landmarks  # noqa: E402

MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))
PAIRS = [("eight.off", "bob_small.ply"), ("spot.obj", "bob_small.ply"), ("fertility.off", "rocker-arm.obj"),
         ("bob_small.ply", "spot.obj"), ("rocker-arm.obj", "bob_small.ply")]
BIG = (("fertility.off", 2), ("eight.off", 4))  # midpoint subdivisions: 144k and 162k faces


def load(name, subdivisions=0):
    V, F = genusmap.read_mesh(str(MESHES / name))
    for _ in range(subdivisions):
        V, F = shapes.midpoint_subdivide(V, F)
    return V, F


def run(label, source, target, pairs=None):
    floor, backend = laplacian_solve(*max(source, target, key=lambda m: len(m[1])), runs=3)
    small = len(source[1]) < 50000  # the genus of 9 frames for the small pairs, of the 2 ends for the big one
    start = time.perf_counter()
    result = genusmap.morph(source, target, frames=9 if small else 2, pairs=pairs)
    total = time.perf_counter() - start
    t = result["timings"]
    setup = t["decomposition"] + t["correspondence"] + t["parts"]
    a, b = result["phases"]
    u = 0.5 * a if a > 0 else 0.5 * (1.0 + b)
    start = time.perf_counter()
    morphs.frame_at(result, u)
    boolean = time.perf_counter() - start
    m = result["metrics"]
    genus = [f["genus"] for f in m["frames"]]
    faces = f"{len(source[1]):,d}/{len(target[1]):,d}"
    print(f"{label:34s} {faces:>17s} {m['source_genus']:>2d}->{m['target_genus']:<2d} {t['decomposition']:>7.2f} "
          f"{t['correspondence']:>7.2f} {floor:>7.4f} {setup / floor:>7.1f}x {m['correspondence']['vertices']:>8,d} "
          f"{boolean:>7.2f} {100 * m['hausdorff_first']:>8.1e} {100 * m['hausdorff_last']:>8.1e}  "
          f"{' '.join(map(str, genus))}  ({total:.1f} s)", flush=True)
    if result["pairs"]:
        paired = ", ".join(f"{i + 1}->{j + 1}" for i, j in result["pairs"])
        print(f"{'':34s} paired handles {paired}: target gap {100 * m['pairing']['target_gap']:.2f}% of the "
              f"diagonal, {m['pairing']['rims_carried']} of {2 * len(result['pairs'])} rims carried whole", flush=True)
    elif m["pairing"]["note"]:
        print(f"{'':34s} {m['pairing']['note']}", flush=True)
    return backend, result


def run_landmarks(label, source, target, plain, k):
    """The same pair with k landmarks: the correspondence's time against the one without, and the warp."""
    pairs = spread_landmarks(plain, source, target, k, shift=0.05)
    result = genusmap.morph(source, target, frames=0, landmarks=pairs)
    m = result["metrics"]["landmarks"]
    print(f"{label:34s} {k:>3d} landmarks: correspondence {result['timings']['correspondence']:.2f} s (without "
          f"{plain['timings']['correspondence']:.2f} s), {m['steps']} flow steps, largest move "
          f"{m['largest_move']:.2f} rad, worst landmark error {m['max_error']:.1e} of the diagonal, common V "
          f"{result['metrics']['correspondence']['vertices']:,d}", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the shared pairs")
    args = parser.parse_args()
    print("genusmap.morph: set-up against one Laplacian Cholesky solve of the larger mesh (the floor)\n")
    print(f"{'pair':34s} {'faces':>17s} {'g':>6s} {'decomp':>7s} {'corresp':>7s} {'floor s':>7s} {'setup':>8s} "
          f"{'common V':>8s} {'frame s':>7s} {'H first%':>8s} {'H last%':>8s}  genus per frame")
    backend, landmarked = None, []
    for a, b in PAIRS:
        source, target = load(a), load(b)
        backend, result = run(f"{a} -> {b}", source, target)
        landmarked.append((f"{a} -> {b}", source, target, result))
        if result["pairs"]:
            run(f"{a} -> {b} (pairs none)", source, target, pairs="none")
    if not args.quick:
        (a, sa), (b, sb) = BIG
        source, target = load(a, sa), load(b, sb)
        _, result = run(f"{a} x{4 ** sa} -> {b} x{4 ** sb}", source, target)
        landmarked.append((f"{a} x{4 ** sa} -> {b} x{4 ** sb}", source, target, result))
    print()
    for label, source, target, result in landmarked:
        run_landmarks(label, source, target, result, 12)
    print(f"\nfloor backend: {backend}")


if __name__ == "__main__":
    main()
