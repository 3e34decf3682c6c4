"""genusmap.unwrap through the Python API, checked with independent numpy code: UV orientation per triangle, UV
continuity exactly across non-seam edges, each chart a disk (cut open and counted here), the metrics recomputed,
polygons kept in one piece, user seams, progress and cancel, clear errors."""

import numpy as np
import pytest

import genusmap
from test_cut_handles import cut_components, cut_open

ORIENTED = ["bob_small.ply", "eight.off", "couplingdown.off", "3holes.off", "fertility.off", "knot2.off",
            "rocker-arm.obj", "spot.obj", "holes.off", "camelhead.off", "double-torus-3-holes.off", "suzanne.obj",
            "elephant-with-holes.off"]


def signed_areas(uv):
    a, b, c = uv[:, 0], uv[:, 1], uv[:, 2]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def singular_values(V, F, uv):
    """Per triangle s1 >= s2 of the map from the 3D triangle's plane to UV (numpy SVD)."""
    P = V[F]
    e1, e2 = P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]
    x = e1 / np.linalg.norm(e1, axis=1)[:, None]
    n = np.cross(e1, e2)
    y = np.cross(n / np.linalg.norm(n, axis=1)[:, None], x)
    X = np.stack([np.stack([(e1 * x).sum(1), (e1 * y).sum(1)], 1), np.stack([(e2 * x).sum(1), (e2 * y).sum(1)], 1)], 2)
    U = np.stack([uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]], 2)
    J = U @ np.linalg.inv(X)
    return np.linalg.svd(J, compute_uv=False), np.linalg.norm(n, axis=1) / 2


