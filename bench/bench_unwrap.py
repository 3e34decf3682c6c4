"""Benchmark: genusmap.unwrap against Blender's and CGAL's parameterizations, with one Cholesky solve as floor.

Meshes: camelhead (a disk), rocker-arm (genus 1), elephant-with-holes (genus 3 and 106 holes, 105 of them kept inside
its one chart), a generated torus with 131,072 faces and two seam loops (one meridian, one longitude), and rocker-arm
midpoint-subdivided to >= 1M faces (cut by genusmap). Every tool gets the same seams:

- genusmap.unwrap's default, the whole pipeline in one call: its own handle cut and cone seams (seams=None), or the
  given seams (torus); its seams are then given to every other row. Also the default refined to convergence
  (target_energy=0), without cones (max_cones=0) and the conformal method;
- Blender 3.4 bpy.ops.uv.unwrap(method=ANGLE_BASED | CONFORMAL, margin=0.0), run headless by
  bench/blender_unwrap_peer.py in its own Blender process (only the operator is timed);
- CGAL 5.5 Surface_mesh_parameterization (bench/cgal_parameterize.cpp, built on demand): mean value coordinates with
  a circular border, and LSCM, on the disk genusmap.cut_open(V, F, seams) makes (only parameterize() is timed; only
  when the cut mesh is one disk);
- the floor: one Cholesky solve of the same mesh's cotangent Laplacian (analysis, factorization and one solve;
  CHOLMOD when built with it).

Every UV result is scored by genusmap.uv_metrics(V, F, uv) on the input triangles, so all rows share one metric.
Times are the best of up to 7 runs that add up to less than 5 s (genusmap, the floor and Blender alike; CGAL once).
"x B.conf" = Blender CONFORMAL's seconds / the row's seconds (how many times faster); "x floor" = the row's seconds /
the floor. Targets are reported, not asserted: lower symmetric Dirichlet than Blender ABF, whole cut + unwrap <= 4x
the floor (the speed-up over Blender CONFORMAL is printed, with no target: it would need less than one solve).

usage: /usr/bin/python3 bench/bench_unwrap.py [--meshes camelhead,rocker,elephant,torus,big] [--skip-blender]
                                             [--skip-cgal] [--timeout 600] [--json out.json]
"""

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build"))
sys.path.insert(0, str(BUILD / "python"))
sys.path.insert(0, str(ROOT / "bench"))
import genusmap  # noqa: E402
from bench_analyze import midpoint_subdivide  # noqa: E402
from floor import laplacian_solve, write_off  # noqa: E402

MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))
ALL_MESHES = ("camelhead", "rocker", "elephant", "torus", "big")
METRIC_KEYS = ("flipped", "overlaps", "quasi_conformal_mean", "symmetric_dirichlet", "l2_stretch")


# ---------------------------------------------------------------------------------------------- meshes and seams


