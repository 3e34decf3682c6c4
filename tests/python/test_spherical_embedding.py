"""Spherical embeddings of genus-0 meshes: every result checked here from its positions alone (chordal triangles
positive against the outward normal, signed spherical areas summing to 4 pi, unit length), on shared meshes and
generated hard cases, in both modes; refusals name what is wrong."""

import math

import numpy as np
import pytest

import genusmap
import shapes


def chordal_dets(P, F):
    return np.einsum("ij,ij->i", P[F[:, 0]], np.cross(P[F[:, 1]], P[F[:, 2]]))


def spherical_area_sum(P, F):
    a, b, c = P[F[:, 0]], P[F[:, 1]], P[F[:, 2]]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = 1.0 + np.einsum("ij,ij->i", a, b) + np.einsum("ij,ij->i", b, c) + np.einsum("ij,ij->i", c, a)
    return float(np.sum(2.0 * np.arctan2(det, den)))


def component_faces(F):
    """Face index lists per vertex-connected component."""
    parent = np.arange(F.max() + 1)

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b, c in F:
        for u, v in ((a, b), (b, c)):
            ru, rv = find(u), find(v)
            if ru != rv:
                parent[ru] = rv
    roots = np.array([find(f[0]) for f in F])
    return [np.flatnonzero(roots == r) for r in np.unique(roots)]


def check_bijective(result, closed=True):
    P, F = result["positions"], result["faces"]
    assert np.all(np.isfinite(P))
    used = np.unique(F)
    assert np.max(np.abs(np.linalg.norm(P[used], axis=1) - 1.0)) < 1e-9
    assert np.count_nonzero(chordal_dets(P, F) <= 0.0) == 0
    # and as float32 (a Blender shape key, a float32 mesh file)
    assert np.count_nonzero(chordal_dets(P.astype(np.float32).astype(np.float64), F) <= 0.0) == 0
    assert result["metrics"]["flipped"] == 0
    if closed:  # each component covers its sphere exactly once
        for faces in component_faces(F):
            assert spherical_area_sum(P, F[faces]) == pytest.approx(4.0 * math.pi, rel=1e-9)
    assert result["bijective"]
    for key in ("quasi_conformal_mean", "quasi_conformal_max", "symmetric_dirichlet", "l2_stretch", "area_distortion"):
        assert math.isfinite(result["metrics"][key]), key


GENERATED = {
    "icosahedron": lambda: shapes.icosphere(0),
    "icosphere": lambda: shapes.icosphere(3),
    "cube": lambda: shapes.voxel_triangles({(0, 0, 0)}),
    "needles": lambda: shapes.needle_sphere(2, 7),
    "needles 8 levels": lambda: shapes.needle_sphere(2, 8),
    "six long arms": lambda: shapes.voxel_triangles(shapes.star_cells(20)),
    "four legs, tail, neck": lambda: shapes.voxel_triangles(shapes.animal_cells(15)),
    "four 60-cube legs": lambda: shapes.voxel_triangles(shapes.animal_cells(60)),
    "six 40-cube arms": lambda: shapes.voxel_triangles(shapes.star_cells(40)),
    "graded 1e4": lambda: shapes.graded_sphere(3, 1e4),
    "capsule 20:1": lambda: shapes.capsule(20.0),
    "capsule 80:1": lambda: shapes.capsule(80.0, along=320),
    "coarse bar 30:1": lambda: shapes.voxel_triangles({(0, 0, z) for z in range(30)}),
    "coarse L": lambda: shapes.voxel_triangles({(0, 0, z) for z in range(15)} | {(x, 0, 0) for x in range(15)}),
    "far away": lambda: (lambda V, F: (V * 1e-3 + 1e6, F))(*shapes.icosphere(3)),
    "huge": lambda: (lambda V, F: (V * 1e200, F))(*shapes.icosphere(2)),
    "tiny": lambda: (lambda V, F: (V * 1e-200, F))(*shapes.icosphere(2)),
}


