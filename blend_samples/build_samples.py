# SPDX-License-Identifier: GPL-3.0-or-later
"""Build the sample .blend files of blend_samples/ from the CC0 / MIT / public-domain meshes of ../shared/meshes.

Run headless (after building genusmap):
    blender --background --factory-startup --python blend_samples/build_samples.py -- --meshes ../shared/meshes

Each .blend holds one mesh object named after the mesh (quads and n-gons kept as polygons, vertex order as in the
file) and a text block "README" saying what the mesh is and what to try. Files are saved compressed.
Only meshes whose licence is stated as CC0, MIT or public domain in MANIFEST.md are used.
"""

import argparse
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)

# file (relative to the meshes folder), licence, source, expected topology (from MANIFEST.md), notes, what to try
SAMPLES = (
    dict(file="eight.off", licence="CC0 1.0", source="CGAL 5.5.1 data/meshes/eight.off (Debian libcgal-demo)",
         genus=2, boundary_loops=0, components=1, orientable=True,
         about="the 'eight' double torus: closed, one piece, two handles",
         try_="Analyze Topology in object mode (genus 2), then in edit mode after deleting a face (one boundary loop)."),
    dict(file="double-torus-3-holes.off", licence="CC0 1.0",
         source="CGAL 5.5.1 data/meshes/double-torus-3-holes.off (Debian libcgal-demo)",
         genus=2, boundary_loops=3, components=1, orientable=True,
         about="a double torus with three holes, built from quads and 5-, 6-, 7-gons",
         try_="Analyze Topology: genus 2 with 3 boundary loops; the polygons stay polygons (they are only "
              "triangulated inside the analysis)."),
    dict(file="holes.off", licence="CC0 1.0", source="CGAL 5.5.1 data/meshes/holes.off (Debian libcgal-demo)",
         genus=0, boundary_loops=7, components=1, orientable=True,
         about="a sphere-like patch with 7 holes",
         try_="Analyze Topology: genus 0 and 7 boundary loops. Fill a hole in edit mode (F) and run it again."),
    dict(file="knot2.off", licence="CC0 1.0", source="CGAL 5.5.1 data/meshes/knot2.off (Debian libcgal-demo)",
         genus=2, boundary_loops=0, components=2, orientable=True,
         about="two disjoint knotted tori: two components of genus 1 each (total genus 2)",
         try_="Analyze Topology and open the Components sub-panel in the sidebar: two components, genus 1 each."),
    dict(file="couplingdown.off", licence="CC0 1.0",
         source="CGAL 5.5.1 data/meshes/couplingdown.off (Debian libcgal-demo)",
         genus=9, boundary_loops=0, components=1, orientable=True,
         about="a CAD coupling part: genus 9 at only 3714 triangles",
         try_="Analyze Topology: genus 9. Add a Subdivision Surface modifier and analyze with Use Modifiers: more "
              "faces, same genus."),
    dict(file="elephant-with-holes.off", licence="CC0 1.0",
         source="CGAL 5.5.1 data/meshes/elephant-with-holes.off (Debian libcgal-demo)",
         genus=3, boundary_loops=106, components=1, orientable=True,
         about="an elephant of genus 3 with 106 small holes",
         try_="Analyze Topology: genus 3 and 106 boundary loops; many tiny holes are easy to miss by eye."),
    dict(file="spot.obj", licence="Public domain (Keenan Crane)",
         source="alecjacobson/common-3d-test-models data/spot.obj @ 8a4f8642acaf",
         genus=0, boundary_loops=0, components=1, orientable=True,
         about="Keenan Crane's 'Spot' cow: a closed genus-0 surface",
         try_="Analyze Topology: genus 0, closed. A good first test for every later unwrap."),
    dict(file="bob_small.ply", licence="MIT (geometry-central repository licence)",
         source="nmwsharp/geometry-central test/assets/bob_small.ply @ 56152a8afc42 (shape: Keenan Crane's 'Bob')",
         genus=1, boundary_loops=0, components=1, orientable=True,
         about="Keenan Crane's 'Bob': a small closed torus-like shape (genus 1)",
         try_="Analyze Topology: genus 1."),
    dict(file="moebius.obj", licence="MIT (geometry-central repository licence)",
         source="nmwsharp/geometry-central test/assets/moebius.obj @ 56152a8afc42",
         genus=0, boundary_loops=1, components=1, orientable=False, crosscaps=1,
         about="a Moebius strip made of quads: NON-ORIENTABLE, one boundary loop, one crosscap",
         try_="Analyze Topology: the report says 'not orientable' (1 crosscap, 1 boundary loop); the genus total "
              "counts orientable components only."),
    dict(file="messy/pig.stl", licence="CC0 1.0", source="CGAL 5.5.1 data/meshes/pig.stl (Debian libcgal-demo)",
         genus=None, boundary_loops=None, components=None, orientable=None,
         about="a pig as STL files arrive: 421 non-manifold vertices, 5 boundary loops (a repair demo); as a raw "
               "surface its Euler characteristic would give the meaningless genus 213.5",
         try_="Analyze Topology and read the repair it reports: the 421 non-manifold vertices are split (one "
              "vertex per fan of faces), after which the analysis sees 17 separate genus-0 pieces with 21 boundary "
              "loops - the model is several parts touching at single vertices, not one surface. The repair happens "
              "only inside the analysis; the mesh is not changed. Weld changes nothing here (the STL corners are "
              "already shared)."),
    dict(file="messy/blobby-shuffled.off", licence="CC0 1.0",
         source="CGAL 5.5.1 data/meshes/blobby-shuffled.off (Debian libcgal-demo)",
         genus=0, boundary_loops=0, components=1, orientable=True,
         about="a closed genus-0 blob whose faces are oriented inconsistently (3069 edges where neighbours clash)",
         try_="Analyze Topology: genus 0, closed, orientable - the orientation is made consistent inside the "
              "analysis only. Compare with Blender's Recalculate Normals."),
)


