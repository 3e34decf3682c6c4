# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on's bpy-free helpers, without Blender: the part of a mesh to unwrap, seam pairs to edge indices,
per-corner to per-loop UVs, the OBJ seam reader, the report lines, the operators' choice words and the worker."""

import numpy as np
import pytest

import genusmap
from genusmap import choices, seams, uvmaps
from genusmap import worker as workers
from genusmap.core import api
from genusmap.core import report as reporting
from shapes import genus3_plate_quads, triangulate_quads


def strip_of_quads(count):
    """``count`` unit quads in a row in the z = 0 plane: 2 (count + 1) vertices, quad i has corners 2i .. 2i + 3."""
    V = np.array([[x, y, 0.0] for x in range(count + 1) for y in (0.0, 1.0)], dtype=np.float64)
    quads = np.array([[2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1] for i in range(count)], dtype=np.int32)
    return V, quads


def polygon_edges(loop_vertices, sizes):
    """The distinct undirected edges (E, 2) of polygons given as loop vertices + sizes, in first-seen order."""
    edges, seen, start = [], set(), 0
    for size in np.asarray(sizes).tolist():
        ring = np.asarray(loop_vertices)[start:start + size].tolist()
        for a, b in zip(ring, ring[1:] + ring[:1]):
            if (min(a, b), max(a, b)) not in seen:
                seen.add((min(a, b), max(a, b)))
                edges.append((a, b))
        start += size
    return np.array(edges, dtype=np.int32)


# ----------------------------------------------------------------------------------------------- select_region

def test_select_region_keeps_the_chosen_polygons_with_compact_indices():
    V, quads = strip_of_quads(4)
    F, tri_polygon = triangulate_quads(quads)
    mask = np.array([False, True, False, True])
    region = uvmaps.select_region(V, F, tri_polygon, mask)
    # quads 1 and 3: their 4 triangles, the 8 distinct vertices they use (2..5 and 6..9), nothing else
    assert region.triangle_of.tolist() == [2, 3, 6, 7]
    assert region.vertex_of.tolist() == [2, 3, 4, 5, 6, 7, 8, 9]
    assert region.triangles.dtype == np.int32 and region.triangles.max() == len(region.vertex_of) - 1
    assert np.array_equal(region.vertex_of[region.triangles], F[region.triangle_of])  # the same triangles
    assert np.array_equal(region.vertices, V[region.vertex_of])  # at the same positions
    assert region.tri_polygon.tolist() == [0, 0, 1, 1]  # polygons renumbered 0, 1
    # a seam between two kept vertices maps there and back; one outside the region is refused
    local = region.local_pairs([[4, 5], [8, 9]], len(V))
    assert np.array_equal(region.mesh_pairs(local), [[4, 5], [8, 9]])
    with pytest.raises(ValueError, match="outside the faces being unwrapped"):
        region.local_pairs([[0, 1]], len(V))


def test_select_region_of_nothing_and_of_everything():
    V, quads = strip_of_quads(3)
    F, tri_polygon = triangulate_quads(quads)
    empty = uvmaps.select_region(V, F, tri_polygon, np.zeros(3, dtype=bool))
    assert (len(empty.vertices), len(empty.triangles)) == (0, 0)
    whole = uvmaps.select_region(V, F, tri_polygon, np.ones(3, dtype=bool))
    assert np.array_equal(whole.triangles, F) and np.array_equal(whole.vertices, V)


# ----------------------------------------------------------------------------------------------- seam_edge_indices

def test_seam_edge_indices_finds_edges_in_either_direction():
    V, quads = strip_of_quads(3)
    edges = polygon_edges(quads.reshape(-1), np.full(len(quads), 4))
    wanted = [(2, 3), (7, 6), (0, 2)]  # the shared side of quads 0/1, the end side (reversed), a bottom side
    indices = seams.seam_edge_indices(edges, wanted, len(V))
    assert sorted(tuple(sorted(edges[i])) for i in indices) == sorted(tuple(sorted(pair)) for pair in wanted)
    assert len(seams.seam_edge_indices(edges, np.zeros((0, 2), dtype=np.int32), len(V))) == 0
    mask = seams.seam_mask(len(edges), indices, keep=np.arange(len(edges)) == 0)
    assert mask.sum() == len(set(indices.tolist()) | {0})


