"""Benchmark peer run inside Blender: Blender's own UV unwrap on a mesh with given seams, for bench/bench_unwrap.py.

    blender --background --factory-startup --python-exit-code 1 --python bench/blender_unwrap_peer.py -- \
        IN.npz OUT.npz METHOD

IN.npz holds ``V`` (n,3) float64, ``F`` (m,3) int triangles and ``seams`` (k,2) vertex pairs (mesh edges). The mesh is
built with one polygon per triangle (loop 3*i + j is corner j of triangle i), the seams are marked, everything is
selected in Edit Mode and only ``bpy.ops.uv.unwrap(method=METHOD, margin=0.0)`` is timed (time.perf_counter; the best of
up to 7 runs that add up to less than 5 s); METHOD is ANGLE_BASED or CONFORMAL, all other options are Blender's
defaults. OUT.npz receives ``uv`` (m,3,2) float64 per triangle corner, ``seconds``, ``method``, ``seams_marked`` and
``blender_version``. Errors raise (exit code 1 with --python-exit-code 1).
"""

import sys
import time

import bpy
import numpy as np


REPEATS, BUDGET = 7, 5.0


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 3 or argv[2] not in ("ANGLE_BASED", "CONFORMAL"):
        raise SystemExit("usage: blender --background --factory-startup --python blender_unwrap_peer.py -- "
                         "IN.npz OUT.npz ANGLE_BASED|CONFORMAL")
    return argv


def build_mesh(V, F):
    mesh = bpy.data.meshes.new("peer")
    mesh.vertices.add(len(V))
    mesh.vertices.foreach_set("co", V.astype(np.float32).ravel())
    mesh.loops.add(3 * len(F))
    mesh.loops.foreach_set("vertex_index", F.astype(np.int32).ravel())
    mesh.polygons.add(len(F))
    mesh.polygons.foreach_set("loop_start", np.arange(0, 3 * len(F), 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(F), 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    return mesh


def mark_seams(mesh, seams):
    """Set use_seam on the edges listed in seams; returns how many were marked (all of them, or we fail)."""
    edges = np.empty(2 * len(mesh.edges), dtype=np.int32)
    mesh.edges.foreach_get("vertices", edges)
    edges = np.sort(edges.reshape(-1, 2), axis=1).astype(np.int64)
    keys = edges[:, 0] << 32 | edges[:, 1]
    flags = np.zeros(len(keys), dtype=bool)
    if len(seams):
        seams = np.sort(np.asarray(seams, dtype=np.int64).reshape(-1, 2), axis=1)
        wanted = np.unique(seams[:, 0] << 32 | seams[:, 1])
        order = np.argsort(keys)
        at = np.clip(np.searchsorted(keys[order], wanted), 0, len(keys) - 1)
        found = keys[order][at] == wanted
        if not found.all():
            raise ValueError(f"{int((~found).sum())} seams are not mesh edges, e.g. {wanted[~found][0] >> 32}-"
                             f"{wanted[~found][0] & 0xffffffff}")
        flags[order[at]] = True
    mesh.edges.foreach_set("use_seam", flags)
    return int(flags.sum())


def main():
    path_in, path_out, method = arguments()
    data = np.load(path_in)
    V, F = np.asarray(data["V"], dtype=np.float64), np.asarray(data["F"], dtype=np.int64)
    seams = np.asarray(data["seams"]).reshape(-1, 2)

    for obj in list(bpy.data.objects):  # the factory scene's cube, camera, light
        bpy.data.objects.remove(obj, do_unlink=True)
    mesh = build_mesh(V, F)
    if len(mesh.polygons) != len(F) or len(mesh.loops) != 3 * len(F):
        raise RuntimeError("Blender changed the mesh while building it")
    marked = mark_seams(mesh, seams)
    mesh.uv_layers.new(name="UVMap")
    obj = bpy.data.objects.new("peer", mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)

    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="FACE")
    bpy.ops.mesh.select_all(action="SELECT")
    # Best of up to REPEATS runs while they add up to less than BUDGET seconds (as the benchmark times genusmap):
    # the same unwrap of the same selection each time.
    seconds, spent = float("inf"), 0.0
    for _ in range(REPEATS):
        start = time.perf_counter()
        status = bpy.ops.uv.unwrap(method=method, margin=0.0)
        took = time.perf_counter() - start
        if "FINISHED" not in status:
            raise RuntimeError(f"bpy.ops.uv.unwrap returned {status}")
        seconds, spent = min(seconds, took), spent + took
        if spent >= BUDGET:
            break
    bpy.ops.object.mode_set(mode="OBJECT")

    uv = np.empty(2 * len(mesh.loops), dtype=np.float32)
    mesh.uv_layers.active.data.foreach_get("uv", uv)
    np.savez(path_out, uv=uv.astype(np.float64).reshape(len(F), 3, 2), seconds=seconds, method=method,
             seams_marked=marked, blender_version=bpy.app.version_string)
    print(f"blender_unwrap_peer: {method} on {len(F)} triangles, {marked} seams: {seconds:.3f} s")


if __name__ == "__main__":
    main()