def torus(n=256, major=1.0, minor=0.4):
    """An n x n quad grid on a torus, each quad split into two triangles (2 n^2 faces), and the seams of one
    meridian loop (i = 0) and one longitude loop (j = 0), which cut it open into one disk."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    u, v = 2 * np.pi * i / n, 2 * np.pi * j / n
    V = np.stack([(major + minor * np.cos(v)) * np.cos(u), (major + minor * np.cos(v)) * np.sin(u),
                  minor * np.sin(v)], axis=-1).reshape(-1, 3)
    index = lambda a, b: (a % n) * n + (b % n)  # noqa: E731
    a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    k = np.arange(n)
    meridian = np.stack([index(0, k), index(0, k + 1)], axis=1)   # around the tube at u = 0
    longitude = np.stack([index(k, 0), index(k + 1, 0)], axis=1)  # around the hole at v = 0
    return V, F.astype(np.int32), np.concatenate([meridian, longitude]).astype(np.int32)


def load(name, big_faces):
    """(label, V, F, the seams to use or None to let genusmap cut)."""
    if name == "camelhead":
        V, F = genusmap.read_mesh(MESHES / "camelhead.off")
        return "camelhead", V, F, None
    if name == "rocker":
        V, F = genusmap.read_mesh(MESHES / "rocker-arm.obj")
        return "rocker-arm", V, F, None
    if name == "elephant":
        V, F = genusmap.read_mesh(MESHES / "elephant-with-holes.off")
        return "elephant-with-holes", V, F, None
    if name == "torus":
        V, F, seams = torus()
        return "torus", V, F, seams
    if name == "big":
        V, F = genusmap.read_mesh(MESHES / "rocker-arm.obj")
        while len(F) < big_faces:
            V, F = midpoint_subdivide(V, F)
        return "rocker-arm/64", V, F, None
    raise SystemExit(f"unknown mesh {name!r}; choose from {','.join(ALL_MESHES)}")


def corner_uv(F, cut, uv_vertex):
    """Per-corner UVs (m,3,2) of the input triangles from per-vertex UVs of the cut mesh (cut_open's result).
    Triangles the cut left out keep the UV of some copy of each of their vertices."""
    Fc, face_origin, vertex_origin = cut["F"], cut["face_origin"], cut["vertex_origin"]
    by_input_vertex = np.zeros((int(max(F.max(), vertex_origin.max())) + 1, 2))
    by_input_vertex[vertex_origin] = uv_vertex
    uv = by_input_vertex[F]
    original = F[face_origin]                                   # (m',3) input vertices, input corner order
    copies = vertex_origin[Fc]                                  # (m',3) input vertices, cut corner order
    corner = (original[:, :, None] == copies[:, None, :]).argmax(axis=2)
    uv[face_origin] = uv_vertex[np.take_along_axis(Fc, corner, axis=1)]
    return uv


def signed_uv_areas(uv):
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def numpy_metrics(V, F, uv):
    """The DESIGN.md distortion terms computed independently in numpy, treating the whole UV map as one chart
    (UV scaled so total UV area = total 3D area; area-weighted means). Used to cross-check uv_metrics."""
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    normal = np.cross(e1, e2)
    area = 0.5 * np.linalg.norm(normal, axis=1)
    length = np.linalg.norm(e1, axis=1)
    x = e1 / length[:, None]
    y = np.cross(normal / (2 * area)[:, None], x)
    # 3D triangle in its own plane: p1 = (length, 0), p2 = (e2.x, e2.y); J = [u1-u0 u2-u0] [p1 p2]^-1
    p2x, p2y = (e2 * x).sum(1), (e2 * y).sum(1)
    uv_area = signed_uv_areas(uv)
    scale = np.sqrt(area.sum() / np.abs(uv_area).sum())
    du1, du2 = scale * (uv[:, 1] - uv[:, 0]), scale * (uv[:, 2] - uv[:, 0])
    # inverse of [[length, p2x], [0, p2y]]
    a = du1[:, 0] / length
    b = (du2[:, 0] - a * p2x) / p2y
    c = du1[:, 1] / length
    d = (du2[:, 1] - c * p2x) / p2y
    q, r = np.hypot((a + d) / 2, (c - b) / 2), np.hypot((a - d) / 2, (c + b) / 2)
    s1, s2 = q + r, np.abs(q - r)
    flipped = uv_area <= 0
    weight = area / area.sum()
    with np.errstate(divide="ignore", invalid="ignore"):
        return {"flipped": int(flipped.sum()),
                "quasi_conformal_mean": float((weight * s1 / s2).sum()),
                "symmetric_dirichlet": float((weight * (s1 ** 2 + s2 ** 2 + s1 ** -2.0 + s2 ** -2.0)).sum()),
                "l2_stretch": float(np.sqrt((weight * (s1 ** -2.0 + s2 ** -2.0) / 2).sum()))}


# ---------------------------------------------------------------------------------------------- the peers


def blender_peer(V, F, seams, method, tmp, timeout):
    """(seconds, uv, note) of Blender's unwrap in a fresh headless Blender; seconds is None on failure/timeout."""
    blender = shutil.which("blender")
    if blender is None:
        return None, None, "no blender on PATH"
    path_in, path_out = os.path.join(tmp, "blender_in.npz"), os.path.join(tmp, f"blender_{method}.npz")
    np.savez(path_in, V=V, F=F, seams=seams)
    command = [blender, "--background", "--factory-startup", "--python-exit-code", "1",
               "--python", str(ROOT / "bench" / "blender_unwrap_peer.py"), "--", path_in, path_out, method]
    try:
        run = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, None, f"timeout ({timeout:.0f} s)"
    if run.returncode != 0 or not os.path.exists(path_out):
        last = (run.stderr.strip() or run.stdout.strip()).splitlines()[-1:] or ["?"]
        return None, None, f"blender failed ({run.returncode}): {last[0][:100]}"
    result = np.load(path_out)
    return float(result["seconds"]), result["uv"], None


def cgal_binary(explicit):
    """The cgal_parameterize executable: --cgal-binary, or built on demand in the build directory."""
    if explicit:
        return explicit, None
    build = subprocess.run(["cmake", "--build", str(BUILD), "--target", "cgal_parameterize"],
                           capture_output=True, text=True)
    binary = BUILD / "bench" / "cgal_parameterize"
    if build.returncode != 0 or not binary.exists():
        tail = (build.stdout + build.stderr).strip().splitlines()[-1:] or ["?"]
        return None, f"could not build cgal_parameterize: {tail[0][:120]}"
    return str(binary), None


def cgal_peer(binary, off_path, method, tmp, timeout):
    """(seconds, per-vertex uv of the cut mesh, note)."""
    path_out = os.path.join(tmp, f"cgal_{method}.uv")
    try:
        run = subprocess.run([binary, method, off_path, path_out], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, None, f"timeout ({timeout:.0f} s)"
    try:
        report = json.loads(run.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return None, None, f"cgal_parameterize failed ({run.returncode}): {run.stderr.strip()[-100:]}"
    if not report.get("ok"):
        return None, None, f"CGAL: {report.get('status')}"
    return float(report["seconds"]), np.fromfile(path_out, dtype="<f8").reshape(-1, 2), None


# ---------------------------------------------------------------------------------------------- one mesh


REPEATS, BUDGET = 7, 5.0


def best_of(timed, repeats=REPEATS, budget=BUDGET):
    """The least of up to `repeats` calls of timed() -> seconds, stopping once they add up to `budget` seconds (so a
    big mesh runs once). Every tool is timed this way (Blender's peer in its own process), against machine noise."""
    best, spent = float("inf"), 0.0
    for _ in range(repeats):
        seconds = timed()
        best, spent = min(best, seconds), spent + seconds
        if spent >= budget:
            break
    return best


def score(V, F, uv):
    """uv_metrics on the input triangles plus an independent numpy count of non-positive UV areas."""
    metrics = dict(genusmap.uv_metrics(V, F, uv))
    metrics["numpy"] = numpy_metrics(V, F, uv)
    return metrics


def run_mesh(name, args, tmp, cgal):
    label, V, F, given = load(name, args.big_faces)
    info = {"mesh": label, "faces": int(len(F)), "vertices": int(len(V)), "rows": [], "notes": []}
    floor, backend = laplacian_solve(V, F, REPEATS, BUDGET)  # best_of's rule, inside the timing executable
    info.update(floor=floor, solver=backend)

    def add(tool, seconds, uv, note=None, extra=None):
        row = {"tool": tool, "seconds": seconds, "note": note}
        if uv is not None:
            try:
                row.update(score(V, F, uv))
            except Exception as error:  # a bug in uv_metrics must not end the benchmark
                row["note"] = f"uv_metrics failed: {type(error).__name__}: {error}"
        row.update(extra or {})
        info["rows"].append(row)
        return row

    def ours(tool, seams, **options):
        try:
            runs = []

            def run():
                start = time.perf_counter()
                runs.append(genusmap.unwrap(V, F, seams=seams, **options))
                return time.perf_counter() - start
            seconds = best_of(run)
            result = runs[-1]
        except Exception as error:
            add(tool, None, None, f"{type(error).__name__}: {error}")
            return None
        methods = sorted({c.get("method") for c in result.get("charts", [])})
        row = add(tool, seconds, result["uv"], extra={
            "charts_used": methods, "own_metrics": {k: result["metrics"].get(k) for k in METRIC_KEYS},
            "timings": result.get("timings"), "added_seams": int(len(result.get("added_seams", []))),
            "cone_seams": int(len(result.get("cone_seams", []))),
            "cones": int(sum(c.get("cones", 0) for c in result.get("charts", [])))})
        check_own_metrics(info, tool, row)
        return result

    # genusmap's default, the whole pipeline in one call: its own handle cut and cone seams (none are added to given
    # seams). Every other row gets the seams it used.
    auto = ours("genusmap auto", given)
    if auto is None:
        raise SystemExit(f"{label}: genusmap's default unwrap failed: {info['rows'][-1]['note']}")
    seams = auto["seams"]
    info["seams"] = int(len(seams))
    info["cone_seams"] = int(len(auto["cone_seams"]))
    info["given_seams"] = given is not None
    info["cut_seconds"] = sum(t for stage, t in auto["timings"].items() if stage.startswith("cut: "))
    info["cut_method"] = ",".join(sorted({c["method"] for c in auto.get("cut", [])})) or "none needed"
    ours("genusmap auto, converged", given, target_energy=0.0)
    if given is None:
        ours("genusmap auto, no cones", None, max_cones=0)
    ours("genusmap conformal", seams, method="conformal")

    # Blender
    if not args.skip_blender:
        for method, tool in (("ANGLE_BASED", "blender ABF"), ("CONFORMAL", "blender CONFORMAL")):
            seconds, uv, note = blender_peer(V, F, seams, method, tmp, args.timeout)
            add(tool, seconds, uv, note)

    # CGAL on the disk cut_open makes
    if not args.skip_cgal:
        cut_mesh = genusmap.cut_open(V, F, seams)
        disk = len(cut_mesh["components"]) == 1 and cut_mesh["components"][0]["disk"]
        if cgal[0] is None:
            info["notes"].append(cgal[1])
        elif not disk:
            info["notes"].append(f"CGAL skipped: the cut mesh is not one disk ({cut_mesh['components']})")
        else:
            off_path = os.path.join(tmp, "disk.off")
            write_off(off_path, cut_mesh["V"], cut_mesh["F"])
            for method, tool in (("mvc", "cgal MVC circle"), ("lscm", "cgal LSCM")):
                seconds, uv_vertex, note = cgal_peer(cgal[0], off_path, method, tmp, args.timeout)
                uv = None if uv_vertex is None else corner_uv(F, cut_mesh, uv_vertex)
                add(tool, seconds, uv, note)

    reference = {row["tool"]: row["seconds"] for row in info["rows"]}
    for row in info["rows"]:
        s, bconf = row["seconds"], reference.get("blender CONFORMAL")
        row["x_blender_conformal"] = bconf / s if s and bconf else None
        row["x_floor"] = s / floor if s else None
    info["rows"].append({"tool": f"floor ({backend} solve)", "seconds": floor, "x_floor": 1.0,
                         "x_blender_conformal": reference["blender CONFORMAL"] / floor
                         if reference.get("blender CONFORMAL") else None})
    info["targets"] = targets(info, reference)
    return info


def check_own_metrics(info, tool, row):
    """unwrap's own metrics and uv_metrics of its uv should agree; flips should agree with numpy's count."""
    own = row.get("own_metrics") or {}
    for key in METRIC_KEYS:
        a, b = own.get(key), row.get(key)
        if a is None or b is None:
            if b is not None:
                info["notes"].append(f"{tool}: unwrap's metrics lack {key!r}")
            continue
        if abs(a - b) > 1e-6 * max(1.0, abs(a), abs(b)):
            info["notes"].append(f"{tool}: unwrap reports {key}={a:.6g} but uv_metrics gives {b:.6g}")


def check_numpy(info, row):
    """Notes where uv_metrics disagrees with the numpy computation (distortion only for one chart, no flips)."""
    mine = row.get("numpy")
    if not mine or row.get("flipped") is None:
        return
    if mine["flipped"] != row["flipped"]:
        info["notes"].append(f"{row['tool']}: uv_metrics flipped={row['flipped']} but numpy counts "
                             f"{mine['flipped']} triangles with UV area <= 0")
    if row.get("charts") != 1 or mine["flipped"]:
        return
    for key in ("quasi_conformal_mean", "symmetric_dirichlet", "l2_stretch"):
        theirs = row.get(key)
        if theirs is None or not np.isclose(theirs, mine[key], rtol=1e-3):
            info["notes"].append(f"{row['tool']}: uv_metrics {key}={theirs} but numpy gives {mine[key]:.6g}")


def targets(info, reference):
    rows = {row["tool"]: row for row in info["rows"]}
    auto, abf = rows.get("genusmap auto", {}), rows.get("blender ABF", {})
    out = {}
    if auto.get("seconds") and reference.get("blender CONFORMAL"):
        speedup = reference["blender CONFORMAL"] / auto["seconds"]
        out["x_faster_than_blender_conformal"] = speedup
    if auto.get("symmetric_dirichlet") is not None and abf.get("symmetric_dirichlet") is not None:
        out["sym_dirichlet_below_blender_abf"] = bool(auto["symmetric_dirichlet"] < abf["symmetric_dirichlet"])
    if auto.get("seconds"):  # the auto row is the whole pipeline (cut included)
        out["whole_cut_unwrap_seconds"] = auto["seconds"]
        out["whole_over_floor"] = auto["seconds"] / info["floor"]
        out["whole_within_4x_floor"] = bool(auto["seconds"] / info["floor"] <= 4.0)
    return out


# ---------------------------------------------------------------------------------------------- output


def fmt(value, spec):
    if value is None:
        return "-"
    if spec.endswith("f") and abs(value) >= 1e5:
        return format(value, ".3e")
    return format(value, spec)


def times(ratio):
    return "-" if ratio is None else f"{ratio:.1f}x"


HEADER = (f"{'mesh':14s} {'faces':>9s} {'tool/method':24s} {'seconds':>9s} {'flipped':>8s} {'overlaps':>8s} "
          f"{'QC mean':>9s} {'sym.Dir.':>9s} {'L2 str.':>9s} {'x B.conf':>9s} {'x floor':>8s}")


def print_mesh(info):
    for row in info["rows"]:
        if row["seconds"] is None:
            print(f"{info['mesh']:14s} {info['faces']:>9,} {row['tool']:24s} {row.get('note') or 'failed'}")
            continue
        flipped = row.get("flipped")
        overlaps = fmt(row.get("overlaps"), "d") + ("+" if row.get("overlaps_capped") else "")
        print(f"{info['mesh']:14s} {info['faces']:>9,} {row['tool']:24s} {row['seconds']:>9.3f} "
              f"{fmt(flipped, 'd'):>8s} {overlaps:>8s} "
              f"{fmt(row.get('quasi_conformal_mean'), '.4f'):>9s} {fmt(row.get('symmetric_dirichlet'), '.4f'):>9s} "
              f"{fmt(row.get('l2_stretch'), '.4f'):>9s} {times(row.get('x_blender_conformal')):>9s} "
              f"{times(row.get('x_floor')):>8s}" + (f"  {row['note']}" if row.get("note") else ""))
    t = info["targets"]
    where = "given" if info["given_seams"] else f"genusmap's own ({info['cut_method']} handle cut, " \
        f"{info['cut_seconds']:.3f} s inside the auto row; {info['cone_seams']} cone seam edges)"
    print(f"  seams for every row: {info['seams']} edges, {where}; whole cut + unwrap (auto) "
          f"{fmt(t.get('whole_cut_unwrap_seconds'), '.3f')} s = {times(t.get('whole_over_floor'))} floor")
    verdict = lambda key: {True: "met", False: "NOT met", None: "n/a"}[t.get(key)]  # noqa: E731
    print(f"  faster than Blender CONFORMAL: {times(t.get('x_faster_than_blender_conformal'))}; "
          f"targets: sym. Dirichlet below Blender ABF: {verdict('sym_dirichlet_below_blender_abf')}; "
          f"cut + unwrap <= 4x floor: {verdict('whole_within_4x_floor')}")
    for row in info["rows"]:
        check_numpy(info, row)
    for note in info["notes"]:
        print(f"  note: {note}")
    print(flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--meshes", default=",".join(ALL_MESHES), help="comma-separated: " + ",".join(ALL_MESHES))
    parser.add_argument("--skip-blender", action="store_true")
    parser.add_argument("--skip-cgal", action="store_true")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per Blender / CGAL run")
    parser.add_argument("--big-faces", type=int, default=1_000_000)
    parser.add_argument("--cgal-binary", help="a prebuilt cgal_parameterize (default: build it in the build dir)")
    parser.add_argument("--json", help="write all rows to this file")
    args = parser.parse_args()
    names = [name.strip() for name in args.meshes.split(",") if name.strip()]
    for name in names:
        if name not in ALL_MESHES:
            parser.error(f"unknown mesh {name!r}; choose from {','.join(ALL_MESHES)}")
    if not hasattr(genusmap, "unwrap") or not hasattr(genusmap, "uv_metrics"):
        raise SystemExit(f"genusmap in {BUILD / 'python'} has no unwrap/uv_metrics yet: rebuild it")

    cgal = (None, "CGAL skipped (--skip-cgal)") if args.skip_cgal else cgal_binary(args.cgal_binary)
    print("UV unwrap: genusmap against Blender and CGAL with the same seams; all rows scored by genusmap.uv_metrics")
    print("x B.conf = Blender CONFORMAL seconds / row seconds (times faster); x floor = row seconds / one Laplacian "
          "Cholesky solve\n")
    print(HEADER)
    report = []
    with tempfile.TemporaryDirectory(prefix="bench_unwrap_") as tmp:
        for name in names:
            info = run_mesh(name, args, tmp, cgal)
            print_mesh(info)
            report.append(info)
    if args.json:
        with open(args.json, "w") as out:
            json.dump(report, out, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))


if __name__ == "__main__":
    main()
