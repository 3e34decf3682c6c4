"""Results that must never be silently wrong: finite UVs whatever a chart does, small closed meshes cut and unwrapped,
the same answers at any scale or offset, degenerate components named and left out, and metrics that read a collapsed
map as infinitely distorted."""

import math

import numpy as np
import pytest

import genusmap
from shapes import needle_sphere, plate_cells, voxel_triangles


# ---------------------------------------------------------------------------------------------------------------------
# generated meshes


def combine(*parts):
    """One mesh holding every (V, F) of parts, in order."""
    Vs, Fs, offset = [], [], 0
    for V, F in parts:
        Vs.append(np.asarray(V, dtype=np.float64))
        Fs.append(np.asarray(F) + offset)
        offset += len(V)
    return np.vstack(Vs), np.vstack(Fs).astype(np.int32)


def tetrahedron():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)
    return V, F


def bipyramid(n, height=1.0):
    """Two apexes over an n-gon: 2n faces, closed, genus 0 (n = 3: the 5-vertex bipyramid, n = 4: an octahedron)."""
    ring = [[math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n), 0.0] for i in range(n)]
    V = np.array([[0, 0, height], [0, 0, -height]] + ring, dtype=np.float64)
    F = []
    for i in range(n):
        a, b = 2 + i, 2 + (i + 1) % n
        F += [[0, a, b], [1, b, a]]
    return V, np.array(F, dtype=np.int32)


def cube():
    """The unit cube as 12 triangles, outward."""
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=np.float64)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    F = []
    for a, b, c, d in quads:
        F += [[a, b, c], [a, c, d]]
    return V, np.array(F, dtype=np.int32)


def icosahedron():
    t = (1 + 5 ** 0.5) / 2
    V = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                  [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], dtype=np.float64)
    F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
                  [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
                  [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]], dtype=np.int32)
    return V, F


def torus(n, m, R=2.0, r=0.7):
    """An n x m grid on a torus of revolution: 2nm faces, closed, genus 1 (3 x 3 is the coarsest square torus)."""
    V = []
    for i in range(n):
        for j in range(m):
            u, v = 2 * math.pi * i / n, 2 * math.pi * j / m
            V.append([(R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)])
    F = []
    for i in range(n):
        for j in range(m):
            a, b = i * m + j, ((i + 1) % n) * m + j
            c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
            F += [[a, b, c], [a, c, d]]
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int32)


def eight(meshes):
    return genusmap.read_mesh(meshes / "eight.off")


def assert_unwrapped(result, F, expect_charts=None):
    """Every triangle in a verified disk chart, finite UVs, nothing flipped."""
    uv = result["uv"]
    assert uv.shape == (len(F), 3, 2)
    assert np.isfinite(uv).all()
    assert (result["chart"] >= 0).all(), result["warnings"]
    assert result["metrics"]["flipped"] == 0
    assert result["metrics"]["charts"] >= 1
    assert all(c["disk"] for c in result["charts"])
    if expect_charts is not None:
        assert result["metrics"]["charts"] == expect_charts
    assert math.isfinite(result["metrics"]["symmetric_dirichlet"]) and result["metrics"]["symmetric_dirichlet"] >= 4


# ---------------------------------------------------------------------------------------------------------------------
# no non-finite UV


@pytest.mark.parametrize("middle", ["tetrahedron", "collinear", "collinear tetrahedron"])
@pytest.mark.parametrize("method", ["auto", "tutte", "conformal"])
def test_a_chart_that_is_not_mapped_beside_mapped_ones_leaves_them_finite(meshes, middle, method):
    """Charts on both sides of one that is not mapped (or, for the tetrahedron, once was not) get finite packed UVs."""
    V8, F8 = eight(meshes)
    if middle == "tetrahedron":
        part = tetrahedron()
    elif middle == "collinear":
        part = (np.array([[5, 0, 0], [6, 0, 0], [7, 0, 0]], dtype=np.float64), np.array([[0, 1, 2]], dtype=np.int32))
    else:  # a closed surface with no area: left unmapped
        part = (np.array([[5, 0, 0], [6, 0, 0], [7, 0, 0], [8, 0, 0]], dtype=np.float64), tetrahedron()[1])
    V, F = combine((V8, F8), part, (V8 + [3.0, 0.0, 0.0], F8))
    r = genusmap.unwrap(V, F, method=method, iterations=3)
    assert np.isfinite(r["uv"]).all()
    good = np.r_[0:len(F8), len(F8) + len(part[1]):len(F)]
    assert (r["chart"][good] >= 0).all()
    packed = r["uv"][good]
    assert packed.min() >= 0.0 and packed.max() <= 1.0  # packed into the unit square
    if middle == "tetrahedron":
        assert (r["chart"] >= 0).all()
    else:
        assert (r["chart"][len(F8):len(F8) + len(part[1])] == -1).all()


