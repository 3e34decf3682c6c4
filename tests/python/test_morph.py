"""genus-n -> genus-m morphs: the first frame is the source and the last the target (genus and sampled Hausdorff
distance), every frame between is one closed manifold shell whose genus changes only where a part vanishes or
appears, and the pieces' shape keys are one mesh each."""

import numpy as np
import pytest

import genusmap
import shapes
from morph_landmarks import spread_landmarks
from genusmap.core import morph as morphs
from genusmap.core.native import module as native_module

FRAMES = 9  # u = 0, 1/8, ...: two frames inside each closing or opening phase


def read(meshes, name):
    return genusmap.read_mesh(str(meshes / name))


def expected_genus(result, u):
    a, b = result["phases"]
    m = result["metrics"]
    if u < a:
        return m["source_genus"]
    if u > b:
        return m["target_genus"]
    return len(result["pairs"])  # paired handles stay open while the positive morphs


def check_morph(result):
    m = result["metrics"]
    frames = m["frames"]
    assert len(frames) == len(result["times"]) >= 5
    assert frames[0]["genus"] == m["source_genus"]
    assert frames[-1]["genus"] == m["target_genus"]
    for u, f in zip(result["times"], frames):
        assert f["closed"] and f["manifold"] and f["orientable"], (u, f)
        assert f["shells"] == 1, (u, f)
        assert f["genus"] == expected_genus(result, u), (u, f, result["phases"])
    assert m["hausdorff_first"] <= 0.002
    assert m["hausdorff_last"] <= 0.005
    assert m["correspondence"]["bijective"]
    for piece in result["pieces"]:
        assert piece["basis"].shape == piece["key"].shape
        assert piece["faces"].max() < len(piece["basis"])
        assert np.isfinite(piece["key"]).all()


PAIRS = [("eight.off", "bob_small.ply", 2, 1), ("spot.obj", "bob_small.ply", 0, 1),
         ("bob_small.ply", "spot.obj", 1, 0), ("rocker-arm.obj", "bob_small.ply", 1, 1),
         ("fertility.off", "rocker-arm.obj", 4, 1)]


@pytest.fixture(scope="module")
def results(meshes):
    return {}


def morph_of(results, meshes, source, target):
    if (source, target) not in results:
        results[source, target] = genusmap.morph(read(meshes, source), read(meshes, target), frames=FRAMES)
    return results[source, target]


@pytest.mark.parametrize("source,target,gs,gt", PAIRS)
def test_a_morph_starts_as_the_source_and_ends_as_the_target(results, meshes, source, target, gs, gt):
    result = morph_of(results, meshes, source, target)
    assert (result["metrics"]["source_genus"], result["metrics"]["target_genus"]) == (gs, gt)
    check_morph(result)
    sides = [(p["role"] == "positive", p["side"]) for p in result["pieces"]]
    assert sides == ([(True, "both"), (True, "source"), (True, "target")] + [(False, "source")] * gs +
                     [(False, "target")] * gt)
    # the end frames are the inputs' own decompositions: no crossing chords of the common mesh
    for V, F in (result["frames"][0], result["frames"][-1]):
        assert not native_module().self_intersects(np.ascontiguousarray(V), np.ascontiguousarray(F, dtype=np.int32))
    names = {p["name"] for p in result["pieces"]}
    assert all(p["positive"] in names for p in result["pieces"] if p["role"] != "positive")
    # exactly one positive at any time
    pieces = [morphs.piece_from_dict(p) for p in result["pieces"]]
    for u in np.linspace(0.0, 1.0, 41):
        assert sum(p.is_present(u) for p in pieces if p.role == "positive") == 1, u