def object_name(sample):
    return os.path.splitext(os.path.basename(sample["file"]))[0]


def readme_text(sample):
    lines = [
        f"genusmap sample: {object_name(sample)}",
        "",
        f"What it is: {sample['about']}.",
        f"Source: {sample['source']}. Licence: {sample['licence']}.",
        "",
        "Expected topology (MANIFEST.md of the genusmap test meshes):",
    ]
    if sample["genus"] is None:
        lines.append("  not a clean surface as stored; see what Analyze Topology repairs.")
    else:
        lines += [
            f"  genus (orientable components): {sample['genus']}",
            f"  boundary loops: {sample['boundary_loops']}",
            f"  components: {sample['components']}",
            f"  orientable: {'yes' if sample['orientable'] else 'no'}",
        ]
        if not sample["orientable"]:
            lines.append(f"  crosscaps: {sample['crosscaps']}")
    lines += [
        "",
        "What to try:",
        f"  {sample['try_']}",
        "  Object menu > Analyze Topology (or F3 'Analyze Topology'); the results are in the sidebar (N) tab "
        "'genusmap'. In edit mode: Mesh menu > Analyze Topology.",
        "",
    ]
    return "\n".join(lines)


def build_mesh(name, vertices, loop_vertices, polygon_sizes):
    """A Mesh datablock with exactly the file's polygons (foreach_set only)."""
    mesh = bpy.data.meshes.new(name)
    sizes = np.asarray(polygon_sizes, dtype=np.int32)
    loop_start = np.zeros(len(sizes), dtype=np.int32)
    np.cumsum(sizes[:-1], out=loop_start[1:])
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", np.asarray(vertices, dtype=np.float32).ravel())
    mesh.loops.add(len(loop_vertices))
    mesh.loops.foreach_set("vertex_index", np.asarray(loop_vertices, dtype=np.int32))
    mesh.polygons.add(len(sizes))
    mesh.polygons.foreach_set("loop_start", loop_start)
    mesh.polygons.foreach_set("loop_total", sizes)
    mesh.update(calc_edges=True)
    return mesh


def would_validate_change(mesh):
    """True if Mesh.validate() would change the mesh (checked on a throw-away copy, the sample stays as stored)."""
    copy = mesh.copy()
    try:
        return copy.validate(verbose=False)
    finally:
        bpy.data.meshes.remove(copy)


def build_sample(genusmap, meshes_dir, out_dir, sample):
    path = os.path.join(meshes_dir, sample["file"])
    vertices, loop_vertices, polygon_sizes = genusmap.read_polygons(path)
    bpy.ops.wm.read_homefile(use_empty=True)
    name = object_name(sample)
    mesh = build_mesh(name, vertices, loop_vertices, polygon_sizes)
    if would_validate_change(mesh):
        print(f"note: {name}: Blender's Mesh.validate() would change this mesh; it is kept exactly as stored")
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    text = bpy.data.texts.new("README")
    text.from_string(readme_text(sample))
    out_path = os.path.join(out_dir, name + ".blend")
    if os.path.exists(out_path):
        os.remove(out_path)  # so that Blender writes no .blend1 backup next to the sample
    bpy.ops.wm.save_as_mainfile(filepath=out_path, compress=True, check_existing=False)
    size = os.path.getsize(out_path)
    print(f"{out_path}: {len(vertices)} vertices, {len(polygon_sizes)} polygons, {size / 1024:.0f} KiB")
    if size >= 1024 * 1024:
        raise SystemExit(f"{out_path} is {size} bytes; samples must stay well under 1 MB")


def main(argv):
    parser = argparse.ArgumentParser(prog="build_samples.py", description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", default=os.path.join(REPO, "..", "shared", "meshes"),
                        help="folder with the shared test meshes (default: ../shared/meshes)")
    parser.add_argument("--out", default=HERE, help="where to write the .blend files (default: blend_samples/)")
    parser.add_argument("--build", default=os.environ.get("GENUSMAP_BUILD", os.path.join(REPO, "build")),
                        help="genusmap build folder (default: $GENUSMAP_BUILD or <repo>/build)")
    args = parser.parse_args(argv)
    sys.path.insert(0, os.path.join(args.build, "python"))
    import genusmap

    if not genusmap.native_available():
        raise SystemExit(f"genusmap native module not available: {genusmap.native_error()} (build first)")
    os.makedirs(args.out, exist_ok=True)
    failed = []
    for sample in SAMPLES:
        try:
            build_sample(genusmap, os.path.abspath(args.meshes), args.out, sample)
        except (OSError, ValueError) as error:
            print(f"error: {sample['file']}: {error}", file=sys.stderr)
            failed.append(sample["file"])
    if failed:
        raise SystemExit(f"{len(failed)} sample(s) not built: {', '.join(failed)}")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
