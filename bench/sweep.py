#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The behaviour sweep: analyze, cut_handles and unwrap (auto, mvc, conformal) on every shared mesh, one line per
mesh and tool with the topology, a digest of the seams and the metrics. Run it before and after a change that must
not change results and diff the two outputs:

    /usr/bin/python3 bench/sweep.py > before.txt     # ... change, rebuild ...
    /usr/bin/python3 bench/sweep.py > after.txt && diff before.txt after.txt

Options: --meshes DIR (default ../shared/meshes), --build DIR (default build), --only NAME[,NAME] (file stems).
Timings are left out on purpose: the output depends only on the results.
"""

import argparse
import hashlib
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def digest(pairs):
    """A short digest of a set of vertex pairs (order and direction ignored)."""
    import numpy as np

    pairs = np.sort(np.asarray(pairs, dtype=np.int64).reshape(-1, 2), axis=1)
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))] if len(pairs) else pairs
    return hashlib.sha1(pairs.tobytes()).hexdigest()[:12]


def metrics_text(metrics):
    keys = ("flipped", "overlaps", "charts", "quasi_conformal_mean", "quasi_conformal_max", "symmetric_dirichlet",
            "l2_stretch", "seam_length")
    return " ".join(f"{key}={metrics[key]:.9g}" if isinstance(metrics.get(key), float) else f"{key}={metrics.get(key)}"
                    for key in keys)


def sweep_mesh(genusmap, path):
    V, F, tri_polygon = genusmap.read_mesh(str(path), polygons=True)
    lines = []
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    lines.append(f"analyze genus={report['genus']} loops={report['boundary_loops']} "
                 f"components={len(report['components'])} orientable={report['orientable']} "
                 f"repairs={sorted(r['kind'] for r in report['repairs'])}")
    if report["orientable"]:
        cut = genusmap.cut_handles(V, F, tri_polygon=tri_polygon)
        methods = ",".join(component["method"] for component in cut["components"])
        lines.append(f"cut seams={len(cut['seams'])} digest={digest(cut['seams'])} methods={methods} "
                     f"length={cut['seam_length']:.9g}")
    for method in ("auto", "mvc", "conformal"):
        try:
            result = genusmap.unwrap(V, F, tri_polygon=tri_polygon, method=method)
        except ValueError as error:
            lines.append(f"unwrap-{method} refused: {error}")
            continue
        lines.append(f"unwrap-{method} seams={len(result['seams'])} digest={digest(result['seams'])} "
                     f"{metrics_text(result['metrics'])}")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", default=str(ROOT.parent / "shared" / "meshes"))
    parser.add_argument("--build", default=os.environ.get("GENUSMAP_BUILD", str(ROOT / "build")))
    parser.add_argument("--only", default="")
    args = parser.parse_args()
    sys.path.insert(0, str(pathlib.Path(args.build) / "python"))
    import genusmap

    meshes = pathlib.Path(args.meshes)
    files = sorted(p for p in list(meshes.glob("*")) + list(meshes.glob("messy/*"))
                   if p.suffix.lower() in (".obj", ".off", ".ply", ".stl"))
    only = {name for name in args.only.split(",") if name}
    for path in files:
        if only and path.stem not in only:
            continue
        name = str(path.relative_to(meshes))
        for line in sweep_mesh(genusmap, path):
            print(f"{name}: {line}", flush=True)


if __name__ == "__main__":
    main()