@pytest.mark.parametrize("source,target,gs,gt", PAIRS)
def test_the_positive_traces_the_source_positive_exactly_and_the_target_within_the_resolution(
        results, meshes, source, target, gs, gt):
    result = morph_of(results, meshes, source, target)
    positive = result["pieces"][0]
    (VA, FA), (VB, FB) = result["positives"]
    gap = 0.005
    if result["pairs"]:  # the morphing mesh has the paired handles: it is the frame at either end of its morph
        a, b = result["phases"]
        (VA, FA), (VB, FB) = morphs.frame_at(result, a), morphs.frame_at(result, b)
        gap = result["metrics"]["pairing"]["target_gap"] + 0.001  # sampled at half this test's density
        assert gap < 0.01  # near the paired rims, where the target positions were moved onto the target's rims
    assert morphs.relative_hausdorff(positive["basis"], positive["faces"], VA, FA) < 1e-9
    assert morphs.relative_hausdorff(positive["key"], positive["faces"], VB, FB) < gap


def test_frame_at_gives_the_frames_it_returned(results, meshes):
    result = morph_of(results, meshes, "eight.off", "bob_small.ply")
    for k in (0, 3, len(result["times"]) - 1):
        V, F = morphs.frame_at(result, result["times"][k])
        V0, F0 = result["frames"][k]
        assert len(F) == len(F0)
        assert np.allclose(np.sort(V, axis=0), np.sort(V0, axis=0))


def test_a_part_takes_part_only_until_it_has_closed(results, meshes):
    result = morph_of(results, meshes, "eight.off", "bob_small.ply")
    a, b = result["phases"]
    pieces = [morphs.piece_from_dict(p) for p in result["pieces"]]
    for p in pieces:
        if p.role == "positive":
            continue
        if p.held:  # a paired handle's part: open at its side's end, its handle in the morphing mesh between
            assert p.key_name == "" and np.array_equal(p.key, p.basis)
            assert p.is_present(0.0) and p.is_present(a) and not p.is_present(0.5) if p.side == "source" else \
                p.is_present(1.0) and p.is_present(b) and not p.is_present(0.5 * (a + b))
            continue
        if p.side == "source":
            assert p.is_present(0.0) and not p.is_present(a) and not p.is_present(0.5)
            assert p.value(0.0) == 0.0 and p.value(a) == 1.0
        else:
            assert not p.is_present(b) and p.is_present(1.0)
            assert p.value(b) == 1.0 and p.value(1.0) == 0.0
        # a part that narrows has a closed key that differs from its open shape, and only off its rims
        moved = np.linalg.norm(p.key - p.basis, axis=1) > 0.0
        assert moved.any() == (p.waist < 1.0)
        assert not moved.all()


def test_easing_moves_slowly_at_the_ends_of_a_phase(results, meshes):
    result = morph_of(results, meshes, "eight.off", "bob_small.ply")
    p = morphs.piece_from_dict(result["pieces"][0])
    a, b = result["phases"]
    early = a + 0.1 * (b - a)
    assert p.value(early, "ease") < p.value(early, "linear")
    assert p.value(0.5 * (a + b), "ease") == pytest.approx(0.5)


def generated_block(columns, rows, offset=0.0, scale=1.0):
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(columns, rows))
    return V * scale + offset, F


@pytest.mark.parametrize("offset,scale", [(0.0, 1.0), (1e4, 1.0), (0.0, 1e-3), (-5e3, 1e3)])
def test_generated_shapes_far_from_the_origin_and_at_extreme_scales(offset, scale):
    # a coarse genus-3 block (a few hundred faces) into a coarse sphere, both moved and scaled alike
    source = generated_block(3, 1, offset, scale)
    V, F = shapes.icosphere(2)
    target = (V * 2.0 * scale + offset + np.array([3.0, 1.0, 0.5]) * scale, F)
    result = genusmap.morph(source, target, frames=7)
    assert result["metrics"]["source_genus"] == 3 and result["metrics"]["target_genus"] == 0
    check_morph(result)


def test_a_genus_0_morph_has_no_parts_and_no_booleans(meshes):
    V, F = shapes.icosphere(3)
    result = genusmap.morph(read(meshes, "spot.obj"), (V * 0.5, F), frames=5)
    assert result["phases"] == (0.0, 1.0)
    assert [p["role"] for p in result["pieces"]] == ["positive"] * 3 and result["pieces"][0]["key_name"] == "Target"
    assert result["metrics"]["hausdorff_last"] < 1e-9  # the target itself
    check_morph(result)


