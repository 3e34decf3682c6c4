"""Unwrap quality on shapes with long thin parts and handles (generated in tests/limb_shapes.py) and on the shared
meshes: the default options reach a low symmetric Dirichlet energy without a flipped triangle, with automatic seams
and with the seams Cut Handles made; the cone limit changes the result; a chart that misses the target says so."""

import functools
import re

import numpy as np
import pytest

import genusmap
import limb_shapes
import shapes

SD_LIMIT = 5.0  # symmetric Dirichlet: 4 is an isometry, the default target 4.4

GENERATED = {  # name: (generator, genus)
    "pretzel": (limb_shapes.pretzel, 3),
    "tube_with_handles": (limb_shapes.tube_with_handles, 2),
    "animal": (limb_shapes.animal, 2),
    "genus3_part": (limb_shapes.genus3_part, 3),
    # high genus on coarse voxels: the cut chart's conformal map is not bijective, so the map starts on a circle
    "lattice 3": (lambda: shapes.voxel_triangles(shapes.lattice_cells(3)), 81),
    "lattice 2 refined": (lambda: shapes.voxel_triangles(shapes.lattice_cells(2, 2)), 28),
    "14x14 hole grid": (lambda: shapes.voxel_triangles(shapes.hole_grid_cells(14, 14)), 196),
    # every vertex a joint's corner: the refinement creeps (a thousandth of the energy per step) and must not stop
    "lattice 4": (lambda: shapes.voxel_triangles(shapes.lattice_cells(4)), 176),
}

SHARED = ["bob_small.ply", "eight.off", "couplingdown.off", "3holes.off", "fertility.off", "knot2.off",
          "rocker-arm.obj", "spot.obj", "holes.off", "camelhead.off", "double-torus-3-holes.off", "suzanne.obj",
          "elephant-with-holes.off", "messy/polygon_mesh.off"]


@functools.lru_cache(maxsize=None)
def generated(name):
    make, genus = GENERATED[name]
    V, F = make()
    return V, F, genus


@functools.lru_cache(maxsize=None)
def shared(path):
    V, F, tri_polygon = genusmap.read_mesh(str(path), polygons=True)
    return V, F, tri_polygon


def signed_areas(V, F, uv):
    a, b, c = uv[:, 0], uv[:, 1], uv[:, 2]
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def symmetric_dirichlet(V, F, uv, charts):
    """Area-weighted symmetric Dirichlet energy, each chart scaled to its 3D area (DESIGN.md), recomputed here."""
    P = V[F]
    e1, e2 = P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]
    n = np.cross(e1, e2)
    area3 = np.linalg.norm(n, axis=1) / 2
    x = e1 / np.linalg.norm(e1, axis=1)[:, None]
    y = np.cross(n / (2 * area3)[:, None], x)
    X = np.stack([np.stack([(e1 * x).sum(1), (e1 * y).sum(1)], 1), np.stack([(e2 * x).sum(1), (e2 * y).sum(1)], 1)], 2)
    U = np.stack([uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]], 2)
    area2 = np.abs(signed_areas(V, F, uv)) / 2
    scale = np.ones(len(F))
    for c in np.unique(charts):
        mine = charts == c
        scale[mine] = np.sqrt(area3[mine].sum() / area2[mine].sum())
    J = (U * scale[:, None, None]) @ np.linalg.inv(X)
    s = np.linalg.svd(J, compute_uv=False)
    energy = (s ** 2).sum(1) + (s ** -2.0).sum(1)
    return (energy * area3).sum() / area3.sum()