def check_charts(V, F, result, holes_kept=True):
    """UVs agree across every non-seam interior edge and differ across every seam; each chart is a disk (with
    ``holes_kept``: a disk with holes, the mesh's own)."""
    uv, seams = result["uv"], result["seams"]
    seam_set = {tuple(s) for s in seams.tolist()}
    F_cut, sides = cut_open(F, seams)
    for (a, b), faces in sides.items():
        if len(faces) != 2:
            continue
        (f, i), (g, j) = faces
        ua = uv[f, list(F[f]).index(a)], uv[g, list(F[g]).index(a)]
        ub = uv[f, list(F[f]).index(b)], uv[g, list(F[g]).index(b)]
        same = np.allclose(ua[0], ua[1], atol=1e-12) and np.allclose(ub[0], ub[1], atol=1e-12)
        assert same != ((a, b) in seam_set), f"edge ({a}, {b}): UVs {'agree' if same else 'differ'} across it"
    # chi and boundary loops of every piece of the numpy cut (a chart can hold several pieces when kept holes and
    # seams together enclose one)
    assert result["chart"].min() >= 0
    piece = list(range(len(F_cut)))

    def root(x):
        while piece[x] != x:
            piece[x] = piece[piece[x]]
            x = piece[x]
        return x

    owner = {}
    for t, tri in enumerate(F_cut):
        for k in range(3):
            e = tuple(sorted((int(tri[k]), int(tri[(k + 1) % 3]))))
            if e in owner:
                piece[root(t)] = root(owner[e])
            else:
                owner[e] = t
    pieces = np.array([root(t) for t in range(len(F_cut))])
    for c in np.unique(pieces):
        faces = F_cut[pieces == c]
        edges = {tuple(sorted((int(t[k]), int(t[(k + 1) % 3])))) for t in faces for k in range(3)}
        count = {}
        for t in faces:
            for k in range(3):
                e = tuple(sorted((int(t[k]), int(t[(k + 1) % 3]))))
                count[e] = count.get(e, 0) + 1
        boundary = [e for e, n in count.items() if n == 1]
        chi = len(np.unique(faces)) - len(edges) + len(faces)
        parent = {}

        def find(x):
            while parent.setdefault(x, x) != x:
                x = parent[x]
            return x

        for a, b in boundary:
            parent[find(a)] = find(b)
        loops = len({find(a) for e in boundary for a in e})
        # where two holes of the input touch at a vertex their loops merge above: count them apart again
        degree = {}
        for a, b in boundary:
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        loops += sum(d // 2 - 1 for d in degree.values())
        # a disk, apart from the mesh's own holes that fill_holes keeps inside the chart: genus 0, chi = 2 - loops
        assert loops >= 1 and chi == 2 - loops, f"chart {c}: chi {chi}, {loops} boundary loops"
        if not holes_kept:
            assert (chi, loops) == (1, 1), f"chart {c}: chi {chi}, {loops} boundary loops"


@pytest.mark.parametrize("name", ORIENTED)
def test_default_unwrap_is_bijective_per_chart(meshes, name):
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    uv = result["uv"]
    assert uv.shape == (len(F), 3, 2) and uv.dtype == np.float64 and np.all(np.isfinite(uv))
    assert result["chart"].shape == (len(F),) and result["chart"].dtype == np.int32
    assert np.all(signed_areas(uv) > 0), "a UV triangle is flipped or degenerate"
    assert uv.min() >= 0 and uv.max() <= 1
    check_charts(V, F, result)
    m = result["metrics"]
    assert m["flipped"] == 0 and m["overlaps"] == 0 and not m["overlaps_capped"]
    assert m["charts"] == len(np.unique(result["chart"])) == len(result["charts"])
    # the metrics, recomputed with numpy's SVD after scaling each chart to its 3D area
    sd = qc = weight = 0.0
    for c in np.unique(result["chart"]):
        sel = result["chart"] == c
        s, area = singular_values(V, F[sel], uv[sel])
        scale = np.sqrt(area.sum() / np.abs(signed_areas(uv[sel])).sum())
        s = s * scale
        sd += (area * (s ** 2).sum(1) + area * (s ** -2.0).sum(1)).sum()
        qc += (area * s[:, 0] / s[:, 1]).sum()
        weight += area.sum()
    assert m["symmetric_dirichlet"] == pytest.approx(sd / weight, rel=1e-6)
    assert m["quasi_conformal_mean"] == pytest.approx(qc / weight, rel=1e-6)
    # uv_metrics finds the charts from shared UVs and measures the same (a chart can fall into several UV islands
    # when its seams and the holes it keeps enclose a piece; each island is then scaled on its own)
    again = genusmap.uv_metrics(V, F, uv)
    assert again["charts"] >= m["charts"]
    if again["charts"] == m["charts"]:
        assert again["symmetric_dirichlet"] == pytest.approx(m["symmetric_dirichlet"], rel=1e-9)
    assert again["flipped"] == 0 and again["overlaps"] == 0


def test_camelhead_thresholds(meshes):
    V, F = genusmap.read_mesh(meshes / "camelhead.off")
    auto = genusmap.unwrap(V, F)["metrics"]
    assert auto["flipped"] == 0 and auto["overlaps"] == 0
    assert auto["symmetric_dirichlet"] <= 60 and auto["quasi_conformal_mean"] <= 1.15
    conformal = genusmap.unwrap(V, F, method="conformal")["metrics"]
    assert conformal["flipped"] == 0 and conformal["quasi_conformal_mean"] <= 1.15
    mvc = genusmap.unwrap(V, F, method="mvc")["metrics"]
    assert mvc["flipped"] == 0 and auto["symmetric_dirichlet"] < mvc["symmetric_dirichlet"]


def seam_forest_components(edges):
    """Union-find over seam edges (k,2): (root per vertex dict, True if the edges hold no cycle)."""
    parent = {}

    def root(v):
        parent.setdefault(v, v)
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    acyclic = True
    for a, b in np.asarray(edges).reshape(-1, 2):
        ra, rb = root(int(a)), root(int(b))
        acyclic = acyclic and ra != rb
        parent[ra] = rb
    return root, acyclic


def test_distortion_cones_cut_trees_to_the_boundary(meshes):
    V, F = genusmap.read_mesh(meshes / "camelhead.off")
    result = genusmap.unwrap(V, F)
    cones = result["cone_seams"]
    assert len(cones) > 0 and result["charts"][0]["cones"] > 0
    used = {tuple(e) for e in result["seams"].tolist()}
    assert {tuple(e) for e in cones.tolist()} <= used
    # the cone seams form trees, each reaching the head's boundary (the neck): the chart stays one disk
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    boundary = set(unique[count == 1].ravel().tolist())
    root, acyclic = seam_forest_components(cones)
    assert acyclic
    trees = {}
    for v in set(cones.ravel().tolist()):
        trees.setdefault(root(v), set()).add(v)
    assert all(tree & boundary for tree in trees.values())
    assert result["metrics"]["charts"] == 1
    check_charts(V, F, result, holes_kept=False)
    # no cones: none of those seams; a tighter scale limit: at least as many cones
    plain = genusmap.unwrap(V, F, max_cones=0)
    assert len(plain["cone_seams"]) == 0 and plain["charts"][0]["cones"] == 0
    assert plain["metrics"]["quasi_conformal_mean"] > result["metrics"]["quasi_conformal_mean"]
    tight = genusmap.unwrap(V, F, max_scale=2.0)
    assert tight["charts"][0]["cones"] >= result["charts"][0]["cones"]
    assert tight["metrics"]["flipped"] == 0
    # the user's seams are kept as they are, and fixed-boundary maps get no cones
    given = genusmap.unwrap(V, F, seams=result["seams"])
    assert len(given["cone_seams"]) == 0 and len(given["seams"]) == len(result["seams"])
    assert len(genusmap.unwrap(V, F, method="mvc")["cone_seams"]) == 0
    for bad in (dict(max_cones=-1), dict(max_scale=0.5), dict(target_energy=-1)):
        with pytest.raises(ValueError, match=next(iter(bad))):
            genusmap.unwrap(V, F, **bad)


@pytest.mark.parametrize("fill_holes", [True, False])
@pytest.mark.parametrize("name", ["messy/polygon_mesh.off", "elephant-with-holes.off"])
def test_many_holes_do_not_jam_the_refinement(meshes, name, fill_holes):
    # Kept holes squeezed by a circle map, or linked into one long boundary pressed against itself: the refinement
    # (scaffolded once the boundary refuses a step) must not stall against it.
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    m = genusmap.unwrap(V, F, tri_polygon=tri_polygon, fill_holes=fill_holes)["metrics"]
    assert m["flipped"] == 0 and m["overlaps"] == 0 and m["symmetric_dirichlet"] < 5


def test_target_energy_stops_the_refinement(meshes):
    V, F = genusmap.read_mesh(meshes / "rocker-arm.obj")
    quick = genusmap.unwrap(V, F)
    full = genusmap.unwrap(V, F, target_energy=0)
    assert all(c["iterations"] == 0 and c["symmetric_dirichlet"] <= 4.4 + 1e-9 for c in quick["charts"])
    assert all(c["iterations"] > 0 for c in full["charts"])
    assert full["metrics"]["symmetric_dirichlet"] < quick["metrics"]["symmetric_dirichlet"]
    assert full["metrics"]["flipped"] == quick["metrics"]["flipped"] == 0


def log_area_scale_variance(V, F, uv):
    """Area-weighted variance over triangles of log(UV area / 3D area) (scale-free: a global rescale cancels)."""
    e1, e2 = V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]
    area3 = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    area2 = 0.5 * signed_areas(uv)
    keep = (area3 > 0) & (area2 > 0)
    w, x = area3[keep], np.log(area2[keep] / area3[keep])
    mean = np.sum(w * x) / np.sum(w)
    return float(np.sum(w * (x - mean) ** 2) / np.sum(w))


