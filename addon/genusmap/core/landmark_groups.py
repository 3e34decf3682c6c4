# SPDX-License-Identifier: GPL-3.0-or-later
"""Morph landmarks from named vertex groups and from landmark files, bpy-free.

A vertex group ``gm_feature_<name>`` present on both the source and the target defines the landmark ``<name>``: on
each object its vertex is the group's member of highest weight (of equal weights the lowest vertex index), so a user
may paint a small area and its peak counts. The pairs go to ``core.morph.morph(..., landmarks=)`` as a (k, 2) int
array of (source vertex, target vertex) in the numbering of the vertex arrays given to it.

The Blender side (``blender.morphs``) reads the groups into ``{group name: [(vertex, weight)]}`` dicts; everything
else is here, so plain pytest covers it.
"""

import numpy as np

PREFIX = "gm_feature_"
HOLE_PREFIX = "gm_hole_"  # groups that pair a handle of the source with one of the target, the same way


def feature_name(group_name, prefix=PREFIX):
    """The landmark name of a vertex group (``gm_feature_nose`` -> ``nose``), or None for any other group (also for
    the bare prefix, which names nothing)."""
    if group_name.startswith(prefix) and len(group_name) > len(prefix):
        return group_name[len(prefix):]
    return None


def peak_vertex(members):
    """The vertex of highest weight among ``members`` [(vertex, weight)], of equal weights the lowest index; None
    when there are none."""
    best = None
    for vertex, weight in members:
        key = (-float(weight), int(vertex))
        if best is None or key < best:
            best = key
    return None if best is None else best[1]


def landmark_pairs(source_groups, target_groups, source_name="source", target_name="target", prefix=PREFIX):
    """``(pairs, names, warnings)`` of the landmarks two objects' vertex groups define.

    ``source_groups`` / ``target_groups``: ``{group name: [(vertex, weight)]}`` of each object (other groups than
    ``gm_feature_*``, or ``prefix``, are ignored). ``pairs``: (k, 2) int64 array of (source vertex, target
    vertex), one row per landmark in the order of their names; ``names``: the landmark names of the rows;
    ``warnings``: one line per feature group that is skipped, because it is on only one of the objects or has no
    vertex on one of them.
    """
    features = {}  # landmark name -> [source members or None, target members or None]
    for side, groups in enumerate((source_groups, target_groups)):
        for group, members in groups.items():
            name = feature_name(group, prefix)
            if name is not None:
                features.setdefault(name, [None, None])[side] = list(members)
    pairs, names, warnings = [], [], []
    objects = (source_name, target_name)
    for name in sorted(features):
        sides = features[name]
        group = prefix + name
        missing = [objects[side] for side in (0, 1) if sides[side] is None]
        if missing:
            having = objects[1] if sides[0] is None else objects[0]
            warnings.append(f"landmark '{name}' skipped: the vertex group '{group}' is on '{having}' but not on "
                            f"'{missing[0]}'")
            continue
        vertices = [peak_vertex(members) for members in sides]
        empty = [objects[side] for side in (0, 1) if vertices[side] is None]
        if empty:
            warnings.append(f"landmark '{name}' skipped: the vertex group '{group}' has no vertices on "
                            + " and ".join(f"'{obj}'" for obj in empty))
            continue
        pairs.append(vertices)
        names.append(name)
    return np.array(pairs, dtype=np.int64).reshape(-1, 2), names, warnings


def parse_landmark_pairs(data, what="landmarks"):
    """The (k, 2) int64 array of a landmark list ``[[source vertex, target vertex], ...]`` (JSON-decoded); raises
    ValueError naming ``what`` when it is not a list of pairs of non-negative integers."""
    if not isinstance(data, list):
        raise ValueError(f"{what}: expected a list of [source vertex, target vertex] pairs, got a "
                         f"{type(data).__name__}")
    rows = []
    for index, pair in enumerate(data):
        if (not isinstance(pair, list) or len(pair) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in pair)):
            raise ValueError(f"{what}: entry {index} is {pair!r}, not a pair [source vertex, target vertex] of "
                             "integers")
        if min(pair) < 0:
            raise ValueError(f"{what}: entry {index} {pair!r} has a negative vertex index")
        rows.append(pair)
    return np.array(rows, dtype=np.int64).reshape(-1, 2)