# ---------------------------------------------------------------------------------------------------------------------
# small closed meshes are cut and unwrapped


CLOSED_GENUS_0 = [("tetrahedron", tetrahedron()), ("cube", cube()), ("icosahedron", icosahedron())] + [
    (f"bipyramid{n}", bipyramid(n)) for n in range(3, 21)] + [("flat bipyramid", bipyramid(5, 0.05)),
                                                             ("tall bipyramid", bipyramid(4, 20.0))]


@pytest.mark.parametrize("name,mesh", CLOSED_GENUS_0, ids=[n for n, _ in CLOSED_GENUS_0])
def test_closed_genus_0_meshes_of_4_to_40_faces_are_cut_into_disks_and_unwrapped(name, mesh):
    V, F = mesh
    assert 4 <= len(F) <= 40
    assert genusmap.analyze(V, F)["genus"] == 0
    cut = genusmap.cut_handles(V, F)
    assert len(cut["seams"]) >= 2  # a closed surface opens only along a path of at least two edges
    assert all(c["disk"] for c in cut["components"]), cut["components"]
    opened = genusmap.cut_open(V, F, cut["seams"])
    assert [c["disk"] for c in opened["components"]] == [True]
    for method in ("auto", "tutte", "harmonic", "bff"):
        r = genusmap.unwrap(V, F, method=method)
        assert len(r["seams"]) >= 2
        if method in ("auto", "tutte", "harmonic"):  # bijective methods
            assert_unwrapped(r, F)
        else:
            assert np.isfinite(r["uv"]).all() and (r["chart"] >= 0).all()


CLOSED_HIGHER_GENUS = [(f"torus{n}x{m}", torus(n, m), 1) for n, m in ((3, 3), (3, 4), (4, 4), (3, 8), (5, 7), (12, 16))]
CLOSED_HIGHER_GENUS += [("voxel ring", voxel_triangles(plate_cells(3, 3, {(1, 1)})), 1),
                        ("voxel slab with 2 holes", voxel_triangles(plate_cells(5, 3, {(1, 1), (3, 1)})), 2),
                        ("voxel slab with 3 holes", voxel_triangles(plate_cells(7, 3, {(1, 1), (3, 1), (5, 1)})), 3)]


@pytest.mark.parametrize("name,mesh,genus", CLOSED_HIGHER_GENUS, ids=[n for n, _, _ in CLOSED_HIGHER_GENUS])
def test_coarse_closed_higher_genus_meshes_are_cut_into_disks_and_unwrapped(name, mesh, genus):
    V, F = mesh
    report = genusmap.analyze(V, F)
    assert report["genus"] == genus and report["closed"]
    cut = genusmap.cut_handles(V, F)
    assert all(c["disk"] for c in cut["components"]), cut["components"]
    r = genusmap.unwrap(V, F)
    assert_unwrapped(r, F, expect_charts=1)
    r = genusmap.unwrap(V, F, method="tutte")
    assert_unwrapped(r, F, expect_charts=1)


# ---------------------------------------------------------------------------------------------------------------------
# scale and offset


# Powers of ten round the input (1e80 * x is not exact), powers of two do not: the results must not depend on either.
SCALES = [1e-300, 1e-100, 1e-20, 1.0000001, 3.0, 2.0 ** 200, 1e80, 1e200]


@pytest.fixture(scope="module")
def eight_at_unit_scale(meshes):
    V, F = eight(meshes)
    return V, F, genusmap.analyze(V, F), genusmap.cut_handles(V, F), genusmap.unwrap(V, F)


def seam_set(seams):
    return {tuple(sorted(map(int, s))) for s in seams}