def test_area_balanced_boundary_lowers_the_distortion(meshes):
    V, F = genusmap.read_mesh(meshes / "camelhead.off")
    balanced = genusmap.unwrap(V, F)
    kept = genusmap.unwrap(V, F, balance_steps=0)
    for result in (balanced, kept):
        measured = genusmap.uv_metrics(V, F, result["uv"])  # all-pairs overlap test, independent of unwrap's proof
        assert measured["flipped"] == 0 and measured["overlaps"] == 0
        assert int((signed_areas(result["uv"]) <= 0).sum()) == 0
    assert "balanced" in balanced["charts"][0]["method"]
    assert "balanced" not in kept["charts"][0]["method"]
    # the same seams (cones are placed before the map), less area distortion, the same angle distortion
    assert np.array_equal(balanced["seams"], kept["seams"])
    assert log_area_scale_variance(V, F, balanced["uv"]) < 0.8 * log_area_scale_variance(V, F, kept["uv"])
    assert balanced["metrics"]["symmetric_dirichlet"] < kept["metrics"]["symmetric_dirichlet"] - 0.05
    assert balanced["metrics"]["quasi_conformal_mean"] <= kept["metrics"]["quasi_conformal_mean"] + 0.02
    with pytest.raises(ValueError, match="balance_steps"):
        genusmap.unwrap(V, F, balance_steps=-1)


