"""The spectral conformal map on charts whose starting directions coincide: on a flat or nearly flat disk, boundary
first flattening is the projection onto the principal plane up to a similarity, so the map must not give up on its
start and fall back to the uniform-weight map."""

import numpy as np
import pytest

import genusmap


def grid_disk(n, bend, scale=1.0, offset=0.0):
    xs, ys = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n))
    V = np.c_[xs.ravel(), ys.ravel(), bend * xs.ravel() ** 2] * scale + offset
    F = []
    for i in range(n - 1):
        for j in range(n - 1):
            a = i * n + j
            F += [[a, a + 1, a + n + 1], [a, a + n + 1, a + n]]
    return V, np.array(F)


@pytest.mark.parametrize("bend", [0.0, 1e-9, 1e-6, 1e-3, 1e-2, 0.3])
@pytest.mark.parametrize("n", [6, 20])
def test_conformal_map_on_flat_and_nearly_flat_disks(n, bend):
    V, F = grid_disk(n, bend)
    result = genusmap.unwrap(V, F, method="conformal")
    (chart,) = result["charts"]
    assert chart["method"] == "conformal", chart["note"]
    assert not chart["note"]
    assert result["metrics"]["flipped"] == 0
    # A (nearly) developable square: the conformal map is (nearly) an isometry, far below the uniform map's 1.5.
    assert result["metrics"]["quasi_conformal_mean"] < 1.01


@pytest.mark.parametrize("scale,offset", [(1e-4, 0.0), (1e4, 0.0), (1.0, 1e6)])
def test_conformal_map_on_a_nearly_flat_disk_at_extreme_scales(scale, offset):
    V, F = grid_disk(12, 1e-3, scale, offset)
    result = genusmap.unwrap(V, F, method="conformal")
    assert result["charts"][0]["method"] == "conformal", result["charts"][0]["note"]
    assert result["metrics"]["flipped"] == 0
    assert result["metrics"]["quasi_conformal_mean"] < 1.01
