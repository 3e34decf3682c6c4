"""What is reported is what was written: counts of the user's polygons and edges, messages naming polygons, the
wording of non-orientable surfaces, wrapped sidebar text, and UV metrics measured on the UVs as finally stored.
Every mesh is generated here."""

import re

import numpy as np
import pytest

import genusmap
from genusmap import uvmaps
from genusmap.core import report as reporting
from shapes import genus3_plate_quads, klein_quads, moebius_quads, triangulate_quads


# ----------------------------------------------------------------------------------------------- generated meshes

def distinct_edges(polygons):
    return {tuple(sorted((p[k], p[(k + 1) % len(p)]))) for p in np.asarray(polygons).tolist() for k in range(len(p))}


# ----------------------------------------------------------------------------------------------- counts

@pytest.mark.parametrize("make", [genus3_plate_quads, moebius_quads, klein_quads])
def test_counts_are_the_users_polygons_and_edges(make):
    V, quads = make()
    F, tri_polygon = triangulate_quads(quads)
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    edges = len(distinct_edges(quads))
    assert (report["vertices"], report["polygon_edges"], report["polygons"]) == (len(V), edges, len(quads))
    # the triangles stay available, and chi is the same from either complex
    assert (report["faces"], report["edges"]) == (len(F), edges + len(quads))
    chi = report["euler_characteristic"]
    assert report["vertices"] - report["polygon_edges"] + report["polygons"] == chi
    assert report["vertices"] - report["edges"] + report["faces"] == chi
    component = report["components"][0]
    assert (component["polygon_edges"], component["polygons"]) == (edges, len(quads))
    # the text says the user's counts
    line = genusmap.summary_line(report)
    assert f"{len(V)} vertices, {edges} edges, {len(quads)} polygons" in line, line
    table = genusmap.format_report(report)
    row = table.splitlines()[2].split()
    assert row[1:5] == [str(len(V)), str(edges), str(len(quads)), str(len(F))], table
    # without the polygon map everything is triangles
    plain = genusmap.analyze(V, F)
    assert "polygons" not in plain and "polygon_edges" not in plain
    assert f"{len(V)} vertices, {edges + len(quads)} edges, {len(F)} faces" in genusmap.summary_line(plain)


def test_genus3_plate_quads_topology():
    V, quads = genus3_plate_quads()
    report = genusmap.analyze(V, *[triangulate_quads(quads)[0]], tri_polygon=triangulate_quads(quads)[1])
    assert report["genus"] == 3 and report["closed"] and report["orientable"]
    assert report["euler_characteristic"] == -4


# ----------------------------------------------------------------------------------------------- polygon numbering

def test_messages_name_the_users_polygon():
    V, quads = genus3_plate_quads()
    duplicate = len(quads)
    quads = np.concatenate([quads, quads[[7]]])  # the last polygon repeats polygon 7
    F, tri_polygon = triangulate_quads(quads)
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    (repair,) = [r for r in report["repairs"] if r["kind"] == "duplicate_face"]
    assert repair["example"] == duplicate
    assert f"polygon {duplicate} (triangle " in repair["message"], repair["message"]
    assert not re.search(r"\bface \d", repair["message"]) and "face(s)" not in repair["message"], repair["message"]
    assert report["genus"] == 3
    # without the map: the triangle
    plain = genusmap.analyze(V, F)
    (repair,) = [r for r in plain["repairs"] if r["kind"] == "duplicate_face"]
    assert repair["example"] == 2 * duplicate and f"face {2 * duplicate} (" in repair["message"]
    # errors of strict validation too
    with pytest.raises(ValueError, match=rf"polygon {duplicate} \(triangle \d+, \d+, \d+\) duplicates"):
        genusmap.analyze(V, F, tri_polygon=tri_polygon, strict=True)
    with pytest.raises(ValueError, match=rf"face {2 * duplicate} \("):
        genusmap.analyze(V, F, strict=True)


def test_orientation_findings_name_polygons():
    V, quads = moebius_quads()
    F, tri_polygon = triangulate_quads(quads)
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    for finding in report["repairs"] + report["warnings"]:
        assert not re.search(r"\bface \d", finding["message"]), finding
    (warning,) = [w for w in report["warnings"] if w["kind"] == "non_orientable"]
    assert 0 <= warning["example"] < len(quads)
    assert f"of polygon {warning['example']}" in warning["message"]
    plain = genusmap.analyze(V, F)
    (warning,) = [w for w in plain["warnings"] if w["kind"] == "non_orientable"]
    assert f"of face {warning['example']}" in warning["message"]


