"""Handle removal (Lee et al.) and genus-n spherical parameterization: every result checked here from its meshes
alone (closed, genus 0, outward, free of self-intersections), the reconstruction's genus and distance, that every
input vertex keeps its place on one piece, and the n + 1 spheres' certificates."""

import math

import numpy as np
import pytest

import genusmap
import limb_shapes
import shapes
from genusmap.core.native import module
from test_spherical_embedding import check_bijective


GENUS_N = {"eight.off": 2, "bob_small.ply": 1, "3holes.off": 3, "rocker-arm.obj": 1, "fertility.off": 4,
           "couplingdown.off": 9, "knot2.off": 2}


def read(name, meshes):
    path = meshes / name
    if not path.exists():
        pytest.skip(f"{path} is missing")
    return genusmap.read_mesh(str(path))


def closed_genus_zero(V, F):
    """Every undirected edge in exactly two faces, run once each way; every component of genus 0 (Euler
    characteristic twice the components). Returns the number of components."""
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "an edge is run twice the same way"
    undirected = np.unique(np.sort(directed, axis=1), axis=0)
    assert 2 * len(undirected) == len(directed), "an edge is not shared by exactly two faces"
    used = np.unique(F)
    parent = np.arange(V.shape[0])

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in undirected:
        parent[find(a)] = find(b)
    components = len({find(v) for v in used})
    assert len(used) - len(undirected) + len(F) == 2 * components
    return components


def signed_volume(V, F):
    # about the piece's own centre: far from the origin the triple products would cancel to noise
    W = V - V[np.unique(F)].mean(axis=0)
    return float(np.einsum("ij,ij->i", W[F[:, 0]], np.cross(W[F[:, 1]], W[F[:, 2]])).sum() / 6.0)


def check_removal(V, F, result, genus):
    assert result["genus"] == genus
    assert len(result["negatives"]) == len(result["kinds"]) == len(result["handles"]) == genus
    pieces = [result["positive"]] + list(result["negatives"])
    origins = [result["positive_origin"]] + list(result["negative_origin"])
    used = np.unique(F)
    diagonal = np.linalg.norm(V[used].max(axis=0) - V[used].min(axis=0))
    for index, ((PV, PF), origin) in enumerate(zip(pieces, origins)):
        assert np.all(np.isfinite(PV))
        components = closed_genus_zero(PV, PF)
        assert index == 0 or components == 1, "a negative mesh falls apart"
        assert signed_volume(PV, PF) > 0.0, "a piece faces inward"
        assert not module().self_intersects(PV, PF)
        kept = origin >= 0
        assert np.allclose(PV[kept], V[origin[kept]], rtol=0.0, atol=1e-12 * diagonal), "an input vertex moved"
    covered = np.unique(np.concatenate([o[o >= 0] for o in origins]))
    assert np.array_equal(covered, used), "some input vertex is on no piece"
    assert set(result["kinds"]) <= {"difference", "union"}
    order = list(result["boolean_order"])  # the order the reconstruction below applied
    assert sorted(order) == list(range(genus))
    if result["overlapping"]:
        assert order == list(range(genus))[::-1]
    else:
        ranks = [0 if result["kinds"][k] == "union" else 1 for k in order]
        assert ranks == sorted(ranks), "a difference comes before a union"
    rec = result["reconstruction"]
    assert rec["computed"] and rec["ok"], rec["error"]
    assert rec["genus"] == genus
    assert 0.0 <= rec["hausdorff"] <= 0.005 * diagonal


@pytest.mark.parametrize("name", sorted(GENUS_N))
def test_every_handle_of_a_shared_mesh_comes_off(name, meshes):
    V, F = read(name, meshes)
    result = genusmap.remove_handles(V, F)
    check_removal(V, F, result, GENUS_N[name])
    assert len({h["component"] for h in result["handles"]}) == (2 if name == "knot2.off" else 1)


SMOOTHER = [pytest.param(name, marks=pytest.mark.xfail(strict=True, reason="crowded handles take the caps that clear "
                                                       "their strips best, not the smoothest"))
            if name == "couplingdown.off" else name for name in sorted(GENUS_N)]


@pytest.mark.parametrize("name", SMOOTHER)
def test_poisson_caps_crease_less_than_fans(name, meshes):
    """The mean angle between surface and cap normals across the rims, against flat centroid fans on the same rims."""
    V, F = read(name, meshes)
    handles = genusmap.remove_handles(V, F, reconstruction=False)["handles"]
    poisson = np.mean([h["rim_dihedral"] for h in handles])
    fan = np.mean([h["fan_rim_dihedral"] for h in handles])
    assert poisson < fan, (poisson, fan)


