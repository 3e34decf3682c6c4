"""The benchmarks' floor: one Cholesky solve of a mesh's cotangent Laplacian, timed by bench/laplacian_solve.cpp.

The executable is built on demand in the build directory (``cmake --build <build> --target laplacian_solve``); the
mesh goes to it as a triangle OFF file with every coordinate written exactly (17 significant digits).
"""

import json
import os
import pathlib
import subprocess
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build"))


def write_off(path, V, F):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(out, V, fmt="%.17g")
        np.savetxt(out, F, fmt="3 %d %d %d")


def binary():
    """The laplacian_solve executable, built if it is missing or out of date; RuntimeError if it cannot be built."""
    build = subprocess.run(["cmake", "--build", str(BUILD), "--target", "laplacian_solve"],
                           capture_output=True, text=True)
    path = BUILD / "bench" / "laplacian_solve"
    if build.returncode != 0 or not path.exists():
        tail = (build.stdout + build.stderr).strip().splitlines()[-1:] or ["?"]
        raise RuntimeError(f"could not build laplacian_solve: {tail[0][:200]}")
    return path


def laplacian_solve(V, F, runs=1, budget=5.0):
    """(least seconds of up to ``runs`` solves that stop once they add up to ``budget`` seconds, solver backend)."""
    with tempfile.TemporaryDirectory(prefix="genusmap-floor-") as tmp:
        path = os.path.join(tmp, "mesh.off")
        write_off(path, np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64))
        run = subprocess.run([str(binary()), path, str(runs), str(budget)], capture_output=True, text=True)
    try:
        report = json.loads(run.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        raise RuntimeError(f"laplacian_solve failed ({run.returncode}): {run.stderr.strip()[-200:]}") from None
    if "error" in report:
        raise RuntimeError(f"laplacian_solve: {report['error']}")
    return float(report["seconds"]), report["backend"]