def test_seam_edge_indices_refuses_what_is_no_edge():
    V, quads = strip_of_quads(3)
    edges = polygon_edges(quads.reshape(-1), np.full(len(quads), 4))
    with pytest.raises(ValueError, match=r"seam \(0, 3\) is not an edge of the mesh"):  # a quad's diagonal
        seams.seam_edge_indices(edges, [(2, 3), (0, 3)], len(V))
    with pytest.raises(ValueError, match=r"seam 1 \(1, 99\) uses a vertex outside the mesh's 8 vertices"):
        seams.seam_edge_indices(edges, [(2, 3), (1, 99)], len(V))


def test_seams_of_a_real_cut_are_edges_of_the_polygons():
    V, quads = genus3_plate_quads()
    F, tri_polygon = triangulate_quads(quads)
    result = genusmap.cut_handles(V, F, tri_polygon=tri_polygon)
    edges = polygon_edges(quads.reshape(-1), np.full(len(quads), 4))
    indices = seams.seam_edge_indices(edges, result["seams"], len(V))
    assert len(indices) == len(result["seams"]) > 0  # every seam is a quad side (no diagonal), each once


# ----------------------------------------------------------------------------------------------- polygon_loop_uvs

def test_polygon_loop_uvs_match_polygon_corners_whatever_the_triangulation():
    V, quads = strip_of_quads(3)
    # a triangle after the quads, and quads triangulated along the other diagonal than a fan from corner 0
    loop_vertices = np.concatenate([quads.reshape(-1), [6, 7, 5]]).astype(np.int32)
    sizes = np.array([4, 4, 4, 3], dtype=np.int32)
    F = np.concatenate([quads[:, [0, 1, 3]], quads[:, [1, 2, 3]]]).astype(np.int32)
    tri_polygon = np.concatenate([np.arange(3), np.arange(3)]).astype(np.int32)
    F = np.concatenate([F, [[6, 7, 5]]]).astype(np.int32)
    tri_polygon = np.concatenate([tri_polygon, [3]]).astype(np.int32)
    uv_of_vertex = V[:, :2] * [0.5, 2.0] + [0.25, -1.0]  # any function of the vertex: each corner must get its own
    uv = uv_of_vertex[F]
    loop_uv, missing = uvmaps.polygon_loop_uvs(loop_vertices, sizes, F, tri_polygon, uv)
    assert not missing.any()
    assert np.array_equal(loop_uv, uv_of_vertex[loop_vertices])
    # and back: each triangle corner reads its polygon's loop at the same vertex
    assert np.array_equal(uvmaps.polygon_corner_uvs(loop_vertices, sizes, F, tri_polygon, loop_uv), uv)


def test_polygon_loop_uvs_keep_polygons_apart_at_a_shared_vertex():
    """Two polygons meeting at a vertex on a seam have different UVs there: each loop takes its own polygon's."""
    V, quads = strip_of_quads(2)
    F, tri_polygon = triangulate_quads(quads)
    uv = np.zeros((len(F), 3, 2))
    uv[tri_polygon == 1] += 10.0  # quad 1's chart is elsewhere
    loop_uv, missing = uvmaps.polygon_loop_uvs(quads.reshape(-1), [4, 4], F, tri_polygon, uv)
    assert not missing.any()
    assert loop_uv[:4].max() == 0.0 and loop_uv[4:].min() == 10.0  # vertices 2, 3 are in both quads