def test_polygon_wording():
    tri_polygon = np.array([0, 0, 1, 1, 2, 2, 2], dtype=np.int32)
    text = "removed 2 face(s); first: face 5 (1, 2, 3); see face 3, surface 4, faces 6, face 99, interface 2"
    assert reporting.polygon_message(text, tri_polygon) == (
        "removed 2 triangle(s); first: polygon 2 (triangle 1, 2, 3); see polygon 1, surface 4, faces 6, face 99, "
        "interface 2")
    assert reporting.polygon_message(text, None) == text
    findings = reporting.polygon_findings(
        {"warnings": [{"kind": "k", "count": 1, "example": 6, "message": "first: face 6"},
                      {"kind": "v", "count": 1, "example": 6, "message": "first: vertex 6"}]}, tri_polygon)
    assert findings["warnings"][0]["example"] == 2 and findings["warnings"][0]["message"] == "first: polygon 2"
    assert findings["warnings"][1]["example"] == 6  # a vertex, not a face: unchanged


# ----------------------------------------------------------------------------------------------- non-orientable

def test_klein_bottle_wording():
    V, quads = klein_quads()
    F, tri_polygon = triangulate_quads(quads)
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    (component,) = report["components"]
    assert not component["orientable"] and component["closed"] and component["crosscaps"] == 2
    line = genusmap.summary_line(report)
    assert line.startswith("non-orientable, 2 crosscaps, 0 boundary loops, 1 component"), line
    assert "genus" not in line and "orientable parts" not in line
    (warning,) = [w for w in report["warnings"] if w["kind"] == "non_orientable"]
    assert "like a Moebius strip" not in warning["message"] and "contains a Moebius strip" in warning["message"]
    table = genusmap.format_report(report)
    rows = [line for line in table.splitlines() if not line.strip().startswith("warning:")]
    assert "non-orientable, 2 crosscaps" in rows[-1] and "genus" not in "\n".join(rows), table


def test_moebius_and_mixed_wording():
    V, quads = moebius_quads()
    F, tri_polygon = triangulate_quads(quads)
    report = genusmap.analyze(V, F, tri_polygon=tri_polygon)
    assert genusmap.summary_line(report).startswith("non-orientable, 1 crosscap, 1 boundary loop, 1 component")
    # a torus of quads beside the strip: genus of the orientable part, crosscaps of the other
    TV, tquads = genus3_plate_quads()
    both_V = np.concatenate([V, TV])
    both_quads = np.concatenate([quads, tquads + len(V)])
    F, tri_polygon = triangulate_quads(both_quads)
    mixed = genusmap.analyze(both_V, F, tri_polygon=tri_polygon)
    line = genusmap.summary_line(mixed)
    assert line.startswith("genus 3 (1 orientable component), 1 non-orientable component (1 crosscap), "
                           "1 boundary loop, 2 components"), line
    two = genusmap.analyze(np.concatenate([V, V + 5]), triangulate_quads(np.concatenate([quads, quads + len(V)]))[0])
    assert genusmap.summary_line(two).startswith("2 non-orientable components, 1 + 1 crosscaps")


def test_wrap_text():
    message = ("1 component(s) are non-orientable (each contains a Moebius strip): 24 edge(s) cannot be oriented "
               "consistently; first: edge (3, 7) of polygon 5. Their genus is reported as a crosscap count; Cut "
               "Handles skips them, Unwrap cuts them open along the edges where the orientation clashes.")
    lines = reporting.wrap_text(message, 40)
    assert len(lines) > 4 and all(len(line) <= 40 for line in lines)
    assert " ".join(lines) == message
    assert reporting.wrap_text("x" * 100, 30) == ["x" * 30] * 3 + ["x" * 10]
    assert reporting.wrap_text("", 30) == [""]


# ----------------------------------------------------------------------------------------------- stored UVs