@pytest.mark.parametrize("scale", SCALES)
def test_a_scaled_mesh_gives_the_same_analysis_cut_and_unwrap(eight_at_unit_scale, scale, capfd):
    V, F, analysis, cut, unwrapped = eight_at_unit_scale
    W = V * scale
    a = genusmap.analyze(W, F)
    assert a["genus"] == analysis["genus"] == 2
    assert [w["kind"] for w in a["warnings"]] == [w["kind"] for w in analysis["warnings"]]  # no zero-area faces
    c = genusmap.cut_handles(W, F)
    assert all(x["disk"] for x in c["components"])
    assert seam_set(c["seams"]) == seam_set(cut["seams"])
    assert c["seam_length"] == pytest.approx(cut["seam_length"] * scale, rel=1e-9)  # input units
    assert [x["length"] for x in c["loops"]] == pytest.approx([x["length"] * scale for x in cut["loops"]], rel=1e-9)
    r = genusmap.unwrap(W, F)
    assert r["metrics"]["flipped"] == 0
    assert seam_set(r["seams"]) == seam_set(unwrapped["seams"])
    assert r["metrics"]["charts"] == unwrapped["metrics"]["charts"]
    assert r["metrics"]["symmetric_dirichlet"] == pytest.approx(unwrapped["metrics"]["symmetric_dirichlet"], rel=1e-9)
    assert r["metrics"]["seam_length"] == pytest.approx(unwrapped["metrics"]["seam_length"], rel=1e-9)
    expected_area = unwrapped["metrics"]["area"] * scale * scale  # input units (inf or 0 beyond float64's range)
    if math.isfinite(expected_area) and expected_area > 1e-300:
        assert r["metrics"]["area"] == pytest.approx(expected_area, rel=1e-9)
    assert np.isfinite(r["uv"]).all()
    opened = genusmap.cut_open(W, F, c["seams"])
    assert np.array_equal(opened["V"], W[opened["vertex_origin"]])  # output positions in input units, exactly
    err = capfd.readouterr().err
    assert err == ""  # the solver library never prints


@pytest.mark.parametrize("offset", [1e6, 1e12])
def test_a_translated_mesh_gives_the_same_unwrap(eight_at_unit_scale, offset, capfd):
    V, F, analysis, cut, unwrapped = eight_at_unit_scale
    W = V + offset
    assert genusmap.analyze(W, F)["genus"] == 2
    r = genusmap.unwrap(W, F)
    assert r["metrics"]["flipped"] == 0
    assert np.isfinite(r["uv"]).all()
    # the offset costs the input its low digits (1e12 + x keeps ~4 of x's): the same map up to that rounding
    if offset == 1e6:
        assert seam_set(r["seams"]) == seam_set(unwrapped["seams"])
    rel = 1e-6 if offset == 1e6 else 1e-2
    assert r["metrics"]["symmetric_dirichlet"] == pytest.approx(unwrapped["metrics"]["symmetric_dirichlet"], rel=rel)
    assert capfd.readouterr().err == ""


@pytest.mark.parametrize("far", [1e6, 1e30])
def test_a_stray_vertex_far_away_makes_no_face_zero_area(eight_at_unit_scale, far):
    # One vertex far from the model, unused (or, a million units away, in a stray triangle of its own): the other
    # faces keep their area (the zero-area test is each triangle's own shape), so the model is analysed, cut and
    # unwrapped as without it.
    V, F, analysis, cut, unwrapped = eight_at_unit_scale
    unused = np.vstack([V, [[far, -far, far]]])
    report = genusmap.analyze(unused, F)
    assert report["genus"] == 2
    assert not [w for w in report["warnings"] if w["kind"] == "zero_area_face"]
    assert [w["count"] for w in report["warnings"] if w["kind"] == "unreferenced_vertex"] == [1]
    r = genusmap.unwrap(unused, F)
    assert r["metrics"]["flipped"] == 0
    assert r["metrics"]["symmetric_dirichlet"] == pytest.approx(unwrapped["metrics"]["symmetric_dirichlet"], rel=1e-9)
    if far > 1e6:
        return  # a triangle 1e30 away leaves the model below the precision of any one frame of doubles around both
    n = len(V)
    stray = np.vstack([V, [[far, 0, 0], [far, far * 1e-3, 0], [far, 0, far * 1e-3]]])
    with_triangle = np.vstack([F, [[n, n + 1, n + 2]]]).astype(np.int32)
    report = genusmap.analyze(stray, with_triangle)
    assert sorted(c["genus"] for c in report["components"]) == [0, 2]
    assert not [w for w in report["warnings"] if w["kind"] == "zero_area_face"]
    assert seam_set(genusmap.cut_handles(stray, with_triangle)["seams"]) >= seam_set(cut["seams"])