def test_polygon_loop_uvs_flags_corners_no_triangle_covers():
    V, quads = strip_of_quads(2)
    F, tri_polygon = triangulate_quads(quads[:1])  # only quad 0 was unwrapped
    loop_uv, missing = uvmaps.polygon_loop_uvs(quads.reshape(-1), [4, 4], F, tri_polygon, np.ones((len(F), 3, 2)))
    assert missing.tolist() == [False] * 4 + [True] * 4
    assert np.array_equal(loop_uv[4:], np.zeros((4, 2)))
    with pytest.raises(ValueError, match="corner 2 of triangle 0 is no corner of its polygon"):
        uvmaps.polygon_corner_uvs([0, 2, 3, 1], [4], np.array([[0, 2, 5]]), np.array([0]), np.zeros((4, 2)))


# ----------------------------------------------------------------------------------------------- OBJ seams

def test_read_obj_seams_reads_line_elements(tmp_path):
    path = tmp_path / "cut.obj"
    path.write_text("# a strip\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1 2 3 4\n"
                    "l 1 2\nl 2/1 3 4\nl -1 -4\n")
    pairs = uvmaps.read_obj_seams(path)
    assert pairs.dtype == np.int32
    assert pairs.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]  # a polyline gives one pair per step
    (tmp_path / "none.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert uvmaps.read_obj_seams(tmp_path / "none.obj").shape == (0, 2)


def test_read_obj_seams_written_by_the_obj_writer(tmp_path):
    """What seams.write_obj writes (two parts, global indices) reads back as each part's pairs, offset."""
    V, quads = strip_of_quads(2)
    path = tmp_path / "two.obj"
    with open(path, "w") as stream:
        seams.write_obj(stream, [("a", V, quads.reshape(-1), [4, 4], [[2, 3]]),
                                 ("b b", V, quads.reshape(-1), [4, 4], [[0, 1], [4, 5]])])
    assert uvmaps.read_obj_seams(path).tolist() == [[2, 3], [6, 7], [10, 11]]
    assert "o b_b" in path.read_text()


@pytest.mark.parametrize("line, reason", [("l 1 x", "non-integer index"), ("l 1 9", "not defined before it"),
                                          ("l 0 1", "not defined before it"), ("l -5 1", "not defined before it")])
def test_read_obj_seams_refuses_bad_lines_naming_them(tmp_path, line, reason):
    path = tmp_path / "bad.obj"
    path.write_text(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n{line}\n")
    with pytest.raises(ValueError, match=f"line 5: 'l' element .*{reason}"):
        uvmaps.read_obj_seams(path)


# ----------------------------------------------------------------------------------------------- report lines

def test_report_lines_order_and_levels():
    result = {"repairs": [{"kind": "duplicate", "message": "removed 2 duplicate faces"}],
              "warnings": [{"kind": "x", "message": "something odd"}]}
    lines = reporting.report_lines("m: summary", result, "m", details=[("WARNING", "m: detail")])
    assert lines == [("INFO", "m: summary"), ("WARNING", "m: detail"),
                     ("INFO", "m: repaired in the computation only: removed 2 duplicate faces"),
                     ("WARNING", "m: something odd")]
    assert reporting.console_lines(lines) == ["m: summary", "  warning: m: detail",
                                              "  info: m: repaired in the computation only: removed 2 duplicate faces",
                                              "  warning: m: something odd"]
    assert reporting.report_lines("s", {}, "m") == [("INFO", "s")]


def test_report_lines_of_the_three_tools_on_real_results():
    V, quads = genus3_plate_quads()
    F, tri_polygon = triangulate_quads(quads)
    F = np.concatenate([F, F[:1]])  # one repeated triangle: every tool repairs it and says so
    tri_polygon = np.concatenate([tri_polygon, [len(quads)]]).astype(np.int32)

    analysis = reporting.analyze_report_lines(genusmap.analyze(V, F, tri_polygon=tri_polygon), "plate")
    assert analysis[0] == ("INFO", genusmap.summary_line(genusmap.analyze(V, F, tri_polygon=tri_polygon),
                                                         name="plate"))
    assert analysis[0][1].startswith("plate: genus 3, 0 boundary loops, 1 component")
    assert any(level == "INFO" and text.startswith("plate: repaired in the analysis only: ")
               for level, text in analysis[1:])

    cut = genusmap.cut_handles(V, F, tri_polygon=tri_polygon)
    lines = seams.cut_report_lines(cut, "plate")
    assert lines[0][0] == "INFO"
    assert lines[0][1].startswith(f"plate: genus 3, {len(cut['loops'])} loop(s)")
    assert f"{len(cut['seams'])} seam edge(s)" in lines[0][1]
    assert any(text.startswith("plate: repaired in the computation only: ") for _, text in lines[1:])

    unwrapped = genusmap.unwrap(V, F, tri_polygon=tri_polygon)
    lines = uvmaps.unwrap_report_lines(unwrapped, "plate", seams_mode="automatic")
    assert lines[0][1].startswith(f"plate: {unwrapped['metrics']['charts']} chart")
    assert f"{unwrapped['metrics']['flipped']} flipped" in lines[0][1] and "(automatic cut)" in lines[0][1]
    assert uvmaps.unwrap_messages(unwrapped, "plate") == lines[1:]


def test_tool_details_name_fallbacks_and_folded_charts():
    cut = {"components": [{"index": 0, "method": "tree-cotree", "reason": "few loops", "disk": True},
                          {"index": 1, "method": "reeb", "disk": False}], "loops": [], "seams": []}
    assert seams.cut_details(cut, "m") == [("WARNING", "m: component 0: fell back to tree-cotree loops (few loops)"),
                                           ("WARNING", "m: component 1: the cut-open component is not one disk")]
    assert seams.cut_details(cut, "m", handles_only=True) == seams.cut_details(cut, "m")[:1]
    unwrapped = {"charts": [{"index": 0, "flipped": 3, "overlaps": 1, "disk": False}, {"index": 1}], "metrics": {}}
    assert [text for _, text in uvmaps.unwrap_details(unwrapped, "m")] == [
        "m: chart 0: 3 flipped triangle(s)", "m: chart 0: 1 overlapping triangle pair(s)",
        "m: chart 0: not cut open into a disk"]


# ----------------------------------------------------------------------------------------------- choices

def test_every_api_choice_has_its_words_in_api_order():
    assert choices.missing_words() == []
    for names, texts in choices.CHOICES:
        items = choices.enum_items(names, texts)
        assert [identifier.lower() for identifier, _, _ in items] == list(names)
        assert all(label and description for _, label, description in items)
    assert [item[0] for item in choices.enum_items(api.UNWRAP_METHODS, choices.UNWRAP_METHOD_TEXT)][:1] == ["AUTO"]


def test_choice_words_that_drift_from_the_api_are_found(monkeypatch):
    monkeypatch.setattr(choices, "CHOICES", ((("lee", "new_mode"), choices.CUT_MODE_TEXT),))
    assert choices.missing_words() == [("new_mode", "no label"), ("paragraph", "not an API name")]
    assert choices.enum_items(("new_mode",), {}) == (("NEW_MODE", "New Mode", ""),)


# ----------------------------------------------------------------------------------------------- worker

def test_worker_runs_every_task_and_keeps_each_failure():
    seen = []

    def task(value):
        def run(progress):
            assert progress(0.5, f"half of {value}") is True
            seen.append(value)
            if value == 1:
                raise ValueError("'b': broken")
            return value * 10
        return run

    worker = workers.Worker([task(0), task(1), task(2)])
    worker.run()
    assert seen == [0, 1, 2]  # the failure did not stop the others
    assert worker.results == [0, None, 20]
    assert [(index, str(error)) for index, error in worker.failures] == [(1, "'b': broken")]
    assert not worker.cancelled and worker.fraction == 1.0


def test_worker_cancel_stops_the_running_task_and_skips_the_rest():
    V, quads = genus3_plate_quads()
    F, _ = triangulate_quads(quads)
    ran = []
    worker = workers.Worker([lambda progress: (worker.cancel(), genusmap.unwrap(V, F, progress=progress)),
                             lambda progress: ran.append("second")])
    worker.start()
    worker.join(timeout=300)
    assert not worker.is_alive()
    assert worker.cancelled and worker.cancel_requested
    assert worker.results == [None, None] and worker.failures == [] and ran == []


def test_command_line_without_the_native_module_says_why_before_parsing_choices(tmp_path):
    """The command line's choice options are the library's names, so without the native module an explicit
    --method must fail with the module's reason, not as an invalid choice."""
    import json
    import pathlib
    import shutil
    import subprocess
    import sys

    package = pathlib.Path(genusmap.__file__).parent
    copy = tmp_path / "genusmap"
    shutil.copytree(package, copy, ignore=shutil.ignore_patterns("_genusmap*.so", "__pycache__"))
    code = ("import sys; sys.path.insert(0, sys.argv[1]); from genusmap.cli import main; "
            "sys.exit(main.main(sys.argv[2:]))")
    run = subprocess.run([sys.executable, "-c", code, str(tmp_path), "unwrap", "x.obj", "--method", "auto", "--out",
                          str(tmp_path / "y.obj"), "--json"], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 1
    report = json.loads(run.stdout)
    assert report["command"] == "unwrap" and "native module not loaded" in report["error"]
    assert "invalid choice" not in run.stderr and "native module not loaded" in run.stderr
    assert not (tmp_path / "y.obj").exists()


def test_matching_rows_finds_the_last_equal_row_and_nothing_else():
    from genusmap.core.closing_parts import matching_rows
    A = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [-0.0, 1.0, 1.5]])
    B = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 1.5], [9.0, 9.0, 9.0], [1.0, 2.0, 3.0], [1.0, 2.0, 3.0 + 1e-15]])
    assert matching_rows(A, B).tolist() == [2, 3, -1, 1, -1]
    assert matching_rows(A, B[:0]).tolist() == []
    assert matching_rows(A[:0], B).tolist() == [-1] * 5