@pytest.mark.parametrize("mode", ["conformal", "area_balanced"])
@pytest.mark.parametrize("name", sorted(GENERATED))
def test_generated_genus0_shapes_map_bijectively(name, mode):
    V, F = GENERATED[name]()
    result = genusmap.spherical_embedding(V, F, mode=mode)
    check_bijective(result)
    assert result["input_numbering"]
    assert np.array_equal(result["faces"], F)


@pytest.mark.parametrize("mode", ["conformal", "area_balanced"])
@pytest.mark.parametrize("name", ["spot.obj", "messy/blobby-shuffled.off"])
def test_closed_shared_meshes_map_bijectively(meshes, name, mode):
    V, F = genusmap.read_mesh(meshes / name)
    result = genusmap.spherical_embedding(V, F, mode=mode)
    check_bijective(result)
    assert result["input_numbering"]
    assert result["repairs"] == [] or name.startswith("messy")  # blobby's misoriented faces are turned


@pytest.mark.parametrize("name,holes", [("holes.off", 7), ("camelhead.off", 1), ("suzanne.obj", 4)])
def test_holes_are_capped_for_the_map_and_reported(meshes, name, holes):
    V, F = genusmap.read_mesh(meshes / name)
    result = genusmap.spherical_embedding(V, F)
    check_bijective(result, closed=False)  # the caps' cone vertices are not in the result
    capped = [r for r in result["repairs"] if r["kind"] == "holes_capped"]
    assert len(capped) == 1 and capped[0]["count"] == holes
    assert sum(c["capped_holes"] for c in result["components"]) == holes
    with pytest.raises(ValueError, match="hole"):
        genusmap.spherical_embedding(V, F, holes="refuse")


def test_float32_positions_of_spot_keep_every_triangle_positive(meshes):
    """What a Blender shape key stores."""
    V, F = genusmap.read_mesh(meshes / "spot.obj")
    P = genusmap.spherical_embedding(V, F)["positions"].astype(np.float32).astype(np.float64)
    assert np.count_nonzero(chordal_dets(P, F) <= 0.0) == 0


def test_the_conformal_map_is_centred_and_near_conformal_on_spot(meshes):
    V, F = genusmap.read_mesh(meshes / "spot.obj")
    result = genusmap.spherical_embedding(V, F)
    areas = np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1) / 2.0
    weight = np.zeros(len(V))
    for k in range(3):
        np.add.at(weight, F[:, k], areas / 3.0)
    centre = weight @ result["positions"] / weight.sum()
    assert np.linalg.norm(centre) < 1e-9
    assert result["metrics"]["quasi_conformal_mean"] < 1.2


@pytest.mark.xfail(strict=True, reason="spot's conformal sphere map reaches a quasi-conformal mean of 1.14, not 1.05: "
                   "the whole-surface descent, 1000 vertex sweeps (1.126) and conformalized mean curvature flow "
                   "(1.13) all end there; a triangle's distortion follows how much the conformal scale changes "
                   "across it (1.02 where under 5%, 1.33 where over 40%, spot's coarse legs, ears and head), which "
                   "a piecewise-linear map cannot follow; midpoint-subdivided spot reaches 1.05")
def test_the_conformal_map_of_spot_reaches_quasi_conformal_1_05(meshes):
    V, F = genusmap.read_mesh(meshes / "spot.obj")
    assert genusmap.spherical_embedding(V, F)["metrics"]["quasi_conformal_mean"] <= 1.05


@pytest.mark.parametrize("stretch,bound", [(2.0, 1.05), (3.0, 1.1)])
@pytest.mark.parametrize("place", ["unit", "far and tiny"])
def test_an_ellipsoid_maps_nearly_conformally(stretch, bound, place):
    """A stretched icosphere punctured anywhere gives a start sheared as a whole (quasi-conformal 1.26 at 2:1 and
    1.37 after vertex sweeps at 3:1); the whole-surface descent removes the shear."""
    V, F = shapes.icosphere(4)
    V = V * np.array([stretch, 1.0, 1.0])
    if place != "unit":
        V = V * 1e-4 + np.array([1e5, -2e5, 3e5])
    result = genusmap.spherical_embedding(V, F)
    check_bijective(result)
    assert result["components"][0]["steps"] > 0
    assert result["metrics"]["quasi_conformal_mean"] <= bound