@pytest.mark.parametrize("columns, rows, factor", [(1, 1, 1), (2, 1, 1), (3, 3, 1), (3, 3, 2), (5, 5, 1)])
def test_hole_grids(columns, rows, factor):
    """Plates with a grid of through holes: coarse ones (a voxel wide between holes) need rounds, both loop kinds
    and subdivision before every strip is an annulus clear of the others."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(columns, rows, factor=factor))
    result = genusmap.remove_handles(V, F)
    check_removal(V, F, result, columns * rows)
    assert {h["kind"] for h in result["handles"]} <= {"difference", "union"}


def faces_run(F, way):
    """F as generated (outward) or with every face turned round (inward: the same surface, other tie-breaks)."""
    return F if way == "outward" else np.ascontiguousarray(F[:, ::-1])


@pytest.mark.parametrize("way", ["outward", "inward"])
@pytest.mark.parametrize("columns, rows", [(10, 5), (12, 6)])
def test_every_handle_of_a_crowded_hole_grid_comes_off(columns, rows, way):
    """A voxel between holes: the last handles' first loops wind between earlier caps where no strip or pair of caps
    fits, so they are tried along other loops; either way the faces run."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(columns, rows))
    F = faces_run(F, way)
    check_removal(V, F, genusmap.remove_handles(V, F), columns * rows)


def test_flat_caps_never_leave_the_positive_touching_itself():
    """Flat fans on the rims of a 10x5 hole grid: where two rounds' caps would meet at one point (apart by rounding
    in the working frame, one point once moved back to the input's units), the round is refused, so the result is
    either valid pieces or an error, never a positive that touches itself."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(10, 5))
    try:
        result = genusmap.remove_handles(V, F, poisson=False)
    except RuntimeError as error:
        assert "handles could be removed (last: " in str(error)
        return
    check_removal(V, F, result, 50)


@pytest.mark.parametrize("way", ["outward", "inward"])
def test_genus_100(way):
    """A 10x10 hole grid, a voxel between holes: cut bars merge holes, so late loops must run over earlier caps
    (overlapping parts, undone in reverse order) and the reconstruction still has genus 100."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(10, 10))
    F = faces_run(F, way)
    result = genusmap.remove_handles(V, F)
    check_removal(V, F, result, 100)
    assert result["overlapping"]


