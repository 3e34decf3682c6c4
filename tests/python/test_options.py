"""Every option of every API function is checked before the native module sees it: a bad value (wrong type, NaN,
infinity, negative, out of range, too big for the native int, an unknown choice, a malformed seam or polygon array)
raises a ValueError whose message names the option."""

import math

import numpy as np
import pytest

import genusmap
from genusmap.core import api as core_api

# A tetrahedron: small enough that an option that slips through the checks still finishes at once (and the test then
# fails on the missing ValueError, not on a timeout).
V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float64)
F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]], dtype=np.int32)
UV = np.zeros((4, 3, 2)) + np.array([[0, 0], [1, 0], [0, 1]], dtype=np.float64)

BAD_INTS = [math.nan, math.inf, -math.inf, -1, 2**31, 2**31 - 1 + 10**12, 2.5, "3", None, True]
BAD_NONNEGATIVE_FLOATS = [math.nan, math.inf, -math.inf, -1.0, -1e-300, "0.1", None, True]
BAD_BOOLS = ["false", "yes", None, 2, -1, 0.5]

FUNCTIONS = {
    "analyze": lambda **kw: genusmap.analyze(V, F, **kw),
    "cut_handles": lambda **kw: genusmap.cut_handles(V, F, **kw),
    "cut_open": lambda **kw: genusmap.cut_open(V, F, **{"seams": [[0, 1]], **kw}),
    "unwrap": lambda **kw: genusmap.unwrap(V, F, **kw),
    "uv_metrics": lambda **kw: genusmap.uv_metrics(V, F, UV, **kw),
}

# (function, option, bad values): every numeric option of every API function
NUMERIC = [
    ("analyze", "weld_distance", [math.nan, math.inf, -math.inf, -1.0, 0.0, "1e-3", True]),
    ("analyze", "zero_area_tolerance", BAD_NONNEGATIVE_FLOATS + [2.0, 1e300]),
    ("unwrap", "iterations", BAD_INTS + [core_api.ITERATIONS_MAX + 1]),
    ("unwrap", "max_cones", BAD_INTS + [core_api.MAX_CONES_MAX + 1]),
    ("unwrap", "balance_steps", BAD_INTS + [core_api.BALANCE_STEPS_MAX + 1, 10**9]),
    ("unwrap", "margin", BAD_NONNEGATIVE_FLOATS + [0.25, 2.0**31, 1e300]),
    ("unwrap", "tolerance", BAD_NONNEGATIVE_FLOATS + [1.5, 2.0**31, 1e300]),
    ("unwrap", "conformal_weight", BAD_NONNEGATIVE_FLOATS + [1e300]),
    ("unwrap", "max_scale", BAD_NONNEGATIVE_FLOATS + [0.0, 0.999]),
    ("unwrap", "target_energy", BAD_NONNEGATIVE_FLOATS),
]

CHOICES = [
    ("cut_handles", "mode"), ("cut_handles", "join"),
    ("unwrap", "mode"), ("unwrap", "join"), ("unwrap", "method"), ("unwrap", "boundary"), ("unwrap", "spacing"),
]
BAD_CHOICES = ["spiral", "", None, 1, "LEE ", b"lee"]

BOOLS = [
    ("analyze", "weld"), ("analyze", "strict"),
    ("cut_handles", "handles_only"), ("cut_handles", "smoothing"), ("cut_handles", "weld"),
    ("cut_handles", "tree_cotree"),
    ("cut_open", "weld"),
    ("unwrap", "pack"), ("unwrap", "weld"), ("unwrap", "prevent_overlap"), ("unwrap", "fill_holes"),
    ("uv_metrics", "overlaps"),
]


def _cases(table, values=None):
    for entry in table:
        function, option = entry[0], entry[1]
        for value in (entry[2] if values is None else values):
            yield pytest.param(function, option, value, id=f"{function}-{option}={value!r}")


def _refused(function, option, value):
    with pytest.raises(ValueError) as info:
        FUNCTIONS[function](**{option: value})
    message = str(info.value)
    assert option in message, message
    assert "\n" not in message and len(message) < 300, message  # one line, no arrays or binding signature
    return message


@pytest.mark.parametrize("function,option,value", list(_cases(NUMERIC)))
def test_numeric_options_are_range_checked(function, option, value):
    _refused(function, option, value)