def test_on_positive_finds_shared_vertices_and_the_positives_own_faces():
    from genusmap.core.closing_parts import on_positive
    OV = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
    OF = np.array([[0, 1, 2], [1, 3, 2]])
    # a part with the positive's second face (corners in another order and numbering), a face of shared vertices
    # that is no face of the positive, and a face with a vertex of its own
    PV = np.array([[1.0, 1, 0], [0, 1, 0], [1, 0, 0], [0, 0, 0], [5, 5, 5]])
    PF = np.array([[2, 0, 1], [3, 2, 0], [0, 1, 4]])
    shared, cap = on_positive(PV, PF, (OV, OF))
    assert shared.tolist() == [True, True, True, True, False]
    assert cap.tolist() == [True, False, False]


def test_on_triangles_agrees_with_the_projection_onto_each_triangle():
    from genusmap.core.paired_handles import on_triangles
    rng = np.random.default_rng(7)
    V = rng.normal(size=(40, 3))
    F = np.array([[i, i + 1, i + 2] for i in range(0, 38, 3)], dtype=np.int32)
    weights = rng.dirichlet(np.ones(3), size=60)
    on = np.einsum("pk,pkj->pj", weights, V[F[rng.integers(0, len(F), 60)]])  # points on a triangle
    off = on + rng.normal(size=on.shape) * 1e-3  # points near one, 1e-3 off
    X = np.concatenate([on, off])
    got = on_triangles(X, V, F, 1e-9)
    assert got[:60].all()
    assert not got[60:].any()
    # the projection onto every triangle's plane, inside it (barycentric) and within the tolerance of it
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(b - a, c - a)
    nn = np.einsum("ij,ij->i", n, n)
    w = X[:, None] - a[None]
    height = np.einsum("pij,ij->pi", w, n) / np.sqrt(nn)
    beta = np.einsum("pij,ij->pi", np.cross(w, (c - a)[None]), n) / nn
    gamma = np.einsum("pij,ij->pi", np.cross((b - a)[None], w), n) / nn
    inside = (beta >= -1e-9) & (gamma >= -1e-9) & (beta + gamma <= 1 + 1e-9) & (np.abs(height) <= 1e-9)
    assert got.tolist() == inside.any(axis=1).tolist()
    assert on_triangles(X[:0], V, F, 1e-9).shape == (0,)
