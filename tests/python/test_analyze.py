"""genusmap.analyze through the Python API: topology against MANIFEST.md, repairs, and the error messages."""

import numpy as np
import pytest

import genusmap

# (file, V, polygon faces, sorted per-component (orientable, genus or crosscaps, boundary loops)) from MANIFEST.md
MANIFEST = [
    ("moebius.obj", 280, 224, [(False, 1, 1)]),
    ("bob_small.ply", 250, 500, [(True, 1, 0)]),
    ("eight.off", 315, 634, [(True, 2, 0)]),
    ("couplingdown.off", 1841, 3714, [(True, 9, 0)]),
    ("elephant-with-holes.off", 2798, 4463, [(True, 3, 106)]),
    ("spot.obj", 2930, 5856, [(True, 0, 0)]),
    ("3holes.off", 3596, 7200, [(True, 3, 0)]),
    ("holes.off", 4291, 8288, [(True, 0, 7)]),
    ("fertility.off", 4494, 9000, [(True, 4, 0)]),
    ("knot2.off", 5760, 11520, [(True, 1, 0), (True, 1, 0)]),
    ("rocker-arm.obj", 10044, 20088, [(True, 1, 0)]),
    ("camelhead.off", 11381, 22704, [(True, 0, 1)]),
    ("double-torus-3-holes.off", 228, 201, [(True, 2, 3)]),
    ("suzanne.obj", 507, 500, [(True, 0, 1), (True, 0, 1), (True, 0, 2)]),
]


def _components(report):
    return sorted(
        (c["orientable"], c["genus"] if c["orientable"] else c["crosscaps"], c["boundary_loops"])
        for c in report["components"]
    )


@pytest.mark.parametrize("name,V_count,P_count,components", MANIFEST, ids=[m[0] for m in MANIFEST])
def test_manifest_topology(meshes, name, V_count, P_count, components):
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    assert V.dtype == np.float64 and V.shape[1] == 3
    assert F.dtype == np.int32 and F.shape[1] == 3
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    assert _components(report) == sorted(components)
    assert report["vertices"] == V_count
    assert report["polygons"] == P_count
    assert report["genus"] == sum(g for o, g, _ in components if o)
    assert report["boundary_loops"] == sum(b for _, _, b in components)
    for c in report["components"]:
        assert c["euler_characteristic"] == c["vertices"] - c["edges"] + c["faces"]
        assert len(c["boundary_loop_vertices"]) == c["boundary_loops"]
        assert c["closed"] == (c["boundary_loops"] == 0)


def test_analyze_never_modifies_its_inputs(meshes):
    V, F = genusmap.read_mesh(meshes / "messy" / "blobby-shuffled.off")
    V0, F0 = V.copy(), F.copy()
    report = genusmap.analyze(V, F, weld=True)
    assert any(r["kind"] == "flipped_face" for r in report["repairs"])
    assert np.array_equal(V, V0) and np.array_equal(F, F0)


@pytest.mark.parametrize(
    "name,kind,count",
    [
        ("messy/pig.stl", "nonmanifold_vertex", 421),
        ("messy/teapot.obj", "nonmanifold_vertex", 38),
        ("messy/polygon_mesh.off", "nonmanifold_vertex", 2),
    ],
)
def test_messy_meshes_are_repaired_and_reported(meshes, name, kind, count):
    V, F = genusmap.read_mesh(meshes / name)
    report = genusmap.analyze(V, F)
    repair = next(r for r in report["repairs"] if r["kind"] == kind)
    assert repair["count"] == count
    assert f"vertex {repair['example']}" in repair["message"]
    # after the repair every component has a whole-number genus and the totals add up
    assert sum(c["vertices"] for c in report["components"]) == report["vertices"]
    assert all(isinstance(c["genus"], int) for c in report["components"])


