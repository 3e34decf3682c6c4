"""Paired handles in a morph: a source handle paired with a target handle stays open through the whole morph (its
wall sewn into the morphing mesh), handles far apart after alignment are not paired (they close and open), the user
can name the pairs by vertices or switch pairing off, and bad requests are refused with the reason."""

import numpy as np
import pytest

import genusmap
import shapes
from genusmap.core import morph as morphs
from genusmap.core import paired_handles


def read(meshes, name):
    return genusmap.read_mesh(str(meshes / name))


def plate(hole, factor=1, offset=(0.0, 0.0, 0.0)):
    """A 9 x 3 plate, one cube thick, thicker at one end (so that no turn maps it onto itself), with one through
    hole at the cell ``hole``: a coarse genus-1 mesh (176 faces at factor 1)."""
    cells = {(x, y, 0) for x in range(9) for y in range(3) if (x, y) != hole} | {(8, y, 1) for y in range(3)}
    V, F = shapes.voxel_triangles(shapes.refined_cells(cells, factor))
    return V + np.array(offset), F


def genus_per_frame(result):
    return [f["genus"] for f in result["metrics"]["frames"]]


def check_frames(result):
    for u, f in zip(result["times"], result["metrics"]["frames"]):
        assert f["closed"] and f["manifold"] and f["orientable"] and f["shells"] == 1, (u, f)


def test_a_paired_handle_stays_open_through_the_morph(meshes):
    result = genusmap.morph(read(meshes, "rocker-arm.obj"), read(meshes, "bob_small.ply"), frames=9)
    assert result["pairs"] == [(0, 0)] and result["phases"] == (0.0, 1.0)
    check_frames(result)
    assert genus_per_frame(result) == [1] * 9
    m = result["metrics"]
    assert m["hausdorff_first"] <= 0.002 and m["hausdorff_last"] <= 0.005
    assert 0.0 < m["pairing"]["target_gap"] < 0.01
    assert m["pairing"]["rims_carried"] == 2
    # the morphing mesh is one shell of genus 1 at every time, not only at the evaluated frames
    positive = morphs.piece_from_dict(result["pieces"][0])
    for u in (0.1, 0.37, 0.9):
        topology = morphs.frame_topology(positive.positions(u), positive.faces)
        assert topology["genus"] == 1 and topology["shells"] == 1 and topology["closed"], u
    # its source shape is the source itself: the frame at u = 0 (the exact positive with the held part)
    V0, F0 = result["frames"][0]
    assert morphs.relative_hausdorff(positive.basis, positive.faces, V0, F0) < 1e-9
    held = [p for p in result["pieces"] if p.get("held")]
    assert sorted(p["side"] for p in held) == ["source", "target"]
    assert all(p["key_name"] == "" and np.array_equal(p["key"], p["basis"]) for p in held)


def test_of_two_handles_the_nearer_is_paired_and_the_other_closes(meshes):
    result = genusmap.morph(read(meshes, "eight.off"), read(meshes, "bob_small.ply"), frames=9)
    assert len(result["pairs"]) == 1
    a, b = result["phases"]
    assert a > 0.0 and b == 1.0  # one source handle closes first; bob's one handle is the paired one
    check_frames(result)
    for u, genus in zip(result["times"], genus_per_frame(result)):
        assert genus == (2 if u < a else 1), u


def test_handles_far_apart_are_not_paired_and_near_ones_are():
    far = genusmap.morph(plate((1, 1)), plate((7, 1), offset=(0.0, 5.0, 0.0)), frames=5)
    assert far["pairs"] == [] and genus_per_frame(far) == [1, 0, 0, 0, 1]
    near = genusmap.morph(plate((1, 1)), plate((3, 1), offset=(0.0, 5.0, 0.0)), frames=5)
    assert near["pairs"] == [(0, 0)] and genus_per_frame(near) == [1] * 5
    check_frames(far)
    check_frames(near)


def test_a_finer_plate_far_from_the_origin_keeps_its_handle():
    result = genusmap.morph(plate((1, 1), 2, (1e4, -2e4, 5e3)), plate((2, 1), 2, (1e4, -2e4 + 5.0, 5e3)), frames=5)
    assert result["pairs"] == [(0, 0)] and genus_per_frame(result) == [1] * 5
    check_frames(result)


def test_pairs_can_be_given_by_vertices_or_switched_off(meshes):
    eight, bob = read(meshes, "eight.off"), read(meshes, "bob_small.ply")
    automatic = genusmap.morph(eight, bob, frames=0)
    (i, j), = automatic["pairs"]
    removal = genusmap.genus_n_sphere(*eight)["removal"]
    other = 1 - i
    # a source vertex on the other handle's part and any vertex of bob's one part pick that pair
    part = removal["negatives"][other][0]
    s = int(np.argmin(np.linalg.norm(eight[0] - part.mean(axis=0), axis=1)))
    bob_part = genusmap.genus_n_sphere(*bob)["removal"]["negatives"][0][0]
    t = int(np.argmin(np.linalg.norm(bob[0] - bob_part.mean(axis=0), axis=1)))
    given = genusmap.morph(eight, bob, frames=5, pairs=[[s, t]])
    assert given["pairs"] == [(other, 0)] and given["metrics"]["pairing"]["mode"] == "given"
    # kept as asked; the note (a warning) says so exactly when it ends further off the target than pairing allows
    pairing = given["metrics"]["pairing"]
    assert ("paired as asked" in pairing["note"]) == (pairing["target_gap"] > morphs.PAIR_MAX_GAP)
    assert pairing["warning"] == bool(pairing["note"])
    check_frames(given)
    assert genus_per_frame(given)[2:] == [1, 1, 1]
    none = genusmap.morph(eight, bob, frames=5, pairs="none")
    assert none["pairs"] == [] and genus_per_frame(none) == [2, 0, 0, 0, 1]