def test_repaired_faces_and_a_single_frame_give_their_distances(meshes):
    """A duplicated face and a face with a repeated corner are repairs (the decomposition drops them): the morph
    measures its first frame against the input as given, triangles and all. One frame is the source only, so no
    distance to the target is given for it."""
    V, F = read(meshes, "eight.off")
    target = shapes.icosphere(2)
    plain = genusmap.morph((V, F), target, frames=3)["metrics"]
    for extra in (F[:1], np.array([[0, 0, 1]], dtype=F.dtype), F[:1, ::-1]):
        metrics = genusmap.morph((V, np.vstack([F, extra])), target, frames=3)["metrics"]
        assert [f["genus"] for f in metrics["frames"]] == [2, 0, 0]
        assert metrics["hausdorff_first"] < 1e-9 and metrics["hausdorff_first"] == pytest.approx(
            plain["hausdorff_first"], abs=1e-12)
    one = genusmap.morph((V, F), target, frames=1)
    assert one["times"] == [0.0] and one["metrics"]["hausdorff_last"] is None
    assert one["metrics"]["hausdorff_first"] < 1e-9


def test_bad_input_is_refused_with_the_reason(meshes):
    eight = read(meshes, "eight.off")
    with pytest.raises(ValueError, match="frames"):
        genusmap.morph(eight, eight, frames=-1)
    with pytest.raises(ValueError, match="easing"):
        genusmap.morph(eight, eight, easing="bounce")
    with pytest.raises(ValueError, match="resolution"):
        genusmap.morph(eight, eight, resolution=0.0)
    V, F = shapes.icosphere(1)
    two = (np.concatenate([V, V + 3.0]), np.concatenate([F, F + len(V)]))
    with pytest.raises(ValueError, match="shells"):
        genusmap.morph(two, eight)
    opened = (V, F[1:])
    with pytest.raises((ValueError, RuntimeError), match="hole|boundar|closed"):
        genusmap.morph(eight, opened)


def test_progress_can_cancel(meshes):
    calls = []

    def stop(fraction, stage):
        calls.append(fraction)
        return len(calls) < 3

    with pytest.raises(genusmap.Cancelled):
        genusmap.morph(read(meshes, "eight.off"), read(meshes, "bob_small.ply"), frames=3, progress=stop)
    assert calls == sorted(calls)


def test_the_sphere_path_passes_through_a_round_ball(meshes):
    result = genusmap.morph(read(meshes, "eight.off"), read(meshes, "bob_small.ply"), frames=5, path="sphere")
    check_morph(result)
    a, b = result["phases"]
    positive = morphs.piece_from_dict(result["pieces"][0])
    ball = positive.positions(0.5 * (a + b))
    # the sphere through the points by least squares: |x|^2 = 2 c.x + k
    solution = np.linalg.lstsq(np.c_[2.0 * ball, np.ones(len(ball))], (ball ** 2).sum(axis=1), rcond=None)[0]
    radii = np.linalg.norm(ball - solution[:3], axis=1)
    assert np.ptp(radii) < 1e-9 * radii.mean()
    # the ends are the shapes themselves, and the path leaves and joins them continuously
    assert np.allclose(positive.positions(a), positive.basis) and np.allclose(positive.positions(b), positive.key)
    for u in np.linspace(a, b, 33)[1:]:
        step = np.abs(positive.positions(u) - positive.positions(u - (b - a) / 32)).max()
        assert step < 0.2 * np.ptp(positive.key, axis=0).max()
    with pytest.raises(ValueError, match="path"):
        genusmap.morph(read(meshes, "eight.off"), read(meshes, "eight.off"), path="spiral")


def volume(V, F):
    X = V[F]
    return float(np.einsum("ij,ij->i", X[:, 0], np.cross(X[:, 1], X[:, 2])).sum() / 6.0)


