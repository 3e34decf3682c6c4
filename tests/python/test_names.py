"""Option and result names come from one table per enum in the library: the API's tuples are those tables, every
name is accepted and means its own choice, a wrong name is refused with the accepted names listed (by the API and
by the native module alike), and results that name vertices use the input's vertex numbering everywhere."""

import numpy as np
import pytest

import genusmap
from genusmap.core import api
from genusmap.core.native import module
from test_cut_handles import cut_components

# option -> the API tuple built from the native table
API_TUPLES = {
    "method": api.UNWRAP_METHODS,
    "mode": api.CUT_MODES,
    "join": api.JOIN_METHODS,
    "boundary": api.BOUNDARY_SHAPES,
    "spacing": api.BOUNDARY_SPACINGS,
    "sphere_mode": api.SPHERE_MODES,
    "holes": api.SPHERE_HOLES,
}


def torus(n_major=16, n_minor=8, major=1.0, minor=0.4, center=(0.0, 0.0, 0.0)):
    """A closed genus-1 grid torus, outward-oriented triangles."""
    u, v = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    a, b = 2 * np.pi * u.ravel() / n_major, 2 * np.pi * v.ravel() / n_minor
    V = np.stack([(major + minor * np.cos(b)) * np.cos(a), (major + minor * np.cos(b)) * np.sin(a),
                  minor * np.sin(b)], axis=1) + np.asarray(center)
    index = lambda i, j: (i % n_major) * n_minor + (j % n_minor)  # noqa: E731
    F = []
    for i in range(n_major):
        for j in range(n_minor):
            p, q, r, s = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            F += [[p, q, r], [p, r, s]]
    return V.astype(np.float64), np.asarray(F, dtype=np.int32)


def disk(rings=4, sectors=12):
    """A disk (a shallow cap over an ellipse): a centre vertex and rings of vertices; the boundary is the outer
    ring."""
    V, F = [[0.0, 0.0, 0.0]], []
    for r in range(1, rings + 1):
        for k in range(sectors):
            t = 2 * np.pi * (k + 0.5 * (r % 2)) / sectors
            V.append([r * np.cos(t), r * np.sin(t) * 0.6, 0.0])
    ring = lambda r, k: 1 + (r - 1) * sectors + k % sectors  # noqa: E731
    for k in range(sectors):
        F.append([0, ring(1, k), ring(1, k + 1)])
    for r in range(1, rings):
        for k in range(sectors):
            a, b = ring(r, k), ring(r, k + 1)
            c, d = ring(r + 1, k), ring(r + 1, k + 1)
            if r % 2:
                F += [[a, c, d], [a, d, b]]
            else:
                F += [[a, c, b], [b, c, d]]
    V = np.asarray(V, dtype=np.float64)
    V[:, 2] = 0.05 * (V[:, 0] ** 2 + V[:, 1] ** 2)
    return V, np.asarray(F, dtype=np.int32)


def input_edges(F):
    return {tuple(sorted((int(f[i]), int(f[(i + 1) % 3])))) for f in F for i in range(3)}


def pairs(seams):
    return {tuple(sorted(map(int, s))) for s in seams}


# ------------------------------------------------------------------------------------------------ the tables

def test_api_tuples_are_the_native_tables():
    names = module().option_names()
    assert set(names) == set(API_TUPLES)
    for option, table in names.items():
        assert API_TUPLES[option] == tuple(table), option
        assert len(table) >= 2 and len(set(table)) == len(table) and all(isinstance(n, str) and n for n in table)
    assert api.UNWRAP_METHODS == ("auto", "tutte", "mvc", "harmonic", "conformal", "bff")
    assert api.CUT_MODES == ("lee", "paragraph") and api.JOIN_METHODS == ("geodesic", "parameter")
    assert api.BOUNDARY_SHAPES == ("circle", "square") and api.BOUNDARY_SPACINGS == ("arc_length", "uniform")
    assert api.SPHERE_MODES == ("conformal", "area_balanced") and api.SPHERE_HOLES == ("fill", "refuse")


def test_result_names_are_the_values_results_take():
    names = module().result_names()
    assert names["cut method"] == ("reeb", "reeb+tree-cotree", "tree-cotree", "already-disk", "single-cut",
                                   "skipped")
    assert names["loop kind"] == ("handle", "tunnel", "unknown")
    V, F = torus()
    for kwargs in ({}, {"tree_cotree": True}):
        result = genusmap.cut_handles(V, F, **kwargs)
        assert [c["method"] for c in result["components"]] == ["tree-cotree" if kwargs else "reeb"]
        assert all(loop["kind"] in names["loop kind"] for loop in result["loops"])
        assert len(result["loops"]) == (0 if kwargs else 1)  # the Reeb path draws the torus's one handle loop
    assert genusmap.cut_handles(*disk())["components"][0]["method"] == "already-disk"