@pytest.mark.parametrize("method", ["tutte", "mvc", "harmonic", "conformal", "bff"])
def test_other_methods(meshes, method):
    V, F = genusmap.read_mesh(meshes / "fertility.off")
    result = genusmap.unwrap(V, F, method=method)
    assert all(c["method"] in (method, {"mvc": "mvc"}.get(method)) for c in result["charts"])
    if method in ("tutte", "mvc", "harmonic"):  # positive weights, convex boundary: bijective by construction
        assert np.all(signed_areas(result["uv"]) > 0)
    assert result["metrics"]["flipped"] == int((signed_areas(result["uv"]) <= 0).sum())


def test_polygons_stay_in_one_chart_with_shared_uvs(meshes):
    V, F, tri_polygon = genusmap.read_mesh(meshes / "suzanne.obj", polygons=True)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    uv, chart = result["uv"], result["chart"]
    for p in np.unique(tri_polygon):
        tris = np.flatnonzero(tri_polygon == p)
        assert len(np.unique(chart[tris])) == 1
        seen = {}
        for t in tris:
            for k in range(3):
                v = int(F[t, k])
                if v in seen:
                    assert np.array_equal(seen[v], uv[t, k]), f"polygon {p} splits at vertex {v}"
                seen[v] = uv[t, k]


def torus(n=40, k=20):
    i, j = np.meshgrid(np.arange(n), np.arange(k), indexing="ij")
    a, b = 2 * np.pi * i / n, 2 * np.pi * j / k
    V = np.stack([(2 + np.cos(b)) * np.cos(a), (2 + np.cos(b)) * np.sin(a), np.sin(b)], -1).reshape(-1, 3)
    idx = lambda i, j: (i % n) * k + (j % k)  # noqa: E731
    F = []
    for ii in range(n):
        for jj in range(k):
            F += [[idx(ii, jj), idx(ii + 1, jj), idx(ii + 1, jj + 1)],
                  [idx(ii, jj), idx(ii + 1, jj + 1), idx(ii, jj + 1)]]
    return V, np.array(F, dtype=np.int32)


def test_user_seams_define_the_charts():
    V, F = torus()
    meridian = [(j, (j + 1) % 20) for j in range(20)]
    longitude = [(i * 20, ((i + 1) % 40) * 20) for i in range(40)]
    both = genusmap.unwrap(V, F, seams=meridian + longitude)
    assert len(both["added_seams"]) == 0 and len(both["seams"]) == 60
    assert both["metrics"]["charts"] == 1 and both["metrics"]["flipped"] == 0
    check_charts(V, F, both, holes_kept=False)
    one = genusmap.unwrap(V, F, seams=meridian)  # a cylinder: the handle cut adds the rest
    assert len(one["added_seams"]) > 0 and one["metrics"]["flipped"] == 0
    check_charts(V, F, one, holes_kept=False)
    with pytest.raises(ValueError, match="not an edge"):
        genusmap.unwrap(V, F, seams=[(0, 47)])