def check_quality(V, F, result, user_seams=None):
    """No flipped or overlapping triangle, every triangle in a chart, the energy within SD_LIMIT (also recomputed
    from the UVs), and the user's seams kept."""
    m = result["metrics"]
    assert m["flipped"] == 0 and m["overlaps"] == 0, m
    assert (signed_areas(V, F, result["uv"]) > 0).all()
    assert (result["chart"] >= 0).all()
    assert m["symmetric_dirichlet"] <= SD_LIMIT, (m, [c["note"] for c in result["charts"]], result["warnings"])
    assert symmetric_dirichlet(V, F, result["uv"], result["chart"]) == pytest.approx(m["symmetric_dirichlet"],
                                                                                      rel=1e-6)
    if user_seams is not None:
        used = {tuple(sorted(e)) for e in result["seams"].tolist()}
        assert {tuple(sorted(e)) for e in np.asarray(user_seams).tolist()} <= used


@pytest.mark.parametrize("name", list(GENERATED))
def test_generated_shapes_reach_the_target_with_automatic_seams(name):
    V, F, genus = generated(name)
    report = genusmap.analyze(V, F)
    assert report["genus"] == genus and report["boundary_loops"] == 0 and not report["repairs"]
    result = genusmap.unwrap(V, F)
    check_quality(V, F, result)


@pytest.mark.parametrize("name", list(GENERATED))
def test_generated_shapes_reach_the_target_after_cut_handles(name):
    """Cut Handles, then Unwrap with those seams: cones are added on top of them where a chart would stretch."""
    V, F, _ = generated(name)
    cut = genusmap.cut_handles(V, F)
    result = genusmap.unwrap(V, F, seams=cut["seams"])
    check_quality(V, F, result, user_seams=cut["seams"])
    assert len(result["added_seams"]) == 0  # the handle cut already made every chart a disk
    used = {tuple(e) for e in result["seams"].tolist()}
    cones = {tuple(e) for e in result["cone_seams"].tolist()}
    assert used == {tuple(sorted(e)) for e in cut["seams"].tolist()} | cones


@pytest.mark.parametrize("name", SHARED)
def test_shared_meshes_reach_the_target(meshes, name):
    V, F, tri_polygon = shared(meshes / name)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    check_quality(V, F, result)
    cut = genusmap.cut_handles(V, F, tri_polygon=tri_polygon)
    result = genusmap.unwrap(V, F, seams=cut["seams"], tri_polygon=tri_polygon)
    check_quality(V, F, result, user_seams=cut["seams"])


@pytest.mark.parametrize("around, height", [(32, 10.0), (32, 60.0), (8, 10.0)])
def test_a_cad_cylinder_reaches_the_target(around, height):
    """Closed by a short slit, a CAD cylinder's one chart is predicted to stretch little and maps far above the
    target; the chart takes cones again under a stricter limit until it reaches it."""
    V, F = shapes.cad_cylinder(around, 1.0, height)
    result = genusmap.unwrap(V, F)
    check_quality(V, F, result)
    assert not above_target(result)
    assert sum(c["cones"] for c in result["charts"]) >= 1 and len(result["cone_seams"]) >= 1
    # without cones the same chart stays far above the target, and says so
    plain = genusmap.unwrap(V, F, max_cones=0)
    assert plain["metrics"]["symmetric_dirichlet"] > 1.8 * SD_LIMIT and above_target(plain)


PUNCHED = {  # name: (shape, holes, rings, unwrap options)
    "animal, 40 holes": ("animal", 40, 1, {}),
    "animal, 40 holes linked by seams": ("animal", 40, 1, dict(fill_holes=False)),
    "animal, 30 ragged holes": ("animal", 30, 2, {}),
    "pretzel, 100 holes linked by seams": ("pretzel", 100, 1, dict(fill_holes=False)),
}