def test_genus_144():
    """A 12x12 hole grid: the crowded grid's last handles at the highest genus the tests generate."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(12, 12))
    check_removal(V, F, genusmap.remove_handles(V, F), 144)


def test_a_crowded_grid_turned_far_from_the_origin_loses_every_handle():
    """A 6x6 hole grid turned and moved 3e5 away: its rounds leave the last handle (the tie-breaks the rounding
    makes), so the component is done again with its vertices numbered otherwise; progress never goes back."""
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(6, 6))
    V = V @ np.linalg.qr(np.random.default_rng(3).normal(size=(3, 3)))[0].T - 3e5
    fractions = []
    result = genusmap.remove_handles(V, F, progress=lambda f, stage: fractions.append(f) or True)
    check_removal(V, F, result, 36)
    assert fractions == sorted(fractions) and fractions[-1] == 1.0


@pytest.mark.parametrize("kind, n, genus", [("lattice", 2, 28), ("refined grid", 7, 49)])
def test_crowded_high_genus(kind, n, genus):
    """A voxel lattice (bars one voxel thick) and a plate with 7x7 holes: every loop variant, caps crossed by later
    loops and (for the lattice) subdivision are needed before every handle comes off."""
    grid = shapes.lattice_cells(n) if kind == "lattice" else shapes.hole_grid_cells(n, n, factor=2)
    V, F = shapes.voxel_triangles(grid)
    check_removal(V, F, genusmap.remove_handles(V, F), genus)


@pytest.mark.parametrize("subdivisions", [1, 2])
def test_a_finer_couplingdown(meshes, subdivisions):
    """15k and 59k faces: rims of a few hundred vertices, far longer than wide and bent out of their plane."""
    V, F = read("couplingdown.off", meshes)
    for _ in range(subdivisions):
        V, F = shapes.midpoint_subdivide(V, F)
    check_removal(V, F, genusmap.remove_handles(V, F), 9)


@pytest.mark.parametrize("offset, scale", [(1e6, 1.0), (0.0, 1e-7), (-3e3, 1e5)])
def test_far_and_extreme_scale_copies(offset, scale, meshes):
    V, F = read("eight.off", meshes)
    W = V * scale + offset
    result = genusmap.remove_handles(W, F)
    check_removal(W, F, result, 2)


def test_a_genus_zero_mesh_is_its_own_positive():
    V, F = shapes.icosphere(2)
    result = genusmap.remove_handles(V, F)
    assert result["negatives"] == [] and result["genus"] == 0
    PV, PF = result["positive"]
    origin = result["positive_origin"]
    assert sorted(origin) == list(range(len(V))) and np.allclose(PV, V[origin], rtol=1e-12, atol=1e-15)
    assert {tuple(sorted(f)) for f in origin[PF]} == {tuple(sorted(f)) for f in F}


def test_without_poisson_the_caps_are_fans(meshes):
    V, F = read("bob_small.ply", meshes)
    result = genusmap.remove_handles(V, F, poisson=False)
    check_removal(V, F, result, 1)
    (h,) = result["handles"]
    assert h["cap_vertices"] == 2 and h["rim_dihedral"] == pytest.approx(h["fan_rim_dihedral"])


@pytest.mark.parametrize("centres, half, h, depth", [((-0.7, 0.7), (1.5, 0.9, 0.4), 0.45, 15.0),
                                                     ((-1.35, 0.0, 1.35), (2.2, 0.9, 0.4), 0.2, 20.0)])
def test_long_coarse_tunnels_lose_every_handle(centres, half, h, depth):
    """A coarse holed block made ``depth`` times deeper: tunnels 20-35 times longer than wide, lined with sliver faces,
    where the stitched caps bend into their strips or fill the room the next tunnel's caps need. Fans close such
    handles, each reported and counted in one warning."""
    V, F = limb_shapes.holed_block(centres, half, h)
    V = V * np.array([1.0, 1.0, depth])
    result = genusmap.remove_handles(V, F)
    check_removal(V, F, result, len(centres))
    fans = [h for h in result["handles"] if h["fan_caps"]]
    assert fans and all(h["cap_vertices"] == 2 for h in fans)
    (warning,) = [w for w in result["warnings"] if w["kind"] == "fan_caps"]
    assert warning["count"] == len(fans) and warning["example"] in fans[0]["loop"]


def test_holes_and_non_orientable_surfaces_are_refused(meshes):
    V, F = read("double-torus-3-holes.off", meshes)
    with pytest.raises(ValueError, match=r"component 0 has 3 hole\(s\) .*closed surfaces"):
        genusmap.remove_handles(V, F)
    V, Q = shapes.klein_quads()
    F = shapes.triangulate_quads(Q)[0]
    with pytest.raises(ValueError, match="not orientable"):
        genusmap.remove_handles(V, F)


def test_degenerate_faces_are_flipped_and_self_intersecting_surfaces_refused_by_face(meshes):
    """A face whose corners are collinear (eight's face 10 with a corner moved onto the middle of its opposite side:
    exactly collinear in input units) would stall the Booleans that make S again: the edge opposite the middle corner
    is flipped (a reported repair) and every piece checks; two corners on one point cannot be flipped away and are
    refused by the input face. A surface that intersects itself is refused by two faces that meet."""
    V, F = read("eight.off", meshes)
    W = V.copy()
    a, b, c = F[10]
    W[c] = 0.5 * (W[a] + W[b])
    result = genusmap.remove_handles(W, F)
    check_removal(W, F, result, 2)
    (flipped,) = [r for r in result["repairs"] if r["kind"] == "flipped_degenerate_edge"]
    assert flipped["count"] == 1 and flipped["example"] == 10
    morph = genusmap.morph((W, F), shapes.icosphere(2), frames=3)["metrics"]
    assert [f["genus"] for f in morph["frames"]] == [2, 0, 0] and morph["hausdorff_first"] < 1e-9
    W[c] = W[a]
    with pytest.raises(ValueError, match=r"input face \d+ is degenerate \(two of its corners coincide"):
        genusmap.remove_handles(W, F)
    T, TF = shapes.voxel_triangles(shapes.hole_grid_cells(1, 1))
    V2 = np.vstack([T, T + 0.5])
    F2 = np.vstack([TF, TF + len(T)])
    with pytest.raises(ValueError, match=r"intersects itself \(input face \d+ and input face \d+ meet\)") as refused:
        genusmap.remove_handles(V2, F2)
    named = refused.value.args[0].split("(input face ")[1].split(" meet")[0].split(" and input face ")
    first, second = (int(x) for x in named)
    assert (first < len(TF)) != (second < len(TF)), "the two faces named are not one of each copy"


def test_holes_are_closed_by_cones_when_asked(meshes):
    """A genus-2 mesh with three holes: each hole closed by a cone (reported) that stays on the positive, then every
    handle removed and checked as on a closed mesh, and every vertex on a certified sphere."""
    V, F = read("double-torus-3-holes.off", meshes)
    result = genusmap.remove_handles(V, F, holes="fill")
    check_removal(V, F, result, 2)
    (capped,) = [r for r in result["repairs"] if r["kind"] == "holes_capped"]
    assert capped["count"] == 3
    PV, PF = result["positive"]
    cones = np.flatnonzero(result["positive_origin"] < 0)
    assert len(cones) >= 3  # the three apexes (and any caps' interior vertices)
    spheres = genusmap.genus_n_sphere(V, F)  # holes="fill" by default, as spherical_embedding
    assert spheres["bijective"] and len(spheres["spheres"]) == 3
    assert np.all(spheres["vertex_piece"][np.unique(F)] >= 0)
    with pytest.raises(ValueError, match="3 hole"):
        genusmap.genus_n_sphere(V, F, holes="refuse")
    with pytest.raises(ValueError, match="hole"):
        genusmap.morph((V, F), read("eight.off", meshes), frames=2)


def test_cancel_stops_it(meshes):
    V, F = read("eight.off", meshes)
    with pytest.raises(genusmap.Cancelled):
        genusmap.remove_handles(V, F, progress=lambda fraction, stage: False)


@pytest.mark.parametrize("name", ["eight.off", "3holes.off"])
def test_genus_n_sphere_maps_every_vertex_onto_a_certified_sphere(name, meshes):
    V, F = read(name, meshes)
    result = genusmap.genus_n_sphere(V, F)
    genus = GENUS_N[name]
    assert len(result["spheres"]) == genus + 1 and result["bijective"]
    for sphere in result["spheres"]:
        check_bijective(sphere)
    used = np.unique(F)
    assert np.all(result["vertex_piece"][used] >= 0)
    assert np.max(np.abs(np.linalg.norm(result["positions"][used], axis=1) - 1.0)) < 1e-9
    # each vertex's position is its row on its own piece's sphere
    for vertex in used[:: max(1, len(used) // 50)]:
        index = result["vertex_piece"][vertex]
        origin = ([result["removal"]["positive_origin"]] + result["removal"]["negative_origin"])[index]
        sphere = result["spheres"][index]
        local = int(np.flatnonzero(origin == vertex)[0])
        row = int(np.flatnonzero(sphere["vertex_origin"] == local)[0])
        assert np.array_equal(result["positions"][vertex], sphere["positions"][row])
    assert math.isfinite(max(s["metrics"]["quasi_conformal_mean"] for s in result["spheres"]))


def test_genus_n_sphere_of_a_welded_soup_maps_every_corner_as_the_welded_mesh(meshes):
    """A triangle soup (every corner its own vertex, as Blender's per-corner arrays are) welded by the call: every
    copy of a vertex gets the piece and sphere position of the vertex it was welded into."""
    V, F = read("eight.off", meshes)
    soup = np.ascontiguousarray(V[F].reshape(-1, 3))
    corners = np.arange(len(soup), dtype=np.int32).reshape(-1, 3)
    welded = genusmap.genus_n_sphere(soup, corners, weld=True)
    plain = genusmap.genus_n_sphere(V, F)
    assert welded["bijective"] and np.all(welded["vertex_piece"] >= 0)
    assert np.array_equal(welded["vertex_piece"].reshape(-1, 3), plain["vertex_piece"][F])
    assert np.array_equal(welded["positions"].reshape(-1, 3, 3), plain["positions"][F])


def test_a_crowded_positive_mesh_keeps_its_refinement_as_stored_in_float32(meshes):
    """Fertility's positive mesh needs the progressive start (its limbs crowd a conformal map); the refinement
    moves it towards conformal only as far as every triangle stays positive once rounded to float32, so the result
    is refined (quasi-conformal 5.1 at the start), not thrown away for a triangle folded in storage."""
    V, F = read("fertility.off", meshes)
    PV, PF = genusmap.remove_handles(V, F)["positive"]
    result = genusmap.spherical_embedding(PV, PF)
    component = result["components"][0]
    check_bijective(result)
    assert component["start"] == "progressive" and component["sweeps"] > 0 and component["steps"] > 0
    assert result["metrics"]["quasi_conformal_mean"] < 4.0
    P = result["positions"].astype(np.float32).astype(np.float64)
    dets = np.einsum("ij,ij->i", P[PF[:, 0]], np.cross(P[PF[:, 1]], P[PF[:, 2]]))
    assert np.count_nonzero(dets <= 0.0) == 0


def test_genus_n_sphere_reports_progress_and_cancels_in_the_sphere_stage(meshes):
    V, F = read("eight.off", meshes)
    seen = []
    genusmap.genus_n_sphere(V, F, progress=lambda fraction, stage: seen.append(fraction) or True)
    assert seen and all(a <= b + 1e-12 for a, b in zip(seen, seen[1:])) and seen[-1] == pytest.approx(1.0)
    assert any(f > 0.5 for f in seen) and any(f <= 0.5 for f in seen)  # both stages report
    with pytest.raises(genusmap.Cancelled):
        genusmap.genus_n_sphere(V, F, progress=lambda fraction, stage: fraction <= 0.5)
