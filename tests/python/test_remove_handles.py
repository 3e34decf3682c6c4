"""Handle removal (Lee et al.) and genus-n spherical parameterization: every result checked here from its meshes
alone (closed, genus 0, outward, free of self-intersections), the reconstruction's genus and distance, that every
input vertex keeps its place on one piece, and the n + 1 spheres' certificates."""

import math

import numpy as np
import pytest

import genusmap
import shapes
from genusmap.core.native import module
from test_spherical_embedding import check_bijective

GENUS_N = {"eight.off": 2, "bob_small.ply": 1, "3holes.off": 3, "rocker-arm.obj": 1}
# Shared meshes whose handles are not all removed yet: a strip that is not an annulus or a part that intersects
# itself where handles crowd (issue 14 stays open on them).
NOT_YET = {"fertility.off": 4, "couplingdown.off": 9}


def read(name, meshes):
    path = meshes / name
    if not path.exists():
        pytest.skip(f"{path} is missing")
    return genusmap.read_mesh(str(path))


def closed_genus_zero(V, F):
    """Every undirected edge in exactly two faces, run once each way; one component; Euler characteristic 2."""
    directed = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    assert len(np.unique(directed, axis=0)) == len(directed), "an edge is run twice the same way"
    undirected = np.unique(np.sort(directed, axis=1), axis=0)
    assert 2 * len(undirected) == len(directed), "an edge is not shared by exactly two faces"
    used = np.unique(F)
    assert len(used) - len(undirected) + len(F) == 2
    parent = np.arange(V.shape[0])

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in undirected:
        parent[find(a)] = find(b)
    assert len({find(v) for v in used}) == 1


def signed_volume(V, F):
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6.0)


def check_removal(V, F, result, genus):
    assert result["genus"] == genus
    assert len(result["negatives"]) == len(result["kinds"]) == len(result["handles"]) == genus
    pieces = [result["positive"]] + list(result["negatives"])
    origins = [result["positive_origin"]] + list(result["negative_origin"])
    for (PV, PF), origin in zip(pieces, origins):
        assert np.all(np.isfinite(PV))
        closed_genus_zero(PV, PF)
        assert signed_volume(PV, PF) > 0.0, "a piece faces inward"
        assert not module().self_intersects(PV, PF)
        kept = origin >= 0
        assert np.allclose(PV[kept], V[origin[kept]], rtol=1e-12, atol=0.0), "an input vertex moved"
    used = np.unique(F)
    covered = np.unique(np.concatenate([o[o >= 0] for o in origins]))
    assert np.array_equal(covered, used), "some input vertex is on no piece"
    assert set(result["kinds"]) <= {"difference", "union"}
    rec = result["reconstruction"]
    assert rec["computed"] and rec["ok"], rec["error"]
    assert rec["genus"] == genus
    diagonal = np.linalg.norm(V[used].max(axis=0) - V[used].min(axis=0))
    assert 0.0 <= rec["hausdorff"] <= 0.005 * diagonal


@pytest.mark.parametrize("name", sorted(GENUS_N))
def test_every_handle_of_a_shared_mesh_comes_off(name, meshes):
    V, F = read(name, meshes)
    result = genusmap.remove_handles(V, F)
    check_removal(V, F, result, GENUS_N[name])
    # Poisson caps meet the surface with a smaller crease than flat fans on the same rims
    poisson = np.mean([h["rim_dihedral"] for h in result["handles"]])
    fan = np.mean([h["fan_rim_dihedral"] for h in result["handles"]])
    assert poisson < fan, (poisson, fan)


@pytest.mark.parametrize("name", sorted(NOT_YET))
@pytest.mark.xfail(strict=True, raises=RuntimeError, reason="crowded handles: some strip or cap fails its checks")
def test_meshes_whose_handles_crowd(name, meshes):
    V, F = read(name, meshes)
    check_removal(V, F, genusmap.remove_handles(V, F), NOT_YET[name])


@pytest.mark.parametrize("columns, rows, factor", [(1, 1, 1), (2, 1, 1), (3, 3, 2)])
def test_hole_grids(columns, rows, factor):
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(columns, rows, factor=factor))
    check_removal(V, F, genusmap.remove_handles(V, F), columns * rows)


@pytest.mark.xfail(strict=True, raises=RuntimeError, reason="coarse voxel lattices: strips of neighbouring handles "
                   "are not annuli once the earlier ones are capped")
def test_a_coarse_lattice():
    V, F = shapes.voxel_triangles(shapes.lattice_cells(2))
    check_removal(V, F, genusmap.remove_handles(V, F), 28)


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


def test_holes_and_non_orientable_surfaces_are_refused(meshes):
    V, F = read("double-torus-3-holes.off", meshes)
    with pytest.raises(ValueError, match=r"component 0 has 3 hole\(s\) .*closed surfaces"):
        genusmap.remove_handles(V, F)
    V, Q = shapes.klein_quads()
    F = shapes.triangulate_quads(Q)[0]
    with pytest.raises(ValueError, match="not orientable"):
        genusmap.remove_handles(V, F)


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