def test_a_sphere_with_a_1e4_range_of_triangle_areas_keeps_its_shape():
    """The graded sphere lies on the unit sphere, so the identity is a perfect map of it; the result stays near."""
    V, F = shapes.graded_sphere(3, 1e4)
    areas = np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    assert areas.max() / areas.min() > 5e3
    metrics = genusmap.spherical_embedding(V, F)["metrics"]
    assert metrics["quasi_conformal_mean"] < 1.1
    assert metrics["area_distortion"] < 1.25


def test_a_bijective_map_far_from_conformal_is_reported():
    """Needle triangles (a centroid split ten times over) cannot stay as thin on the sphere: the certified conformal
    map is reported with its distortion; a well-shaped sphere and the area-balanced mode, which trades angle for area
    on purpose, are not."""
    V, F = shapes.needle_sphere(2, 10)
    result = genusmap.spherical_embedding(V, F)
    check_bijective(result)
    (warning,) = [w for w in result["warnings"] if w["kind"] == "sphere_far_from_conformal"]
    qc = result["components"][0]["metrics"]["quasi_conformal_mean"]
    assert qc > 10 and f"quasi-conformal mean {qc:.3g}" in warning["message"]
    area = genusmap.spherical_embedding(V, F, mode="area_balanced")
    assert not [w for w in area["warnings"] if w["kind"] == "sphere_far_from_conformal"]
    V, F = shapes.icosphere(3)
    assert not genusmap.spherical_embedding(V * np.array([2.0, 1.0, 1.0]), F)["warnings"]


@pytest.mark.parametrize("name", ["spot", "capsule"])
def test_area_balanced_mode_evens_out_the_area(meshes, name):
    V, F = genusmap.read_mesh(meshes / "spot.obj") if name == "spot" else shapes.capsule(20.0)
    conformal = genusmap.spherical_embedding(V, F)["metrics"]
    balanced = genusmap.spherical_embedding(V, F, mode="area_balanced")["metrics"]
    assert balanced["area_distortion"] < 0.5 * conformal["area_distortion"]
    assert balanced["symmetric_dirichlet"] < conformal["symmetric_dirichlet"]


@pytest.mark.parametrize("length", [40.0, 80.0, 150.0])
def test_a_long_tube_is_spread_by_area_or_as_conformal_as_storage_allows(length):
    """A conformal map shrinks a tube's ends like exp(-pi L / C): both modes start from the cylinder start, which
    spreads it by area; area-balanced keeps it spread, conformal shrinks the ends as far as float32 storage keeps every
    triangle positive, and is the more conformal of the two."""
    V, F = shapes.capsule(length, along=int(4 * length))
    metrics = {}
    for mode in ("conformal", "area_balanced"):
        result = genusmap.spherical_embedding(V, F, mode=mode)
        check_bijective(result)
        assert result["components"][0]["start"] == "cylinder"
        P = result["positions"].astype(np.float32).astype(np.float64)
        assert np.count_nonzero(chordal_dets(P, F) <= 0.0) == 0
        metrics[mode] = result["metrics"]
    assert metrics["area_balanced"]["area_distortion"] < 3.5
    assert metrics["conformal"]["quasi_conformal_mean"] < 0.75 * metrics["area_balanced"]["quasi_conformal_mean"]


def test_several_components_each_get_their_own_sphere():
    V1, F1 = shapes.icosphere(2)
    V2, F2 = shapes.capsule(10.0)
    V = np.vstack([V1, V2 + 10.0])
    F = np.vstack([F1, F2 + len(V1)])
    result = genusmap.spherical_embedding(V, F)
    check_bijective(result)
    assert len(result["components"]) == 2
    assert all(c["bijective"] for c in result["components"])


def test_the_refinement_lowers_the_energy_it_minimises(meshes):
    V, F = genusmap.read_mesh(meshes / "spot.obj")
    for mode in ("conformal", "area_balanced"):
        component = genusmap.spherical_embedding(V, F, mode=mode)["components"][0]
        assert component["sweeps"] > 0
        assert component["energy"] < component["initial_energy"]
    start = genusmap.spherical_embedding(V, F, iterations=0)
    assert start["components"][0]["sweeps"] == 0
    check_bijective(start)