def test_the_sphere_path_pairs_nothing_and_says_why(meshes):
    result = genusmap.morph(read(meshes, "rocker-arm.obj"), read(meshes, "bob_small.ply"), frames=5, path="sphere")
    assert result["pairs"] == [] and "ball" in result["metrics"]["pairing"]["note"]
    assert genus_per_frame(result)[2] == 0


def test_bad_pair_requests_are_refused_with_the_reason(meshes):
    eight, bob, spot = read(meshes, "eight.off"), read(meshes, "bob_small.ply"), read(meshes, "spot.obj")
    with pytest.raises(ValueError, match="target vertex .* is out of range"):
        genusmap.morph(eight, bob, frames=0, pairs=[[0, len(bob[0])]])
    with pytest.raises(ValueError, match="two pairs name the same (source|target) handle"):
        genusmap.morph(eight, bob, frames=0, pairs=[[0, 0], [1, 1]])
    with pytest.raises(ValueError, match="the target has no handles to pair"):
        genusmap.morph(eight, spot, frames=0, pairs=[[0, 0]])
    with pytest.raises(ValueError, match="pairs must be None, 'auto', 'none'"):
        genusmap.morph(eight, bob, frames=0, pairs="nearest")


def fake_handle(centroids, normals):
    return {"caps": [{"centroid": np.array(c, float), "normal": np.array(n, float)}
                     for c, n in zip(centroids, normals)]}


def test_automatic_pairs_are_an_optimal_assignment_under_the_threshold():
    frame = (np.zeros(3), 1.0)
    up, down = (0, 0, 1), (0, 0, -1)
    source = [fake_handle([(0, 0, 0.1), (0, 0, -0.1)], [up, down]),
              fake_handle([(1, 0, 0.1), (1, 0, -0.1)], [up, down])]
    # the target's first handle near the source's second, its second near the source's first but upside down (its
    # caps swapped), its third far from both
    target = [fake_handle([(1.05, 0, 0.1), (1.05, 0, -0.1)], [up, down]),
              fake_handle([(0.02, 0, -0.1), (0.02, 0, 0.1)], [down, up]),
              fake_handle([(5, 0, 0.1), (5, 0, -0.1)], [up, down])]
    pairs = paired_handles.automatic_pairs(source, target, frame, frame, np.eye(3))
    assert [(i, j, swapped) for i, j, swapped, _ in pairs] == [(0, 1, True), (1, 0, False)]
    assert all(cost < paired_handles.PAIR_MAX_COST for *_, cost in pairs)
    # a part that cannot be paired (no two caps with one rim each) is left alone
    assert paired_handles.automatic_pairs([None], target, frame, frame, np.eye(3)) == []


def capped_handle(*corners):
    """A handle whose one cap is the triangle of the given corners (its strip plays no part here)."""
    return {"vertices": np.array(corners, float), "faces": np.array([[0, 1, 2]]), "caps": [{"faces": [0]}]}


def test_of_two_pairs_whose_caps_touch_only_the_cheaper_is_kept():
    # source handles 0 and 1 share a cap corner (neighbouring holes whose strips meet); target handles are apart
    source = [capped_handle((0, 0, 0), (1, 0, 0), (0, 1, 0)), capped_handle((1, 0, 0), (2, 0, 0), (1, 1, 0)),
              capped_handle((5, 0, 0), (6, 0, 0), (5, 1, 0))]
    target = [capped_handle((0, 0, 1), (1, 0, 1), (0, 1, 1)), capped_handle((3, 0, 1), (4, 0, 1), (3, 1, 1)),
              capped_handle((5, 0, 1), (6, 0, 1), (5, 1, 1))]
    chosen = [(1, 1, False, 0.1), (0, 0, False, 0.2), (2, 2, False, 0.3)]
    kept, dropped = paired_handles.apart(chosen, source, target)
    assert kept == [(1, 1, False, 0.1), (2, 2, False, 0.3)] and dropped == [(0, 0, False, 0.2)]
    # handles that touch on the target side are kept apart the same way
    kept, dropped = paired_handles.apart([(0, 0, False, 0.1), (2, 1, False, 0.2)], target, source)
    assert [p[:2] for p in kept] == [(0, 0)] and [p[:2] for p in dropped] == [(2, 1)]