def test_conformal_needs_no_pins_on_a_seamed_torus():
    # LSCM pinned at the farthest boundary pair folded this chart (a rectangle with four copies of one corner) at
    # every resolution; the spectral conformal map has no pins
    V, F = torus(64, 32)
    meridian = [(j, (j + 1) % 32) for j in range(32)]
    longitude = [(i * 32, ((i + 1) % 64) * 32) for i in range(64)]
    result = genusmap.unwrap(V, F, seams=meridian + longitude, method="conformal")
    m = result["metrics"]
    assert m["charts"] == 1 and m["flipped"] == 0 and m["overlaps"] == 0
    assert m["quasi_conformal_mean"] < 1.05
    assert np.all(signed_areas(result["uv"]) > 0)


def test_unpacked_charts_keep_their_3d_area(meshes):
    V, F = genusmap.read_mesh(meshes / "knot2.off")
    result = genusmap.unwrap(V, F, pack=False)
    assert result["metrics"]["packing_efficiency"] is None
    _, area = singular_values(V, F, result["uv"])
    for c in np.unique(result["chart"]):
        sel = result["chart"] == c
        assert np.abs(signed_areas(result["uv"][sel])).sum() == pytest.approx(area[sel].sum(), rel=1e-9)


def test_progress_and_cancel(meshes):
    V, F = genusmap.read_mesh(meshes / "camelhead.off")
    seen = []
    # target_energy=0: refine to convergence (the default stops at once when the coned conformal start is good)
    genusmap.unwrap(V, F, target_energy=0, progress=lambda fraction, stage: seen.append((fraction, stage)))
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[0] == 0.0 and fractions[-1] == 1.0
    assert {"cutting", "cones", "mapping", "refining", "packing", "done"} <= {s for _, s in seen}
    calls = []
    with pytest.raises(genusmap.Cancelled):
        genusmap.unwrap(V, F, progress=lambda fraction, stage: calls.append(stage) or len(calls) < 4)
    assert len(calls) == 4

    def broken(fraction, stage):
        raise RuntimeError("callback failed")

    with pytest.raises(RuntimeError, match="callback failed"):
        genusmap.unwrap(V, F, progress=broken)


def test_errors_are_clear(meshes):
    V, F = genusmap.read_mesh(meshes / "eight.off")
    with pytest.raises(ValueError, match="method must be one of"):
        genusmap.unwrap(V, F, method="abf")
    with pytest.raises(ValueError, match="margin"):
        genusmap.unwrap(V, F, margin=0.5)
    with pytest.raises(ValueError, match="boundary must be"):
        genusmap.unwrap(V, F, method="tutte", boundary="hexagon")
    bad = F.copy()
    bad[3, 1] = 10 ** 6
    with pytest.raises(ValueError, match="face 3"):
        genusmap.unwrap(V, bad)
    uv = genusmap.unwrap(V, F)["uv"]
    uv[5, 0, 0] = np.nan
    with pytest.raises(ValueError, match="triangle 5"):
        genusmap.uv_metrics(V, F, uv)
    with pytest.raises(ValueError, match="shape"):
        genusmap.uv_metrics(V, F, uv[:-1])


def test_non_orientable_strip_is_cut_along_its_orientation_clash(meshes):
    V, F = genusmap.read_mesh(meshes / "moebius.obj")
    result = genusmap.unwrap(V, F)
    assert result["metrics"]["charts"] == 1 and result["metrics"]["flipped"] == 0
    assert len(result["seams"]) == 4  # the four edges where the strip's orientation clashes
    assert np.array_equal(result["repair_seams"], result["seams"]) and len(result["added_seams"]) == 0


@pytest.mark.parametrize("name", ["elephant-with-holes.off", "messy/teapot.obj"])
def test_cone_seams_cut_no_piece_off_between_kept_holes(meshes, name):
    """A cone's seam never passes through a kept hole's rim: through two rim vertices of one hole it would cut the
    mesh between them off (one chart, joined through the hole's virtual cone, but a UV island of its own)."""
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    assert len(result["cone_seams"]) > 0
    before = len(genusmap.analyze(V, F)["components"])
    assert len(cut_components(V, F, result["cone_seams"])) == before