@pytest.mark.parametrize("name", list(PUNCHED))
def test_shapes_with_many_holes_reach_the_target(name):
    """Long limbs with dozens of holes: a conformal map of the cut chart lays parts over each other, and linked
    holes make one long boundary that the refinement presses against itself; both still reach the target, bijective."""
    shape, holes, rings, options = PUNCHED[name]
    V, F = limb_shapes.punched(*generated(shape)[:2], holes, rings)
    report = genusmap.analyze(V, F)
    assert report["boundary_loops"] >= 0.7 * holes  # (holes that touch at a vertex are split there: a repair)
    check_quality(V, F, genusmap.unwrap(V, F, **options))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_handle_seams_cut_no_piece_off_at_kept_holes(seed):
    """Where a handle cut path touches a kept hole's rim twice, the region between path and rim is held to the chart
    only by the hole's virtual cone; the seam runs along the rim there instead, and the map is one UV island."""
    V, F = limb_shapes.punched(*generated("pretzel")[:2], 60, 2, seed)
    result = genusmap.unwrap(V, F)
    check_quality(V, F, result)
    assert genusmap.uv_metrics(V, F, result["uv"], overlaps=False)["charts"] == 1


def test_cones_on_top_of_seams_lower_the_energy_of_a_long_limbed_shape():
    """The legs, head and tail of the animal are tubes the handle seams do not open: without cones a map of them
    compresses their tips; with cones (each joined to the chart's boundary by a seam) they unroll."""
    V, F, _ = generated("animal")
    cut = genusmap.cut_handles(V, F)
    plain = genusmap.unwrap(V, F, seams=cut["seams"], max_cones=0)
    coned = genusmap.unwrap(V, F, seams=cut["seams"])
    assert len(plain["cone_seams"]) == 0  # max_cones=0: the charts are exactly the cut's
    assert {tuple(sorted(e)) for e in plain["seams"].tolist()} == {tuple(sorted(e)) for e in cut["seams"].tolist()}
    assert sum(c["cones"] for c in coned["charts"]) >= 4
    assert coned["metrics"]["symmetric_dirichlet"] < 0.5 * plain["metrics"]["symmetric_dirichlet"]
    assert coned["metrics"]["quasi_conformal_max"] < plain["metrics"]["quasi_conformal_max"]


def test_max_scale_changes_the_result():
    """A looser limit on the predicted length scale places fewer cones (and seams); a tighter one with a larger
    cone budget more (the default already uses the default budget of 12 on the animal)."""
    V, F, _ = generated("animal")
    default = genusmap.unwrap(V, F)
    tight = genusmap.unwrap(V, F, max_scale=1.5, max_cones=40)
    loose = genusmap.unwrap(V, F, max_scale=50.0)
    cones = [sum(c["cones"] for c in r["charts"]) for r in (loose, default, tight)]
    assert cones[0] < cones[1] < cones[2], cones
    assert len(loose["seams"]) < len(default["seams"]) < len(tight["seams"])
    for r in (default, tight):
        assert r["metrics"]["flipped"] == 0


def above_target(result):
    return [w for w in result["warnings"] if w["kind"] == "above_target_energy"]


def test_a_chart_that_misses_the_target_is_named_with_its_energy_and_the_target():
    V, F, _ = generated("animal")
    # no cones and no refinement: the map of the long legs stays far from isometric
    result = genusmap.unwrap(V, F, max_cones=0, iterations=2)
    (warning,) = above_target(result)
    worst = max(result["charts"], key=lambda c: c["symmetric_dirichlet"])
    assert warning["count"] == sum(c["symmetric_dirichlet"] > 4.4 for c in result["charts"]) >= 1
    message = warning["message"]
    assert f"symmetric Dirichlet energy {worst['symmetric_dirichlet']:.3g}" in message
    assert "the target 4.4" in message
    assert f"after {worst['iterations']} refinement iteration(s)" in message
    face = int(re.search(r"input face (\d+)", message).group(1))
    assert warning["example"] == face and result["chart"][face] == worst["index"]
    # a looser target that the same map meets: no warning; the default options meet the default target
    assert not above_target(genusmap.unwrap(V, F, max_cones=0, iterations=2,
                                            target_energy=worst["symmetric_dirichlet"] + 1))
    assert not above_target(genusmap.unwrap(V, F))
    # methods without a refinement have no target
    assert not above_target(genusmap.unwrap(V, F, method="harmonic"))
