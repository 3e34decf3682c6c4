"""genusmap.cut_handles through the Python API: the seams open every component into a disk (checked here with an
independent numpy cut), loops are non-separating, seams avoid polygon diagonals, errors are clear."""

import numpy as np
import pytest

import genusmap

SHARED = ["bob_small.ply", "eight.off", "couplingdown.off", "3holes.off", "fertility.off", "knot2.off",
          "rocker-arm.obj", "spot.obj", "holes.off", "camelhead.off", "double-torus-3-holes.off", "suzanne.obj",
          "elephant-with-holes.off"]


def cut_open(F, seams):
    """Split vertices along the seam edges: corners are glued across every non-seam edge shared by two faces."""
    F = np.asarray(F)
    m = len(F)
    parent = np.arange(3 * m)

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    seam_set = {tuple(sorted(map(int, s))) for s in seams}
    sides = {}
    for f in range(m):
        for i in range(3):
            a, b = int(F[f, i]), int(F[f, (i + 1) % 3])
            sides.setdefault((min(a, b), max(a, b)), []).append((f, i))
    for key, faces in sides.items():
        if len(faces) != 2 or key in seam_set:
            continue
        (f, i), (g, j) = faces
        for v in key:
            cf = 3 * f + list(F[f]).index(v)
            cg = 3 * g + list(F[g]).index(v)
            rf, rg = find(cf), find(cg)
            if rf != rg:
                parent[max(rf, rg)] = min(rf, rg)
    roots = np.array([find(c) for c in range(3 * m)])
    _, new_ids = np.unique(roots, return_inverse=True)
    return new_ids.reshape(m, 3).astype(np.int32), sides


def cut_components(V, F, seams):
    """The components of the mesh cut open along ``seams`` (by cut_open here), analysed from scratch."""
    F_cut, _ = cut_open(F, seams)
    V_cut = np.zeros((F_cut.max() + 1, 3))
    V_cut[F_cut.reshape(-1)] = V[np.asarray(F).reshape(-1)]
    return genusmap.analyze(V_cut, F_cut)["components"]


@pytest.mark.parametrize("name", SHARED)
@pytest.mark.parametrize("mode,join", [("lee", "geodesic"), ("paragraph", "geodesic"), ("lee", "parameter")])
def test_cut_opens_every_component_into_a_disk(meshes, name, mode, join):
    V, F, tri_polygon = genusmap.read_mesh(meshes / name, polygons=True)
    before = genusmap.analyze(V, F)
    result = genusmap.cut_handles(V, F, tri_polygon=tri_polygon, mode=mode, join=join)
    seams = result["seams"]
    assert seams.dtype == np.int32 and seams.shape[1] == 2
    F_cut, sides = cut_open(F, seams)
    for s in seams:  # every seam is an interior edge of the input
        assert len(sides[tuple(sorted(map(int, s)))]) == 2
    # the cut mesh, analysed from scratch: one disk per original component
    V_cut = np.zeros((F_cut.max() + 1, 3))
    V_cut[F_cut.reshape(-1)] = V[F.reshape(-1)]
    after = genusmap.analyze(V_cut, F_cut)
    assert len(after["components"]) == len(before["components"])
    for c in after["components"]:
        assert (c["euler_characteristic"], c["boundary_loops"]) == (1, 1)
    for c in result["components"]:
        assert c["disk"] is True
        if c["method"] == "reeb":
            assert c["loops"] == c["genus"]
    assert sum(c["loops"] for c in result["components"]) == len(result["loops"])
    for loop in result["loops"]:
        assert loop["kind"] in ("handle", "tunnel")
        assert loop["length"] > 0 and len(loop["vertices"]) >= 3


def test_reeb_path_is_used_on_most_shared_meshes(meshes):
    methods = []
    for name in SHARED:
        V, F = genusmap.read_mesh(meshes / name)
        methods += [c["method"] for c in genusmap.cut_handles(V, F)["components"] if c["genus"]]
    assert methods.count("reeb") >= 0.8 * len(methods), methods


def test_seams_avoid_polygon_diagonals(meshes):
    V, loops, sizes = genusmap.read_polygons(meshes / "double-torus-3-holes.off")
    V, F, tri_polygon = genusmap.read_mesh(meshes / "double-torus-3-holes.off", polygons=True)
    edges = set()
    start = 0
    for k in sizes:
        poly = loops[start:start + k]
        edges |= {tuple(sorted((int(poly[i]), int(poly[(i + 1) % k])))) for i in range(k)}
        start += k
    result = genusmap.cut_handles(V, F, tri_polygon=tri_polygon)
    assert len(result["seams"]) > 0
    assert all(tuple(sorted(map(int, s))) in edges for s in result["seams"])


def test_handles_only_cuts_g_loops(meshes):
    V, F = genusmap.read_mesh(meshes / "fertility.off")
    result = genusmap.cut_handles(V, F, handles_only=True)
    assert len(result["loops"]) == 4
    (c,) = cut_components(V, F, result["seams"])
    assert c["genus"] == 0 and c["boundary_loops"] == 8