# ------------------------------------------------------------------------------- every name means its choice

@pytest.mark.parametrize("method", [m for m in api.UNWRAP_METHODS if m != "auto"])
def test_every_unwrap_method_name_selects_that_map(method):
    V, F = disk()
    result = genusmap.unwrap(V, F, method=method)
    assert [c["method"] for c in result["charts"]] == [method]
    assert result["metrics"]["flipped"] == 0


def test_the_method_names_give_different_maps():
    """Each name selects its own map, not a label on a shared one: on the cap over an ellipse (unequal edges, so the
    weights of every method differ) no two methods give the same shape of UV layout."""
    V, F = disk()
    layouts = {}
    for method in api.UNWRAP_METHODS:
        uv = genusmap.unwrap(V, F, method=method, pack=False, target_energy=0.0)["uv"].reshape(-1, 2)
        uv = uv - uv.mean(axis=0)
        layouts[method] = np.sort(np.linalg.norm(uv, axis=1) / np.linalg.norm(uv, axis=1).max())
    names = list(layouts)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert np.abs(layouts[a] - layouts[b]).max() > 1e-6, (a, b)


def test_auto_selects_the_refined_map():
    V, F = disk()
    charts = genusmap.unwrap(V, F, method="auto", target_energy=0.0)["charts"]
    assert len(charts) == 1 and charts[0]["method"] not in api.UNWRAP_METHODS[1:]


def boundary_uv(V, F, **options):
    """The UV of the disk's outer-ring vertices in boundary order, unpacked."""
    result = genusmap.unwrap(V, F, pack=False, **options)
    uv = np.zeros((len(V), 2))
    uv[F.ravel()] = result["uv"].reshape(-1, 2)
    outer = np.arange(len(V) - 12, len(V))
    return uv[outer]


@pytest.mark.parametrize("method", ["tutte", "mvc", "harmonic"])
def test_every_boundary_and_spacing_name_selects_that_curve(method):
    V, F = disk()
    circle = boundary_uv(V, F, method=method, boundary="circle", spacing="uniform")
    radius = np.linalg.norm(circle - circle.mean(axis=0), axis=1)
    assert np.ptp(radius) < 1e-9 * radius.mean()  # on a circle
    steps = np.linalg.norm(np.roll(circle, -1, axis=0) - circle, axis=1)
    assert np.ptp(steps) < 1e-9 * steps.mean()  # uniform: equal chords
    square = boundary_uv(V, F, method=method, boundary="square", spacing="uniform")
    lo, hi = square.min(axis=0), square.max(axis=0)
    on_side = np.isclose(square, lo, atol=1e-9 * np.ptp(square)) | np.isclose(square, hi, atol=1e-9 * np.ptp(square))
    assert on_side.any(axis=1).all()  # every boundary vertex on a side of the square
    assert np.ptp(np.linalg.norm(square - square.mean(axis=0), axis=1)) > 0.05 * np.ptp(square)  # not a circle
    arc = boundary_uv(V, F, method=method, boundary="circle", spacing="arc_length")
    arc_steps = np.linalg.norm(np.roll(arc, -1, axis=0) - arc, axis=1)
    assert np.ptp(arc_steps) > 0.05 * arc_steps.mean()  # the ellipse's unequal edges give unequal chords


@pytest.mark.parametrize("mode", api.CUT_MODES)
@pytest.mark.parametrize("join", api.JOIN_METHODS)
def test_every_cut_mode_and_join_name_is_accepted(mode, join):
    V, F = torus()
    for result in (genusmap.cut_handles(V, F, mode=mode, join=join),
                   genusmap.unwrap(V, F, mode=mode, join=join, method="tutte")):
        components = result["components"] if "components" in result else result["cut"]
        assert [c["disk"] for c in components] == [True]
        assert pairs(result["seams"]) <= input_edges(F)
        (opened,) = cut_components(V, F, result["seams"])  # checked here, not by the library's own flag
        assert (opened["euler_characteristic"], opened["boundary_loops"]) == (1, 1)


# -------------------------------------------------------------------------------------- wrong names and keys

def listed(names):
    quoted = [f"'{n}'" for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]