DEGENERATE = [
    ("all vertices identical", np.full((4, 3), 2.5), tetrahedron()[1], "no extent"),
    ("all vertices at the origin", np.zeros((4, 3)), tetrahedron()[1], "no extent"),
    ("collinear tetrahedron", np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], dtype=np.float64),
     tetrahedron()[1], "zero area"),
    ("collinear strip", np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]], dtype=np.float64) * 1e-200,
     np.array([[0, 1, 2], [1, 3, 2]], dtype=np.int32), "zero area"),
]


@pytest.mark.parametrize("name,V,F,words", DEGENERATE, ids=[d[0] for d in DEGENERATE])
def test_input_with_no_surface_is_refused_with_a_reason(name, V, F, words, capfd):
    for call in (genusmap.analyze, genusmap.cut_handles, genusmap.unwrap):
        with pytest.raises(ValueError, match=words):
            call(V, F)
    assert capfd.readouterr().err == ""


# ---------------------------------------------------------------------------------------------------------------------
# degenerate components beside good ones


def degenerate_parts():
    """Components with no area, inside eight.off's bounding box (so the mesh's frame is eight.off's own): points
    along the box's diagonal (collinear up to rounding) or all at one point."""
    lo, step = np.array([-0.2, -0.08, -0.4]), np.array([0.4, 0.16, 0.8])  # eight.off: |x| < 0.24, |y| < 0.1, |z| < 0.5

    def along(*ts):
        return np.array([lo + t * step for t in ts], dtype=np.float64)

    return [
        ("collinear triangle", along(0.1, 0.4, 0.7), [[0, 1, 2]]),
        ("coincident triangle", along(0.3, 0.3, 0.3), [[0, 1, 2]]),
        ("collinear tetrahedron", along(0.1, 0.3, 0.6, 0.9), tetrahedron()[1].tolist()),
    ]


@pytest.mark.parametrize("name,DV,DF", degenerate_parts(), ids=[p[0] for p in degenerate_parts()])
def test_a_degenerate_component_is_named_and_left_out_and_the_rest_unwrapped(meshes, eight_at_unit_scale, name, DV,
                                                                            DF):
    V8, F8, analysis, cut8, unwrapped8 = eight_at_unit_scale
    DF = np.array(DF, dtype=np.int32)
    assert (DV >= V8.min(axis=0)).all() and (DV <= V8.max(axis=0)).all()
    V, F = combine((V8, F8), (DV, DF))
    bad = np.arange(len(F8), len(F))
    r = genusmap.unwrap(V, F)
    assert (r["chart"][bad] == -1).all()
    assert (r["chart"][:len(F8)] >= 0).all()
    assert np.isfinite(r["uv"]).all()
    assert r["metrics"]["flipped"] == 0
    assert r["metrics"]["symmetric_dirichlet"] == pytest.approx(unwrapped8["metrics"]["symmetric_dirichlet"], rel=1e-9)
    assert seam_set(r["seams"]) == seam_set(unwrapped8["seams"])
    messages = [w["message"] for w in r["warnings"] if w["kind"] == "chart_zero_area"]
    assert len(messages) == 1
    assert "component 1" in messages[0] and f"input face(s) {len(F8)}" in messages[0] and "zero area" in messages[0]
    cut = genusmap.cut_handles(V, F)
    assert seam_set(cut["seams"]) == seam_set(cut8["seams"])
    skipped = [c for c in cut["components"] if c["index"] == 1]
    assert skipped[0]["method"] == "skipped" and "zero area" in skipped[0]["reason"]
    assert f"input face {len(F8)}" in skipped[0]["reason"]
    a = genusmap.analyze(V, F)
    assert [c["genus"] for c in a["components"]][0] == 2
    zero = [w for w in a["warnings"] if w["kind"] == "zero_area_face"]
    assert zero and zero[0]["count"] == len(DF) and zero[0]["example"] == len(F8)