def test_non_orientable_component_is_skipped_with_reason(meshes):
    V, F = genusmap.read_mesh(meshes / "moebius.obj")
    result = genusmap.cut_handles(V, F)
    (c,) = result["components"]
    assert c["method"] == "skipped" and "non-orientable" in c["reason"]
    assert any(w["kind"] == "component_skipped" for w in result["warnings"])


def test_tree_cotree_is_longer_than_reeb(meshes):
    V, F = genusmap.read_mesh(meshes / "eight.off")
    reeb = genusmap.cut_handles(V, F)
    cotree = genusmap.cut_handles(V, F, tree_cotree=True)
    assert cotree["components"][0]["method"] == "tree-cotree"
    assert reeb["seam_length"] < cotree["seam_length"]


@pytest.mark.parametrize("kwargs,message", [
    ({"mode": "spiral"}, "mode must be 'lee' or 'paragraph'"),
    ({"join": "straight"}, "join must be 'geodesic' or 'parameter'"),
    ({"tri_polygon": [0, 1]}, "tri_polygon has 2 entries"),
])
def test_bad_options(meshes, kwargs, message):
    V, F = genusmap.read_mesh(meshes / "eight.off")
    with pytest.raises(ValueError, match=message):
        genusmap.cut_handles(V, F, **kwargs)


def test_cut_open_api_matches_the_independent_check(meshes):
    V, F = genusmap.read_mesh(meshes / "fertility.off")
    result = genusmap.cut_handles(V, F)
    opened = genusmap.cut_open(V, F, result["seams"])
    assert [c["disk"] for c in opened["components"]] == [True]
    assert opened["V"].shape[0] == opened["vertex_origin"].shape[0] > V.shape[0]
    assert np.allclose(opened["V"], V[opened["vertex_origin"]])
    # every cut face is its input triangle, possibly with the orientation reversed
    for row, (f, flipped) in enumerate(zip(opened["face_origin"], opened["face_flipped"])):
        assert sorted(opened["vertex_origin"][opened["F"][row]]) == sorted(F[f])
    F_check, _ = cut_open(F, result["seams"])
    assert F_check.max() + 1 == opened["V"].shape[0]
    with pytest.raises(ValueError, match="is not an edge of the mesh"):
        genusmap.cut_open(V, F, [[0, int(F.max())]])


def winding_number(V, F, p):
    """Generalized winding number of point p w.r.t. the closed triangle mesh (solid angles, Van Oosterom-Strackee)."""
    a, b, c = V[F[:, 0]] - p, V[F[:, 1]] - p, V[F[:, 2]] - p
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la \
        + np.einsum("ij,ij->i", c, a) * lb
    return np.arctan2(det, den).sum() * 2 / (4 * np.pi)


def component_faces(F, vertex):
    """Indices of the faces connected (through shared vertices) to the faces at `vertex`."""
    at = {}
    for f, tri in enumerate(F.tolist()):
        for v in tri:
            at.setdefault(v, []).append(f)
    seen, todo = {vertex}, [vertex]
    faces = set()
    while todo:
        for f in at[todo.pop()]:
            if f in faces:
                continue
            faces.add(f)
            for v in F[f].tolist():
                if v not in seen:
                    seen.add(v)
                    todo.append(v)
    return np.array(sorted(faces))


@pytest.mark.parametrize("mode", ["lee", "paragraph"])
def test_prefer_tunnels_draws_tunnel_loops_first(meshes, mode):
    # Tunnel loops (around a hole through the solid: their centre lies outside it) are what handle removal caps, so
    # with prefer_tunnels every Reeb cycle tries them first: never fewer of them, more on these meshes, the cut still
    # one disk, and each loop's kind agrees with the winding number of its centre computed here.
    gained = 0
    for name in ("eight.off", "knot2.off", "fertility.off", "3holes.off", "couplingdown.off"):
        V, F = genusmap.read_mesh(meshes / name)
        plain = genusmap.cut_handles(V, F, mode=mode)
        tunnels = genusmap.cut_handles(V, F, mode=mode, prefer_tunnels=True)
        count = lambda r: sum(loop["kind"] == "tunnel" for loop in r["loops"])  # noqa: E731
        assert count(tunnels) >= count(plain), name
        gained += count(tunnels) - count(plain)
        assert len(tunnels["loops"]) == len(plain["loops"])
        for loop in tunnels["loops"]:
            own = F[component_faces(F, loop["vertices"][0])]  # the kind is about the loop's own component
            w = winding_number(V, own, V[loop["vertices"]].mean(axis=0))
            assert (abs(w) < 0.5) == (loop["kind"] == "tunnel"), (name, w, loop["kind"])
        for c in cut_components(V, F, tunnels["seams"]):  # knot2 has two
            assert c["genus"] == 0 and c["boundary_loops"] == 1, name
    assert gained >= 3
    with pytest.raises(ValueError, match="prefer_tunnels"):
        genusmap.cut_handles(V, F, prefer_tunnels="yes")