def test_the_elephant_with_kept_holes_maps_to_one_uv_island(meshes):
    """Its handle cut's paths touch kept holes' rims twice in six places: the seams run along those rims, so no piece
    between a path and a rim becomes a UV island of its own."""
    V, F, tri_polygon = genusmap.read_mesh(meshes / "elephant-with-holes.off", polygons=True)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    assert result["metrics"]["flipped"] == 0 and result["metrics"]["overlaps"] == 0
    assert genusmap.uv_metrics(V, F, result["uv"], overlaps=False)["charts"] == 1


@pytest.mark.parametrize("name", ["holes.off", "elephant-with-holes.off", "double-torus-3-holes.off"])
def test_holes_stay_holes_or_are_linked(meshes, name):
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    kept = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    linked = genusmap.unwrap(V, F, tri_polygon=tri_polygon, fill_holes=False)
    for result, holes_kept in ((kept, True), (linked, False)):
        assert result["metrics"]["flipped"] == 0 and result["metrics"]["overlaps"] == 0
        assert np.all(signed_areas(result["uv"]) > 0)
        check_charts(V, F, result, holes_kept=holes_kept)
    # Kept holes need no seam to reach them. (Not so on the elephant: its 106 kept holes' cone caps make the chart
    # curve, which cone seams relieve, while its holes linked by seams map to 4.4 with none.)
    if name == "holes.off":
        assert kept["metrics"]["seam_length"] < linked["metrics"]["seam_length"]
        assert kept["metrics"]["symmetric_dirichlet"] <= linked["metrics"]["symmetric_dirichlet"]


def test_overlap_prevention_keeps_each_chart_from_folding_over_itself(meshes):
    """Without the boundary check the refinement lets spot's chart fold over itself (reported, and found by
    uv_metrics' all-pairs test); with it, the default, no two triangles of a chart overlap."""
    V, F = genusmap.read_mesh(meshes / "spot.obj")
    folded = genusmap.unwrap(V, F, prevent_overlap=False)
    kept = genusmap.unwrap(V, F)
    assert folded["metrics"]["flipped"] == 0 and kept["metrics"]["flipped"] == 0
    assert genusmap.uv_metrics(V, F, folded["uv"])["overlaps"] > 0
    assert folded["metrics"]["overlaps"] > 0
    assert genusmap.uv_metrics(V, F, kept["uv"])["overlaps"] == 0 and kept["metrics"]["overlaps"] == 0


@pytest.mark.parametrize("name", ["double-torus-3-holes.off", "holes.off"])
def test_parameter_domain_linking_gives_one_bijective_disk(meshes, name):
    """Para-Graph's boundary linking (straight cuts in the parameter domain of the handle-cut genus-0 surface with
    its k boundaries) through unwrap: one bijective disk per component."""
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon, join="parameter", fill_holes=False)
    assert result["metrics"]["flipped"] == 0 and result["metrics"]["overlaps"] == 0
    assert np.all(signed_areas(result["uv"]) > 0)
    assert len(result["seams"]) > 0
    check_charts(V, F, result, holes_kept=False)
    assert genusmap.uv_metrics(V, F, result["uv"])["overlaps"] == 0