@pytest.mark.parametrize("function,option,value", list(_cases(CHOICES, BAD_CHOICES)))
def test_unknown_choices_are_refused(function, option, value):
    message = _refused(function, option, value)
    accepted = {"mode": core_api.CUT_MODES, "join": core_api.JOIN_METHODS, "method": core_api.UNWRAP_METHODS,
                "boundary": core_api.BOUNDARY_SHAPES, "spacing": core_api.BOUNDARY_SPACINGS}[option]
    assert "must be" in message and accepted and all(f"'{name}'" in message for name in accepted), message


@pytest.mark.parametrize("function,option,value", list(_cases(BOOLS, BAD_BOOLS)))
def test_bool_options_take_only_bool_like_values(function, option, value):
    _refused(function, option, value)


def test_the_reported_reproducers():
    # a Python int beyond the native int used to surface as pybind11's TypeError with the raw signature
    for option in ("iterations", "max_cones", "balance_steps"):
        with pytest.raises(ValueError, match=rf"^{option} must be a whole number in \[0, \d+\], got 2147483648$"):
            genusmap.unwrap(V, F, **{option: 2**31})
    with pytest.raises(ValueError, match=r"^tolerance must be a finite number in \[0, 1\], got nan$"):
        genusmap.unwrap(V, F, tolerance=math.nan)


def test_values_at_the_limits_are_accepted():
    result = genusmap.unwrap(V, F, iterations=0, max_cones=0, balance_steps=0, margin=0.0, tolerance=0.0,
                             conformal_weight=0.0, max_scale=1.0, target_energy=0.0)
    assert result["uv"].shape == (4, 3, 2) and np.isfinite(result["uv"]).all()
    # whole-number floats and numpy scalars are numbers like any other
    again = genusmap.unwrap(V, F, iterations=np.int64(5), max_cones=3.0, margin=np.float32(0.01), pack=np.bool_(True),
                            fill_holes=1, prevent_overlap=0)
    assert again["uv"].shape == (4, 3, 2)
    report = genusmap.analyze(V, F, weld=True, weld_distance=1e-9, zero_area_tolerance=0.0, strict=np.bool_(False))
    assert report["genus"] == 0 and report["vertices"] == 4


SEAM_FUNCTIONS = {
    "cut_open": lambda seams: genusmap.cut_open(V, F, seams),
    "unwrap": lambda seams: genusmap.unwrap(V, F, seams=seams),
}


@pytest.mark.parametrize("function", sorted(SEAM_FUNCTIONS))
@pytest.mark.parametrize("seams,expected", [
    ([[0, 1, 2], [1, 2, 3]], "shape (k,2)"),  # (2,3): used to be reshaped into three pairs
    ([[0, 1, 2, 3], [1, 2, 3, 0]], "shape (k,2)"),  # (2,k)
    ([[0, 1, 2], [1, 2, 3], [2, 3, 0]], "shape (k,2)"),  # (k,3)
    ([0, 1, 1, 2], "shape (k,2)"),  # flat
    ([[[0, 1]]], "shape (k,2)"),
    ([[0.0, 1.0]], "integer"),
    ([[0.5, 1.0]], "integer"),
    ([[True, False]], "integer"),
    ([["0", "1"]], "integer"),
    ([[-1, 0]], "vertex -1"),
    ([[0, 4]], "vertex 4"),
    ([[0, 2**31]], "seams"),
])
def test_seams_must_be_k_by_2_vertex_pairs(function, seams, expected):
    with pytest.raises(ValueError) as info:
        SEAM_FUNCTIONS[function](seams)
    assert "seams" in str(info.value) and expected in str(info.value), str(info.value)


def test_cut_open_needs_seams():
    with pytest.raises(ValueError, match="seams must be a .k,2. array of vertex pairs, got None"):
        genusmap.cut_open(V, F, None)
    # an empty list is no seams at all (the mesh stays closed)
    assert [c["disk"] for c in genusmap.cut_open(V, F, [])["components"]] == [False]


@pytest.mark.parametrize("function", ["analyze", "cut_handles", "unwrap"])
@pytest.mark.parametrize("tri_polygon,expected", [
    ([0, 1, -1, 2], "entry 2 is -1"),
    ([0, 1, 2, 2**31 - 1], "entry 3 is 2147483647"),
    ([0, 1, 2, 2**31], "does not fit 32 bits"),
    ([0, 1, 2], "3 entries"),
    ([0, 1, 2, 3, 4], "5 entries"),
    ([0, 1, 2, 2.5], "whole-number"),
    ([[0, 1], [2, 3]], "one-dimensional"),
])
def test_tri_polygon_is_checked(function, tri_polygon, expected):
    with pytest.raises(ValueError) as info:
        FUNCTIONS[function](tri_polygon=tri_polygon)
    assert "tri_polygon" in str(info.value) and expected in str(info.value), str(info.value)