def signed_areas(uv):
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def test_metrics_measured_on_stored_uvs(meshes):
    V, F = genusmap.read_mesh(meshes / "eight.off")
    result = genusmap.unwrap(V, F, method="mvc")
    assert result["metrics"]["flipped"] == 0
    # Store the UVs on a coarse grid: triangles collapse or fold, as float32 storage does to tiny triangles.
    stored = np.round(result["uv"] * 64) / 64
    measured = uvmaps.measure_stored_uvs(result, V, F, stored)
    area = signed_areas(stored)
    bad = int((area <= 0).sum())
    assert bad > 0
    assert measured["metrics"]["flipped"] == bad == genusmap.uv_metrics(V, F, stored, overlaps=False)["flipped"]
    assert measured["computed_metrics"] == result["metrics"]
    assert sum(chart["flipped"] for chart in measured["charts"]) == bad
    (warning,) = [w for w in measured["warnings"] if w["kind"] == "folded_by_storage"]
    assert warning["count"] == bad
    assert warning["message"].startswith(f"{bad} triangles flipped or collapsed by packing/float32 storage; first: "
                                         f"triangle {int(np.flatnonzero(area <= 0)[0])}")
    assert f"{bad} flipped" in uvmaps.unwrap_summary_line(measured)
    assert any(warning["message"] in text for _, text in uvmaps.unwrap_messages(measured, "eight"))
    assert result["metrics"]["flipped"] == 0 and not [w for w in result["warnings"] if w["kind"] == "folded_by_storage"]
    again = uvmaps.measure_stored_uvs(measured, V, F, stored)  # measuring a measured result changes nothing
    assert again["metrics"] == measured["metrics"] and again["computed_metrics"] == result["metrics"]
    assert again["warnings"] == measured["warnings"]
    # stored exactly as computed: nothing changes and nothing is reported
    same = uvmaps.measure_stored_uvs(result, V, F, result["uv"])
    assert same["metrics"]["flipped"] == 0 and not [w for w in same["warnings"] if w["kind"] == "folded_by_storage"]
    for key in ("symmetric_dirichlet", "quasi_conformal_mean"):
        assert same["metrics"][key] == pytest.approx(result["metrics"][key], rel=1e-9)


def test_float32_storage_measured_per_polygon_loop():
    """The per-loop path of a file's polygons: UVs of the loops as written back to triangle corners."""
    V, quads = genus3_plate_quads()
    F, tri_polygon = triangulate_quads(quads)
    result = genusmap.unwrap(V, F, tri_polygon=tri_polygon, method="tutte")
    loop_uv, missing = uvmaps.polygon_loop_uvs(quads.reshape(-1), np.full(len(quads), 4), F, tri_polygon, result["uv"])
    assert not missing.any()
    corners = uvmaps.polygon_corner_uvs(quads.reshape(-1), np.full(len(quads), 4), F, tri_polygon, loop_uv)
    assert np.array_equal(corners, result["uv"])
    stored = uvmaps.polygon_corner_uvs(quads.reshape(-1), np.full(len(quads), 4), F, tri_polygon,
                                       loop_uv.astype(np.float32))
    measured = uvmaps.measure_stored_uvs(result, V, F, stored, polygon_of=tri_polygon)
    expected = genusmap.uv_metrics(V, F, stored, overlaps=False)
    assert measured["metrics"]["flipped"] == expected["flipped"]
    assert measured["metrics"]["symmetric_dirichlet"] == pytest.approx(expected["symmetric_dirichlet"])
    # a collapsed polygon is named by its polygon index
    collapsed = loop_uv.copy()
    collapsed[4 * 9:4 * 9 + 4] = collapsed[4 * 9]
    stored = uvmaps.polygon_corner_uvs(quads.reshape(-1), np.full(len(quads), 4), F, tri_polygon, collapsed)
    measured = uvmaps.measure_stored_uvs(result, V, F, stored, polygon_of=tri_polygon)
    (warning,) = [w for w in measured["warnings"] if w["kind"] == "folded_by_storage"]
    assert warning["count"] >= 2 and warning["message"].endswith("first: polygon 9")
    with pytest.raises(ValueError, match="no corner of its polygon"):
        uvmaps.polygon_corner_uvs(quads.reshape(-1)[::-1], np.full(len(quads), 4), F, tri_polygon, loop_uv)


def test_stored_uvs_of_misoriented_faces(meshes):
    """Faces the repair re-orients run clockwise in UV by design: measured as the computation measured them, and
    one collapsed by storage is still caught."""
    V, F = genusmap.read_mesh(meshes / "eight.off")
    F = F.copy()
    F[::7] = F[::7, ::-1]
    result = genusmap.unwrap(V, F, method="mvc")
    assert (signed_areas(result["uv"]) < 0).sum() == len(F[::7]) and result["metrics"]["flipped"] == 0
    same = uvmaps.measure_stored_uvs(result, V, F, result["uv"].astype(np.float32))
    assert same["metrics"]["flipped"] == 0 and not [w for w in same["warnings"] if w["kind"] == "folded_by_storage"]
    stored = result["uv"].copy()
    stored[14] = stored[14, 0]  # a re-oriented triangle collapsed
    measured = uvmaps.measure_stored_uvs(result, V, F, stored)
    assert measured["metrics"]["flipped"] == 1
    (warning,) = [w for w in measured["warnings"] if w["kind"] == "folded_by_storage"]
    assert warning["message"] == "1 triangle flipped or collapsed by packing/float32 storage; first: triangle 14"