def test_a_closing_hole_narrows_before_it_vanishes(meshes):
    # 3holes' three difference parts are drawn in: the solid gains volume as its holes narrow, keeping its genus
    result = genusmap.morph(read(meshes, "3holes.off"), read(meshes, "spot.obj"), frames=0)
    a, _ = result["phases"]
    parts = [p for p in result["pieces"] if p["role"] == "difference"]
    assert len(parts) == 3 and all(p["waist"] < 1.0 for p in parts)
    volumes, genera = [], []
    for u in np.linspace(0.0, a, 5)[:-1]:
        V, F = morphs.frame_at(result, u)
        volumes.append(volume(V, F))
        genera.append(morphs.frame_topology(V, F)["genus"])
    assert genera == [3, 3, 3, 3]
    assert all(later > earlier for earlier, later in zip(volumes, volumes[1:]))
    V, F = morphs.frame_at(result, a)  # closed: the parts are gone, the positive is whole
    assert morphs.frame_topology(V, F)["genus"] == 0 and volume(V, F) > volumes[-1]


def test_a_hole_whose_wall_cannot_be_drawn_in_is_squeezed_shut(results, meshes):
    # rocker-arm's caps bulge towards each other, so its strip cannot be drawn in: the whole part is squeezed by one
    # affine map instead (towards its axis, out along it), and the hole still narrows with the genus kept
    result = genusmap.morph(read(meshes, "rocker-arm.obj"), read(meshes, "bob_small.ply"), frames=2, pairs="none")
    assert result["pairs"] == [] and result["metrics"]["pairing"]["mode"] == "none"
    part = next(p for p in result["pieces"] if p["role"] == "difference" and p["side"] == "source")
    assert part["waist"] < 1.0 and part["caps_pushed"]
    assert not native_module().self_intersects(np.ascontiguousarray(part["key"]), part["faces"])
    a, _ = result["phases"]
    volumes = []
    for u in np.linspace(0.0, a, 6)[:-1]:
        V, F = morphs.frame_at(result, u)
        topology = morphs.frame_topology(V, F)
        assert topology["genus"] == 1 and topology["shells"] == 1 and topology["manifold"], u
        volumes.append(volume(V, F))
    assert all(later > earlier for earlier, later in zip(volumes, volumes[1:]))


@pytest.mark.parametrize("source,target,k", [("eight.off", "bob_small.ply", 8), ("spot.obj", "bob_small.ply", 12),
                                             ("bob_small.ply", "spot.obj", 6)])
def test_landmarks_are_met_at_the_last_frame(results, meshes, source, target, k):
    S, T = read(meshes, source), read(meshes, target)
    pairs = spread_landmarks(morph_of(results, meshes, source, target), S, T, k, shift=0.05)
    result = genusmap.morph(S, T, frames=5, landmarks=pairs)
    check_morph(result)
    m = result["metrics"]["landmarks"]
    assert m["count"] == k and m["max_error"] <= 1e-6
    diag = np.linalg.norm(np.ptp(T[0], axis=0))
    positive = result["pieces"][0]
    a, b = result["phases"]
    for (s, t), row in zip(pairs, m["vertices"]):
        assert np.array_equal(positive["basis"][row], S[0][s])
        assert np.linalg.norm(positive["key"][row] - T[0][t]) <= 1e-6 * diag
        # half-way through the positive's morph the landmark is half-way along its straight path
        middle = morphs.piece_from_dict(positive).positions(0.5 * (a + b))[row]
        assert np.allclose(middle, 0.5 * (S[0][s] + T[0][t]), atol=1e-9 * diag)
    # the last frame has each target landmark vertex as a vertex
    V, _ = result["frames"][-1]
    for _, t in pairs:
        assert np.linalg.norm(V - T[0][t], axis=1).min() <= 1e-6 * diag


