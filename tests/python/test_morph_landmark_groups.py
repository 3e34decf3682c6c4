"""Morph landmarks from gm_feature_<name> vertex groups and from landmark lists (genusmap.core.landmark_groups),
without Blender."""

import numpy as np
import pytest

from genusmap.core import landmark_groups as lg


def test_feature_names_come_from_the_prefix_only():
    assert lg.feature_name("gm_feature_nose") == "nose"
    assert lg.feature_name("gm_feature_left ear") == "left ear"
    assert lg.feature_name("gm_feature_") is None  # the bare prefix names nothing
    assert lg.feature_name("gm_hole_a") is None
    assert lg.feature_name("Group") is None


def test_the_peak_vertex_is_the_heaviest_then_the_lowest_index():
    assert lg.peak_vertex([(7, 0.2), (3, 0.9), (5, 0.5)]) == 3
    assert lg.peak_vertex([(9, 1.0), (4, 1.0), (6, 1.0)]) == 4  # a tie: the lowest index, whatever the order
    assert lg.peak_vertex([(2, 0.0)]) == 2  # a member of weight 0 still is the group's only vertex
    assert lg.peak_vertex([]) is None


def test_pairs_of_groups_on_both_objects_in_name_order():
    source = {"gm_feature_tail": [(10, 0.3), (11, 1.0)], "gm_feature_nose": [(4, 1.0)], "Group": [(0, 1.0)]}
    target = {"gm_feature_nose": [(40, 0.5), (39, 0.5)], "gm_feature_tail": [(100, 1.0)], "other": [(1, 1.0)]}
    pairs, names, warnings = lg.landmark_pairs(source, target, "cat", "dog")
    assert names == ["nose", "tail"]
    assert pairs.dtype == np.int64 and pairs.shape == (2, 2)
    assert pairs.tolist() == [[4, 39], [11, 100]]
    assert warnings == []


def test_groups_on_one_object_or_empty_are_skipped_with_a_warning():
    source = {"gm_feature_a": [(1, 1.0)], "gm_feature_b": [], "gm_feature_c": [(3, 1.0)], "gm_feature_d": []}
    target = {"gm_feature_a": [(5, 1.0)], "gm_feature_b": [(6, 1.0)], "gm_feature_e": [(7, 1.0)],
              "gm_feature_d": []}
    pairs, names, warnings = lg.landmark_pairs(source, target, "cat", "dog")
    assert names == ["a"] and pairs.tolist() == [[1, 5]]
    assert warnings == [
        "landmark 'b' skipped: the vertex group 'gm_feature_b' has no vertices on 'cat'",
        "landmark 'c' skipped: the vertex group 'gm_feature_c' is on 'cat' but not on 'dog'",
        "landmark 'd' skipped: the vertex group 'gm_feature_d' has no vertices on 'cat' and 'dog'",
        "landmark 'e' skipped: the vertex group 'gm_feature_e' is on 'dog' but not on 'cat'",
    ]


def test_no_feature_groups_give_an_empty_pair_array():
    pairs, names, warnings = lg.landmark_pairs({"Group": [(0, 1.0)]}, {})
    assert pairs.shape == (0, 2) and names == [] and warnings == []


def test_landmark_lists_parse_into_pairs():
    assert lg.parse_landmark_pairs([[0, 5], [12, 7]]).tolist() == [[0, 5], [12, 7]]
    assert lg.parse_landmark_pairs([]).shape == (0, 2)


@pytest.mark.parametrize("data, words", [
    ({"a": [1, 2]}, "expected a list"),
    ([[1, 2, 3]], "entry 0"),
    ([[1, 2], [3]], "entry 1"),
    ([[1.5, 2]], "integers"),
    ([[True, 2]], "integers"),
    ([[1, -2]], "negative"),
])
def test_bad_landmark_lists_are_refused(data, words):
    with pytest.raises(ValueError, match=words):
        lg.parse_landmark_pairs(data, "pairs.json")