def test_report_lines_say_what_the_unwrap_did(meshes):
    """The operator's and the command line's summary line and warnings, from a result."""
    from genusmap import uvmaps

    V, F = genusmap.read_mesh(meshes / "spot.obj")
    good = genusmap.unwrap(V, F)
    m = good["metrics"]
    line = uvmaps.unwrap_summary_line(good, name="spot", seams_mode="automatic")
    assert line.startswith(f"spot: {m['charts']} chart{'' if m['charts'] == 1 else 's'}, 0 flipped, ")
    assert f"quasi-conformal mean {m['quasi_conformal_mean']:.4g} (max {m['quasi_conformal_max']:.4g})" in line
    assert f"symmetric Dirichlet {m['symmetric_dirichlet']:.4g}" in line
    assert f"{len(good['seams'])} seam edges (automatic cut)" in line
    cones = sum(chart["cones"] for chart in good["charts"])
    assert cones > 0 and f"{cones} cone{'' if cones == 1 else 's'} cut to the boundary" in line
    assert not [level for level, _ in uvmaps.unwrap_messages(good, "spot") if level == "WARNING"]
    folded = genusmap.unwrap(V, F, prevent_overlap=False)
    messages = uvmaps.unwrap_messages(folded, "spot")
    folding = [chart for chart in folded["charts"] if chart["overlaps"] > 0]
    assert folding
    for chart in folding:
        expected = f"spot: chart {chart['index']}: {chart['overlaps']} overlapping triangle pair(s)"
        assert ("WARNING", expected) in messages
    V, F = genusmap.read_mesh(meshes / "elephant-with-holes.off")
    conformal = genusmap.unwrap(V, F, method="conformal")  # not flip-free there: the warning says how many
    messages = uvmaps.unwrap_messages(conformal, "elephant")
    flipping = [chart for chart in conformal["charts"] if chart["flipped"] > 0]
    assert flipping
    for chart in flipping:
        assert ("WARNING", f"elephant: chart {chart['index']}: {chart['flipped']} flipped triangle(s)") in messages
    assert f"{conformal['metrics']['flipped']} flipped" in uvmaps.unwrap_summary_line(conformal)


def test_a_face_of_zero_area_is_left_out_of_the_distortion(meshes):
    """eight with one face made (numerically) flat, a corner moved onto the middle of its opposite side: it has no
    shape to keep, so it neither counts as flipped nor makes the distortion of a flip-free map enormous."""
    V, F = genusmap.read_mesh(str(meshes / "eight.off"))
    V = V.copy()
    a, b, c = F[100]
    V[c] = 0.5 * (V[a] + V[b])
    plain = genusmap.unwrap(*genusmap.read_mesh(str(meshes / "eight.off")))["metrics"]["symmetric_dirichlet"]
    for method in ("auto", "tutte", "mvc"):
        result = genusmap.unwrap(V, F, method=method)
        metrics = result["metrics"]
        assert metrics["flipped"] == 0 and metrics["degenerate"] == 0, method
        assert np.isfinite(metrics["symmetric_dirichlet"]) and metrics["symmetric_dirichlet"] < 100.0, method
        assert "chart_not_bijective" not in [w["kind"] for w in result["warnings"]], method
        uv = result["uv"]
        signed = (uv[:, 1, 0] - uv[:, 0, 0]) * (uv[:, 2, 1] - uv[:, 0, 1]) - \
            (uv[:, 1, 1] - uv[:, 0, 1]) * (uv[:, 2, 0] - uv[:, 0, 0])
        assert np.all(signed[result["chart"] >= 0] > 0.0), method  # every image, the flat face's too, turns one way
    assert genusmap.unwrap(V, F)["metrics"]["symmetric_dirichlet"] < 1.05 * plain


def test_a_dropped_duplicate_face_takes_the_corner_uvs_of_the_face_it_repeats(meshes):
    """A face given twice (once reversed too) is dropped by the repair (chart -1); its corners take the UVs of the
    kept face on the same vertices, not some other seam copy of each vertex, which would stretch it over the atlas."""
    V, F = genusmap.read_mesh(str(meshes / "rocker-arm.obj"))
    on_seam = np.zeros(len(V), dtype=bool)
    on_seam[genusmap.unwrap(V, F)["seams"].reshape(-1)] = True
    picks = np.flatnonzero(on_seam[F].any(axis=1))[::10]  # faces at a seam: their vertices have several UVs
    assert len(picks) > 10
    result = genusmap.unwrap(V, np.vstack([F, F[picks], F[picks][:, ::-1]]))
    uv = result["uv"]
    n = len(picks)
    assert np.all(result["chart"][len(F):] == -1)
    assert np.array_equal(uv[len(F):len(F) + n], uv[picks])
    assert np.array_equal(uv[len(F) + n:], uv[picks][:, ::-1])