# ---------------------------------------------------------------------------------------------------------------------
# metrics of degenerate and scaled maps


@pytest.fixture(scope="module")
def eight_uv(eight_at_unit_scale):
    V, F, _, _, unwrapped = eight_at_unit_scale
    return V, F, unwrapped["uv"], genusmap.uv_metrics(V, F, unwrapped["uv"])


KEYS = ("quasi_conformal_mean", "quasi_conformal_max", "symmetric_dirichlet", "l2_stretch", "area")


@pytest.mark.parametrize("scale", [10.0 ** k for k in range(-300, 301, 50)] + [1.5e307])
def test_metrics_do_not_depend_on_the_scale_of_the_uvs(eight_uv, scale):
    V, F, uv, base = eight_uv
    m = genusmap.uv_metrics(V, F, uv * scale)
    assert m["flipped"] == 0 and m["degenerate"] == 0 and m["overlaps"] == 0
    assert m["charts"] == base["charts"]
    for key in KEYS:
        assert m[key] == pytest.approx(base[key], rel=1e-9), key


@pytest.mark.parametrize("scale", [1e-300, 1e200])
def test_metrics_do_not_depend_on_the_scale_of_the_mesh(eight_uv, scale):
    V, F, uv, base = eight_uv
    m = genusmap.uv_metrics(V * scale, F, uv)
    for key in KEYS[:-1]:
        assert m[key] == pytest.approx(base[key], rel=1e-9), key
    assert m["flipped"] == 0


def test_all_zero_uvs_read_as_infinitely_distorted(eight_uv):
    V, F, uv, base = eight_uv
    m = genusmap.uv_metrics(V, F, np.zeros_like(uv))
    assert m["degenerate"] == len(F) and m["flipped"] == len(F)
    for key in KEYS[:-1]:
        assert m[key] == math.inf, key


def test_one_collapsed_triangle_makes_the_map_infinitely_distorted(eight_uv):
    V, F, uv, base = eight_uv
    for collapse in ("point", "segment"):
        bad = uv.copy()
        if collapse == "point":
            bad[17, :] = bad[17, 0]
        else:
            bad[17, 2] = 0.5 * (bad[17, 0] + bad[17, 1])
        m = genusmap.uv_metrics(V, F, bad, overlaps=False)
        assert m["degenerate"] == 1
        assert m["flipped"] >= 1
        assert m["symmetric_dirichlet"] == math.inf and m["quasi_conformal_max"] == math.inf


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_uvs_are_refused(eight_uv, value):
    V, F, uv, base = eight_uv
    bad = uv.copy()
    bad[3, 1, 0] = value
    with pytest.raises(ValueError, match="triangle 3"):
        genusmap.uv_metrics(V, F, bad)
    with pytest.raises(ValueError, match="triangle 3"):  # the compiled module refuses them too
        genusmap.core.native.module().uv_metrics(V, F, bad.reshape(-1, 6), False)


@pytest.mark.parametrize("scale", [1e-100, 1.0, 1e80])
def test_unpacked_charts_keep_their_area_in_the_input_units(eight_at_unit_scale, scale):
    V, F, _, _, _ = eight_at_unit_scale
    r = genusmap.unwrap(V * scale, F, pack=False)
    uv = r["uv"]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    uv_area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1).sum() * scale ** 2
    assert r["metrics"]["area"] == pytest.approx(area, rel=1e-9)
    assert uv_area == pytest.approx(area, rel=1e-9)


@pytest.mark.parametrize("scale", [1e-300, 1e200])
def test_welding_works_at_any_scale(eight_at_unit_scale, scale):
    V, F, analysis, _, _ = eight_at_unit_scale
    # every triangle with its own vertices, as in an STL file: welding must join them back at any scale
    W = (V * scale)[F.reshape(-1)]
    G = np.arange(3 * len(F), dtype=np.int32).reshape(-1, 3)
    r = genusmap.analyze(W, G, weld=True)
    assert r["genus"] == 2 and r["vertices"] == analysis["vertices"]
    assert [x["count"] for x in r["repairs"] if x["kind"] == "welded_vertex"] == [3 * len(F) - len(V)]