@pytest.mark.parametrize("option", sorted(API_TUPLES))
def test_a_wrong_name_is_refused_with_the_accepted_names(option):
    V, F = torus(8, 4)
    call = {"method": "unwrap", "boundary": "unwrap", "spacing": "unwrap", "mode": "cut_handles",
            "join": "cut_handles", "sphere_mode": "spherical_embedding", "holes": "spherical_embedding"}[option]
    keyword = "mode" if option == "sphere_mode" else option  # spherical_embedding(mode=...): the table's own name
    with pytest.raises(ValueError) as info:
        getattr(genusmap, call)(V, F, **{keyword: "lscm"})
    message = str(info.value)
    assert message.startswith(f"{keyword} must be") and message.endswith("got 'lscm'"), message
    assert all(f"'{name}'" in message for name in API_TUPLES[option]), message
    # the native module, which the API calls by keyword, says the same from the library's table
    with pytest.raises(ValueError) as native:
        getattr(module(), call)(V, F, **{keyword: "lscm"})
    assert str(native.value) == f"{option} must be {listed(API_TUPLES[option])}, got 'lscm'"


def test_the_native_functions_refuse_unknown_keywords_and_wrong_types():
    V, F = torus(8, 4)
    with pytest.raises(ValueError, match=r"^unwrap\(\) has no option 'methods' \(options: .*\bmethod\b.*\)$"):
        module().unwrap(V, F, methods="auto")
    with pytest.raises(ValueError, match=r"^cut_handles\(\) has no option 'smooth' \(options: .*smoothing.*\)$"):
        module().cut_handles(V, F, smooth=True)
    with pytest.raises(ValueError, match=r"^iterations cannot be 'many'$"):
        module().unwrap(V, F, iterations="many")
    with pytest.raises(ValueError, match=r"^mode cannot be 3$"):
        module().cut_handles(V, F, mode=3)


# ------------------------------------------------------------------------------------- one vertex numbering

def soup(V, F):
    """Every triangle with its own three vertices (an unwelded STL): input vertex 3f + k is corner k of face f."""
    return V[F.ravel()].copy(), np.arange(3 * len(F), dtype=np.int32).reshape(-1, 3)


def check_one_numbering(V, F, weld):
    """cut_handles' and unwrap's seams and loops name input vertices: input edges, the same cut in both, and the
    cut's seams given back to unwrap open the same charts without any handle cut added. Welded input vertices are one
    point, and the result names one of them, so with weld an edge is compared by its end positions."""
    position_edges = {tuple(sorted((tuple(V[a]), tuple(V[b])))) for a, b in input_edges(F)}

    def on_input_edges(vertex_pairs):
        return all(tuple(sorted((tuple(V[a]), tuple(V[b])))) in position_edges for a, b in vertex_pairs)

    if not weld:
        assert len(position_edges) == len(input_edges(F))  # no two vertices at one point: the same test as indices
    cut = genusmap.cut_handles(V, F, weld=weld)
    assert len(cut["seams"]) > 0 and on_input_edges(cut["seams"])
    assert cut["loops"]
    for loop in cut["loops"]:
        ring = [int(v) for v in loop["vertices"]]
        assert on_input_edges(zip(ring, ring[1:] + ring[:1]))
    auto = genusmap.unwrap(V, F, weld=weld, method="tutte", max_cones=0)
    assert on_input_edges(auto["seams"])
    assert pairs(auto["added_seams"]) == pairs(cut["seams"])
    given = genusmap.unwrap(V, F, seams=cut["seams"], weld=weld, method="tutte")
    assert len(given["added_seams"]) == 0 and pairs(given["seams"]) >= pairs(cut["seams"])
    assert all(c["disk"] for c in given["charts"]) and given["metrics"]["flipped"] == 0
    return cut


def test_seams_are_input_vertices_when_the_build_welds():
    V, F = soup(*torus())
    cut = check_one_numbering(V, F, weld=True)
    # the welded mesh has 128 vertices; the seams name soup vertices well beyond that
    assert np.max(cut["seams"]) >= 128


def test_seams_are_input_vertices_when_the_build_splits_a_vertex():
    # two tori touching at one vertex: the repair splits it, so the mesh numbering differs from the input's
    V1, F1 = torus()
    V2, F2 = torus(center=(2 * 1.4, 0.0, 0.0))
    touch, other = int(np.argmax(V1[:, 0])), int(np.argmin(V2[:, 0]))
    V2 = V2 + (V1[touch] - V2[other])
    index = np.where(np.arange(len(V2)) < other, np.arange(len(V2)), np.arange(len(V2)) - 1) + len(V1)
    index[other] = touch  # the second torus's nearest vertex is the first's farthest: one shared vertex
    V = np.vstack([V1, np.delete(V2, other, axis=0)])
    F = np.vstack([F1, index[F2]]).astype(np.int32)
    report = genusmap.analyze(V, F)
    assert report["components"] and any(r["kind"] == "nonmanifold_vertex" for r in report["repairs"]), report["repairs"]
    check_one_numbering(V, F, weld=False)