def test_boundary_loops_follow_the_faces_orientation():
    # a square of two triangles: one loop, counter-clockwise; a bow tie (touching itself at a vertex) is refused
    loops = paired_handles.boundary_loops(np.array([[0, 1, 2], [0, 2, 3]]))
    assert len(loops) == 1
    loop = loops[0].tolist()
    start = loop.index(0)
    assert loop[start:] + loop[:start] == [0, 1, 2, 3]
    with pytest.raises(ValueError, match="touches itself"):
        paired_handles.boundary_loops(np.array([[0, 1, 2], [0, 3, 4]]))


def test_a_pairing_that_would_end_off_the_target_falls_back_with_the_reason(meshes, monkeypatch):
    # with a bound no sewn mesh meets, the handles close and open as unpaired ones, and the note says why
    monkeypatch.setattr(morphs, "PAIR_MAX_GAP", 1e-6)
    result = genusmap.morph(read(meshes, "rocker-arm.obj"), read(meshes, "bob_small.ply"), frames=5)
    assert result["pairs"] == [] and "off the target near the paired rims" in result["metrics"]["pairing"]["note"]
    assert genus_per_frame(result) == [1, 0, 0, 0, 1]
    check_frames(result)


@pytest.mark.parametrize("name,genus", [("eight.off", 2), ("3holes.off", 3)])
def test_a_morph_into_a_moved_scaled_copy_keeps_every_handle(meshes, name, genus):
    # every handle finds its own copy; the correspondence is the identity up to rounding, so the morphing mesh ends
    # on the copy exactly and the genus never changes
    V, F = read(meshes, name)
    copy = (V * 1.1 + np.array([3.0, 0.5, 0.0]) * np.ptp(V, axis=0).max(), F)
    result = genusmap.morph((V, F), copy, frames=5)
    assert sorted(result["pairs"]) == [(k, k) for k in range(genus)]
    assert result["phases"] == (0.0, 1.0)
    assert genus_per_frame(result) == [genus] * 5
    assert result["metrics"]["pairing"]["target_gap"] < 1e-9
    check_frames(result)


def test_a_target_handle_left_unpaired_opens_after_the_paired_one_has_morphed(meshes):
    # bob_small's one handle pairs with one of eight's; eight's other handle opens at the end. The morphing mesh ends
    # as eight with only the paired handle open, which is what its distance is measured from. Both rims are carried
    # onto eight's whole: coarse eight's rims lie between vertices 5% of its diagonal apart, which a morphing mesh
    # that meets them only at landmarks misses by about 1%
    result = genusmap.morph(read(meshes, "bob_small.ply"), read(meshes, "eight.off"), frames=9)
    assert len(result["pairs"]) == 1 and result["phases"] == (0.0, 0.75)
    assert genus_per_frame(result) == [1] * 7 + [2, 2]
    assert result["metrics"]["pairing"]["rims_carried"] == 2
    assert result["metrics"]["pairing"]["target_gap"] < 0.005
    check_frames(result)
    a, b = result["phases"]
    positive = result["pieces"][0]
    VB, FB = morphs.frame_at(result, b)  # the target positive with the held part only
    gap = morphs.relative_hausdorff(positive["key"], positive["faces"], VB, FB)
    assert gap < result["metrics"]["pairing"]["target_gap"] + 0.002


def test_a_pairing_step_that_fails_leaves_an_unpaired_morph(meshes, monkeypatch):
    def refuse(*args, **kwargs):
        raise RuntimeError("common_mesh: the common triangulation has 3 folded triangles")

    monkeypatch.setattr(paired_handles, "sewn_positive", refuse)
    result = genusmap.morph(read(meshes, "rocker-arm.obj"), read(meshes, "bob_small.ply"), frames=5)
    assert result["pairs"] == [] and "folded triangles" in result["metrics"]["pairing"]["note"]
    assert genus_per_frame(result) == [1, 0, 0, 0, 1]


def test_rims_that_are_stars_about_no_mean_direction_or_only_before_the_flow_are_carried(meshes):
    # eight's handles into 3holes': three of the four rims are stars about no mean direction of theirs but about
    # directions beside them (their common star kernel), where their bands are centred; the fourth is a star about no
    # direction after the flow, but before it, against its partner taken back through the flow
    result = genusmap.morph(read(meshes, "eight.off"), read(meshes, "3holes.off"), frames=5)
    assert len(result["pairs"]) == 2
    pairing = result["metrics"]["pairing"]
    assert pairing["rims_carried"] == 4
    assert pairing["target_gap"] < 0.01
    check_frames(result)
    # a coarse 3x3 voxel hole grid into eight: with the rims carried the pairing ends close enough to be kept
    V, F = shapes.voxel_triangles(shapes.hole_grid_cells(3, 3))
    result = genusmap.morph((V, F), read(meshes, "eight.off"), frames=3)
    assert len(result["pairs"]) == 2 and genus_per_frame(result) == [9, 2, 2]
    assert result["metrics"]["pairing"]["rims_carried"] == 4
    assert result["metrics"]["pairing"]["target_gap"] < 0.02
    check_frames(result)