@pytest.mark.parametrize("name,V", [("all at one point", np.zeros((4, 3))),
                                    ("collinear", np.array([[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3.0]]))])
def test_metrics_of_a_mesh_without_surface_are_refused(name, V):
    F = tetrahedron()[1]
    uv = np.random.default_rng(1).random((len(F), 3, 2))
    with pytest.raises(ValueError, match="non-zero area in 3D"):
        genusmap.uv_metrics(V, F, uv)


def test_uv_of_another_shape_is_refused_even_with_as_many_values(eight_uv):
    V, F, uv, _ = eight_uv
    with pytest.raises(ValueError, match=r"uv must have shape"):
        genusmap.uv_metrics(V, F, np.ascontiguousarray(uv.transpose(1, 0, 2)))
    assert genusmap.uv_metrics(V, F, uv.reshape(-1, 6))["flipped"] == 0  # (m, 6) is the same layout


@pytest.mark.parametrize("scale", [1e-45, 1e-30, 1.0, 1e30, 1e80, 1e300])
def test_charts_packed_together_are_scaled_to_one_common_unit_frame(scale):
    from genusmap import uvmaps

    first, second = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 1.0]]), np.array([[5.0, -4.0], [1.0, 1.0]])
    scaled = uvmaps.unit_scaled_uvs([first * scale, second * scale])
    assert max(np.abs(a).max() for a in scaled) == pytest.approx(1.0)
    assert np.allclose(scaled[0], first / 5.0) and np.allclose(scaled[1], second / 5.0)  # relative sizes kept
    assert all(np.isfinite(np.float32(a)).all() for a in scaled)


def test_stored_measurement_reports_collapsed_triangles_as_degenerate(eight_uv):
    from genusmap import uvmaps

    V, F, uv, _ = eight_uv
    result = genusmap.unwrap(V, F)
    stored = np.array(result["uv"])
    stored[5] = stored[5, 0]  # one triangle collapsed to a point when stored
    measured = uvmaps.measure_stored_uvs(result, V, F, stored)
    assert measured["metrics"]["degenerate"] == 1
    assert measured["metrics"]["flipped"] >= 1
    assert measured["computed_metrics"]["degenerate"] == 0


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_a_vertex_no_face_uses_is_left_out_whatever_its_coordinates(value):
    """Exported files keep stray vertices: one no face uses takes no part in any result, even with a non-finite
    coordinate (a vertex the faces use is still refused by name)."""
    V, F = combine(bipyramid(6), tetrahedron())
    V = np.vstack([V, [[value, 0.0, 0.0], [1e9, 1e9, 1e9]]])
    report = genusmap.analyze(V, F, weld=True)
    assert report["vertices"] == 12 and report["genus"] == 0
    unused = [w for w in report["warnings"] if w["kind"] == "unreferenced_vertex"]
    assert unused and "(1 of them with a non-finite coordinate)" in unused[0]["message"]
    r = genusmap.unwrap(V, F)
    assert r["metrics"]["flipped"] == 0 and np.isfinite(r["uv"]).all() and (r["chart"] >= 0).all()
    s = genusmap.spherical_embedding(V, F)
    assert s["bijective"] and np.isfinite(s["positions"]).all()
    m = genusmap.morph((V, F[:12]), tetrahedron(), frames=2)
    assert all(np.isfinite(frame[0]).all() for frame in m["frames"])
    V[F[0, 0]] = value
    with pytest.raises(ValueError, match=f"vertex {F[0, 0]} has a non-finite coordinate"):
        genusmap.analyze(V, F)


def test_each_charts_flips_are_counted_on_the_packed_uvs():
    """A method that is not bijective on needles (harmonic, negative cotangent weights): the charts' flip counts are
    those of the UVs returned (packed), so they add up to the total, and both match uv_metrics on the result."""
    V, F = needle_sphere(2, 10)
    r = genusmap.unwrap(V, F, method="harmonic")
    assert r["metrics"]["flipped"] > 0  # the case this tests
    assert sum(c["flipped"] for c in r["charts"]) == r["metrics"]["flipped"]
    assert genusmap.uv_metrics(V, F, r["uv"], overlaps=False)["flipped"] == r["metrics"]["flipped"]