@pytest.mark.parametrize("name,match", [("bob_small.ply", "genus 1"), ("eight.off", "genus 2"),
                                        ("moebius.obj", "not orientable")])
def test_surfaces_a_sphere_cannot_map_are_refused_with_the_reason(meshes, name, match):
    V, F = genusmap.read_mesh(meshes / name)
    with pytest.raises(ValueError, match=match):
        genusmap.spherical_embedding(V, F)


@pytest.mark.parametrize("options,match", [({"mode": "angle"}, "mode"), ({"holes": "keep"}, "holes"),
                                           ({"iterations": -1}, "iterations"), ({"tolerance": float("nan")},
                                                                                  "tolerance")])
def test_bad_options_are_refused(options, match):
    V, F = shapes.icosphere(1)
    with pytest.raises(ValueError, match=match):
        genusmap.spherical_embedding(V, F, **options)


def test_bad_arrays_are_refused():
    V, F = shapes.icosphere(1)
    with pytest.raises(ValueError):
        genusmap.spherical_embedding(V, F + len(V))
    bad = V.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError):
        genusmap.spherical_embedding(bad, F)
    with pytest.raises(ValueError):
        genusmap.spherical_embedding(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32))


def test_cancelling_raises_and_returns_nothing():
    V, F = shapes.icosphere(3)
    with pytest.raises(genusmap.Cancelled):
        genusmap.spherical_embedding(V, F, progress=lambda fraction, stage: False)
    stages = []
    genusmap.spherical_embedding(V, F, progress=lambda fraction, stage: stages.append(stage) or True)
    assert stages and stages[-1] == "done"


def test_the_input_arrays_are_not_changed():
    V, F = shapes.capsule(10.0)
    V0, F0 = V.copy(), F.copy()
    genusmap.spherical_embedding(V, F, mode="area_balanced")
    assert np.array_equal(V, V0) and np.array_equal(F, F0)


def test_shape_key_positions_put_each_component_on_its_own_sphere_in_place():
    from genusmap.core import sphere_keys

    V1, F1 = shapes.icosphere(2)
    V2, F2 = shapes.capsule(6.0)
    loose = np.array([[50.0, 50.0, 50.0]])  # a vertex no face uses keeps its position
    V = np.vstack([V1 * 2.0 + 5.0, V2, loose])
    F = np.vstack([F1, F2 + len(V1)])
    result = genusmap.spherical_embedding(V, F)
    assert not result["input_numbering"]  # the loose vertex is not in the repaired mesh
    positions, flips = sphere_keys.sphere_key_positions(V, result)
    assert positions.dtype == np.float32 and positions.shape == V.shape and flips == 0
    assert np.array_equal(positions[-1], loose[0].astype(np.float32))
    for rows in (np.arange(len(V1)), np.arange(len(V1), len(V1) + len(V2))):
        centre = V[rows].mean(axis=0)
        radius = np.sqrt(np.mean(np.sum((V[rows] - centre) ** 2, axis=1)))
        distance = np.linalg.norm(positions[rows] - centre, axis=1)
        assert np.max(np.abs(distance / radius - 1.0)) < 1e-5


def test_shape_key_positions_refuse_a_vertex_the_repair_split():
    from genusmap.core import sphere_keys

    V1, F1 = shapes.icosphere(1)
    V2 = V1 + np.array([2.0, 0.0, 0.0])
    # two spheres sharing one vertex: a non-manifold vertex the repair splits into two sphere points
    shared = int(np.argmax(V1[:, 0]))
    V = np.vstack([V1, V2])
    F2 = F1 + len(V1)
    F2[F2 == len(V1) + int(np.argmin(V1[:, 0]))] = shared
    result = genusmap.spherical_embedding(V, np.vstack([F1, F2]))
    with pytest.raises(ValueError, match="split"):
        sphere_keys.sphere_key_positions(V, result, "pair")