def test_landmarks_far_out_of_order_are_still_met(meshes):
    # the extreme points along +x, -x, +y, +z of spot and of bob_small: the best turn leaves some 130 degrees to flow
    S, T = read(meshes, "spot.obj"), read(meshes, "bob_small.ply")

    def extremes(V):
        d = V - V.mean(axis=0)
        return [int(np.argmax(d[:, 0])), int(np.argmin(d[:, 0])), int(np.argmax(d[:, 1])), int(np.argmax(d[:, 2]))]

    result = genusmap.morph(S, T, frames=5, landmarks=np.array(list(zip(extremes(S[0]), extremes(T[0])))))
    check_morph(result)
    assert result["metrics"]["landmarks"]["max_error"] <= 1e-6
    assert result["metrics"]["landmarks"]["largest_move"] > 1.5


def test_landmarks_on_a_generated_block_far_from_the_origin():
    source = generated_block(3, 1, 1e4, 1.0)
    V, F = shapes.icosphere(2)
    target = (V * 2.0 + 1e4 + np.array([3.0, 1.0, 0.5]), F)
    plain = genusmap.morph(source, target, frames=0)
    pairs = spread_landmarks(plain, source, target, 5, shift=0.1, seed=2)
    result = genusmap.morph(source, target, frames=7, landmarks=pairs)
    check_morph(result)
    assert result["metrics"]["landmarks"]["max_error"] <= 1e-6


def test_landmark_pairs_are_checked_per_side():
    assert morphs.landmark_pairs(np.array([[0, 9], [4, 0]]), 5, 10).tolist() == [[0, 9], [4, 0]]
    with pytest.raises(ValueError, match=r"landmark 1: source vertex 5 is out of range \(the source has 5"):
        morphs.landmark_pairs(np.array([[0, 9], [5, 0]]), 5, 10)
    with pytest.raises(ValueError, match="landmark 0: target vertex 10 is out of range"):
        morphs.landmark_pairs([[0, 10]], 5, 10)
    with pytest.raises(ValueError, match="target vertex 3 is used by more than one landmark"):
        morphs.landmark_pairs([[0, 3], [1, 3]], 5, 10)
    assert morphs.landmark_pairs([], 5, 10).shape == (0, 2)


def test_bad_landmarks_are_refused_with_the_reason(results, meshes):
    eight, bob = read(meshes, "eight.off"), read(meshes, "bob_small.ply")
    with pytest.raises(ValueError, match="out of range"):
        genusmap.morph(eight, bob, frames=0, landmarks=[[0, len(bob[0])]])
    with pytest.raises(ValueError, match="more than one landmark"):
        genusmap.morph(eight, bob, frames=0, landmarks=[[0, 1], [0, 2]])
    with pytest.raises(ValueError, match=r"landmarks must have shape \(m,2\), got \(3,\)"):
        genusmap.morph(eight, bob, frames=0, landmarks=[0, 1, 2])
    origin = genusmap.genus_n_sphere(*eight)["removal"]["positive_origin"]
    off_positive = sorted(set(range(len(eight[0]))) - set(origin[origin >= 0].tolist()))
    assert off_positive  # eight's tunnels have walls
    with pytest.raises(ValueError, match="wall of a handle"):
        genusmap.morph(eight, bob, frames=0, landmarks=[[off_positive[0], 0]])


@pytest.mark.parametrize("source,target", [("rocker-arm.obj", "bob_small.ply"), ("bob_small.ply", "spot.obj")])
def test_the_common_mesh_has_no_slivers(results, meshes, source, target):
    # a sliver (height a tiny fraction of its longest edge) folds as soon as the morph moves its corners apart; in
    # the source shape, which the common mesh subdivides, none is made (the target shape also carries the
    # anisotropy of the target's sphere map)
    positive = morph_of(results, meshes, source, target)["pieces"][0]
    X = positive["basis"]
    e = X[positive["faces"][:, [1, 2, 0]]] - X[positive["faces"]]
    longest = np.linalg.norm(e, axis=2).max(axis=1)
    height = np.linalg.norm(np.cross(e[:, 0], -e[:, 2]), axis=1) / longest
    assert (height / longest).min() > 1e-8