def test_moebius_is_reported_non_orientable(meshes):
    V, F = genusmap.read_mesh(meshes / "moebius.obj")
    report = genusmap.analyze(V, F)
    (c,) = report["components"]
    assert c["orientable"] is False and c["genus"] is None and c["crosscaps"] == 1
    assert report["orientable"] is False and report["genus"] == 0
    assert any(w["kind"] == "non_orientable" for w in report["warnings"])


def test_weld_joins_an_unwelded_soup(meshes):
    V, F = genusmap.read_mesh(meshes / "bob_small.ply")
    soup_V = V[F.reshape(-1)]
    soup_F = np.arange(3 * len(F), dtype=np.int32).reshape(-1, 3)
    assert len(genusmap.analyze(soup_V, soup_F)["components"]) == len(F)
    report = genusmap.analyze(soup_V, soup_F, weld=True)
    assert report["genus"] == 1 and len(report["components"]) == 1
    assert next(r for r in report["repairs"] if r["kind"] == "welded_vertex")["count"] == 3 * len(F) - 250


TETRA_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


@pytest.mark.parametrize(
    "V,F,message",
    [
        (TETRA_V, np.array([[0, 1, 7]]), "face 0 (0, 1, 7) uses vertex 7 but the mesh has 4 vertices"),
        (TETRA_V, np.array([[0, 1, -2]]), "uses vertex -2"),
        (np.array([[0, 0, 0], [1, np.nan, 0], [0, 1, 0]]), np.array([[0, 1, 2]]), "vertex 1 has a non-finite"),
        (np.zeros((0, 3)), np.zeros((0, 3), dtype=int), "the mesh has no vertices"),
        (TETRA_V, np.zeros((0, 3), dtype=int), "the mesh has no faces"),
        (TETRA_V, np.array([[1, 1, 2]]), "no valid face left"),
        (TETRA_V, np.array([[0, 1]]), "F must have shape (m,3)"),
        (TETRA_V[:, :2], TETRA_F, "V must have shape (n,3)"),
        (TETRA_V, TETRA_F + 0.5, "whole-number vertex indices"),
    ],
)
def test_bad_input_raises_value_error_naming_the_problem(V, F, message):
    with pytest.raises(ValueError) as info:
        genusmap.analyze(V, F)
    assert message in str(info.value)


def test_strict_mode_refuses_repairs():
    F = np.vstack([TETRA_F, [[1, 2, 0]]])  # a duplicate of face 0 (reversed)
    assert genusmap.analyze(TETRA_V, F)["repairs"][0]["kind"] == "duplicate_face"
    with pytest.raises(ValueError, match="face 4 .* duplicates an earlier face"):
        genusmap.analyze(TETRA_V, F, strict=True)


def test_tri_polygon_must_match_faces():
    with pytest.raises(ValueError, match="tri_polygon has 2 entries"):
        genusmap.analyze(TETRA_V, TETRA_F, tri_polygon=[0, 1])


def test_read_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        genusmap.read_mesh(tmp_path / "missing.off")
    garbage = tmp_path / "garbage.off"
    garbage.write_bytes(b"\x00\x01 this is not a mesh")
    with pytest.raises(ValueError, match="garbage.off"):
        genusmap.read_mesh(garbage)
    other = tmp_path / "notes.txt"
    other.write_text("hello")
    with pytest.raises(ValueError, match="not a mesh format"):
        genusmap.read_mesh(other)


def test_report_text_names_topology_and_repairs(meshes):
    V, F = genusmap.read_mesh(meshes / "messy" / "pig.stl")
    report = genusmap.analyze(V, F)
    text = genusmap.format_report(report, name="pig.stl")
    assert text.startswith("pig.stl")
    assert "repaired: split 421 non-manifold vertex" in text
    assert genusmap.summary_line(report).startswith(f"genus {report['genus']}")


def test_import_without_bpy_and_native_status():
    import sys

    assert "bpy" not in sys.modules
    assert genusmap.native_available() and genusmap.native_error() is None
    assert genusmap.__version__.count(".") == 2
