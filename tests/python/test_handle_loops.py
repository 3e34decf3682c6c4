"""Cut Handles at high genus and on coarse meshes, through the Python API: on generated plates with a grid of through
holes (closed, refined, and with one border), a coarse genus-3 plate and a lattice of bars, every handle gets
its own loop from the Reeb route (no tree-cotree fallback), no two loops share an edge, and the cut opens the surface
into one disk (checked by cutting it open here, independently of the library)."""

import numpy as np
import pytest

import genusmap
from shapes import (genus3_plate_quads, hole_grid_cells, lattice_cells, opened_quads, plate_cells, refined_cells,
                    triangulate_quads, voxel_quads)
from test_cut_handles import cut_components


def triangles(cells, window=0):
    V, quads = voxel_quads(cells)
    if window:
        quads = opened_quads(V, quads, window)
    return V, triangulate_quads(quads)[0]


SHAPES = {
    # name: (make, genus, boundary loops)
    "genus3 plate (136 faces)": (lambda: (genus3_plate_quads()[0], triangulate_quads(genus3_plate_quads()[1])[0]),
                                 3, 0),
    "genus3 plate refined (544 faces)": (lambda: triangles(refined_cells(plate_cells(7, 3, {(1, 1), (3, 1), (5, 1)}),
                                                                         2)), 3, 0),
    "10x10 hole grid": (lambda: triangles(hole_grid_cells(10, 10)), 100, 0),
    "14x14 hole grid": (lambda: triangles(hole_grid_cells(14, 14)), 196, 0),
    "7x19 hole grid refined": (lambda: triangles(hole_grid_cells(7, 19, factor=2)), 133, 0),
    "10x10 hole grid, one border": (lambda: triangles(hole_grid_cells(10, 10), window=1), 100, 1),
    "9x8 hole grid refined, one border": (lambda: triangles(hole_grid_cells(9, 8, factor=2), window=2), 72, 1),
    "lattice 2 refined": (lambda: triangles(lattice_cells(2, factor=2)), 28, 0),
    # coarse: the loops of the Reeb graph use up most vertices, so the last handles need loops re-drawn
    "thick 12x11 hole grid": (lambda: triangles(hole_grid_cells(12, 11, thickness=2)), 132, 0),
    "lattice 2": (lambda: triangles(lattice_cells(2)), 28, 0),
    "lattice 3": (lambda: triangles(lattice_cells(3)), 81, 0),
    # every vertex a joint corner: the exchange search completes neither Reeb nor cotree loops; the shortest loops do
    "lattice 4": (lambda: triangles(lattice_cells(4)), 176, 0),
}


@pytest.mark.parametrize("mode", ["lee", "paragraph"])
@pytest.mark.parametrize("name", list(SHAPES))
def test_every_handle_gets_one_loop_and_the_cut_is_a_disk(name, mode):
    make, genus, holes = SHAPES[name]
    V, F = make()
    (before,) = genusmap.analyze(V, F)["components"]
    assert (before["genus"], before["boundary_loops"]) == (genus, holes)
    result = genusmap.cut_handles(V, F, mode=mode)
    (c,) = result["components"]
    assert c["method"] == "reeb", c["reason"]
    assert not c["reason"]
    assert (c["loops"], len(result["loops"])) == (genus, genus)
    assert 0 <= c["cotree_loops"] <= genus
    assert c["disk"] is True
    assert not any(w["kind"] in ("cut_fallback", "cut_not_verified") for w in result["warnings"])
    seen = set()
    for loop in result["loops"]:
        assert loop["kind"] in ("handle", "tunnel")
        vertices = [int(v) for v in loop["vertices"]]
        assert len(set(vertices)) == len(vertices) >= 3
        edges = {tuple(sorted(pair)) for pair in zip(vertices, vertices[1:] + vertices[:1])}
        assert not edges & seen, "two loops share an edge"
        seen |= edges
    (after,) = cut_components(V, F, result["seams"])
    assert (after["euler_characteristic"], after["boundary_loops"]) == (1, 1)


@pytest.mark.parametrize("name", ["genus3 plate (136 faces)", "10x10 hole grid", "10x10 hole grid, one border",
                                  "lattice 2 refined", "thick 12x11 hole grid", "lattice 2", "lattice 3",
                                  "lattice 4"])
def test_handles_only_leaves_one_connected_genus_zero_surface(name):
    make, genus, holes = SHAPES[name]
    V, F = make()
    result = genusmap.cut_handles(V, F, handles_only=True)
    assert len(result["loops"]) == genus
    (after,) = cut_components(V, F, result["seams"])
    assert after["genus"] == 0 and after["boundary_loops"] > holes


def test_loops_the_reeb_cycles_do_not_give_are_counted(meshes):
    """eight's two Reeb cycles give both loops; on the unrefined n=3 lattice most come from the cotree completion."""
    V, F = genusmap.read_mesh(meshes / "eight.off")
    (c,) = genusmap.cut_handles(V, F)["components"]
    assert (c["method"], c["loops"], c["cotree_loops"]) == ("reeb", 2, 0)
    V, F = SHAPES["lattice 3"][0]()
    (c,) = genusmap.cut_handles(V, F)["components"]
    assert c["loops"] == 81 and c["cotree_loops"] > 0
