"""genusmap.read_mesh / read_polygons on every format: exact float64 coordinates, nothing dropped, and every broken
file refused with a ValueError that names the file and the line or element."""
import struct

import numpy as np
import pytest

import genusmap
from genusmap.core.native import module

TETRA_F = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]
TETRA_V = [["0", "0", "0"], ["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]
TEXT_FORMATS = ["obj", "off", "ply", "stl"]


def text_mesh(fmt, vertices, faces):
    """The mesh as a text file of format ``fmt``, coordinates written exactly as the strings given."""
    lines = []
    if fmt == "obj":
        lines += [f"v {' '.join(v)}" for v in vertices]
        lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    elif fmt == "off":
        lines += ["OFF", f"{len(vertices)} {len(faces)} 0"] + [" ".join(v) for v in vertices]
        lines += [f"{len(f)} " + " ".join(map(str, f)) for f in faces]
    elif fmt == "ply":
        lines += ["ply", "format ascii 1.0", f"element vertex {len(vertices)}", "property double x",
                  "property double y", "property double z", f"element face {len(faces)}",
                  "property list uchar int vertex_indices", "end_header"]
        lines += [" ".join(v) for v in vertices] + [f"{len(f)} " + " ".join(map(str, f)) for f in faces]
    else:
        lines.append("solid t")
        for f in faces:
            lines += ["facet normal 0 0 0", "outer loop"] + [f"vertex {' '.join(vertices[i])}" for i in f]
            lines += ["endloop", "endfacet"]
        lines.append("endsolid t")
    return "\n".join(lines) + "\n"


def write(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


def corner_positions(V, F):
    """Each triangle's corner positions: independent of how a reader numbers its vertices (STL welds corners)."""
    return V[np.asarray(F)].reshape(-1, 3)


@pytest.mark.parametrize("fmt", TEXT_FORMATS)
def test_coordinates_are_exact_doubles_even_beyond_float32(tmp_path, fmt):
    vertices = [row[:] for row in TETRA_V]
    vertices[0] = ["0.12345678901234567", "1e39", "-1e299"]
    vertices[1] = ["1000000.1000000001", "2.5e-310", "1"]
    V, F = genusmap.read_mesh(write(tmp_path, "exact." + fmt, text_mesh(fmt, vertices, TETRA_F)))
    assert V.dtype == np.float64 and F.dtype == np.int32
    assert len(V) == 4 and len(F) == 4  # nothing dropped
    expected = np.array([[float(x) for x in v] for v in vertices])
    assert np.array_equal(corner_positions(V, F), expected[np.asarray(TETRA_F)].reshape(-1, 3))
    first = V[F[0, 0]]
    assert repr(float(first[0])) == repr(0.12345678901234567)  # the nearest double, not float32's 0.12345679104...
    assert first[0].hex() == (0.12345678901234567).hex()
    assert repr(first[1]) == "1e+39"


@pytest.mark.parametrize("fmt", TEXT_FORMATS)
@pytest.mark.parametrize("bad", ["nan", "inf", "-inf", "1e400"])
def test_non_finite_coordinates_are_refused_with_line_and_vertex(tmp_path, fmt, bad):
    vertices = [row[:] for row in TETRA_V]
    vertices[2][1] = bad
    path = write(tmp_path, "bad." + fmt, text_mesh(fmt, vertices, TETRA_F))
    line = {"obj": 3, "off": 5, "ply": 12, "stl": 5}[fmt]
    subject = "facet 0 corner 1" if fmt == "stl" else "vertex 2"
    with pytest.raises(ValueError, match=rf"bad\.{fmt}': line {line}: {subject} has the coordinate '{bad}'"):
        genusmap.read_mesh(path)


@pytest.mark.parametrize("fmt", ["off", "ply"])
@pytest.mark.parametrize("index", [4, -1])
def test_face_indices_out_of_range_are_refused_by_the_reader(tmp_path, fmt, index):
    faces = [list(f) for f in TETRA_F]
    faces[1][2] = index
    path = write(tmp_path, "range." + fmt, text_mesh(fmt, TETRA_V, faces))
    with pytest.raises(ValueError, match=f"face 1 uses vertex {index} but the file has 4 vertices"):
        genusmap.read_polygons(path)


def test_the_reported_off_and_obj_read_every_vertex(tmp_path):
    V, F = genusmap.read_mesh(write(tmp_path, "h.off", "OFF\n3 1 0\n1e39 0 0\n0 1e39 0\n0 0 1\n3 0 1 2\n"))
    assert F.tolist() == [[0, 1, 2]]
    assert V.tolist() == [[1e39, 0, 0], [0, 1e39, 0], [0, 0, 1]]
    V, F = genusmap.read_mesh(write(tmp_path, "h.obj", "v 1e39 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nf 2 3 4\n"))
    assert len(V) == 4 and F.tolist() == [[1, 2, 3]]
    assert V[1].tolist() == [0, 1, 0]


def binary_ply(vertices, faces, dtype, big_endian):
    order = ">" if big_endian else "<"
    name = {"d": "double", "f": "float"}[dtype]
    header = (f"ply\nformat binary_{'big' if big_endian else 'little'}_endian 1.0\nelement vertex {len(vertices)}\n"
              f"property {name} x\nproperty {name} y\nproperty {name} z\nelement face {len(faces)}\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack(order + 3 * dtype, *v) for v in vertices)
    body += b"".join(struct.pack(order + "B3i", 3, *f) for f in faces)
    return header + body


@pytest.mark.parametrize("big_endian", [False, True])
def test_binary_ply_doubles_are_exact_and_floats_widened(tmp_path, big_endian):
    vertices = [(0.12345678901234567, 1e39, -1e299), (1e6 + 0.1, 0, 0), (0, 1, 0), (0, 0, 1)]
    V, F = genusmap.read_mesh(write(tmp_path, "d.ply", binary_ply(vertices, TETRA_F, "d", big_endian)))
    assert V.tolist() == [list(v) for v in vertices] and F.tolist() == [list(f) for f in TETRA_F]
    V, _ = genusmap.read_mesh(write(tmp_path, "f.ply", binary_ply(vertices[1:] + [(0.1, 2, 3)], TETRA_F, "f",
                                                                  big_endian)))
    assert V[3].tolist() == [float(np.float32(0.1)), 2.0, 3.0]
    nan = [(0, 0, 0), (1, 0, 0), (0, float("nan"), 0), (0, 0, 1)]
    with pytest.raises(ValueError, match="vertex 2 has a coordinate that is not a finite number"):
        genusmap.read_mesh(write(tmp_path, "nan.ply", binary_ply(nan, TETRA_F, "d", big_endian)))
    with pytest.raises(ValueError, match="face 3 uses vertex 9"):
        genusmap.read_mesh(write(tmp_path, "r.ply", binary_ply(vertices, TETRA_F[:3] + [(0, 9, 2)], "d", big_endian)))
    whole = binary_ply(vertices, TETRA_F, "d", big_endian)
    with pytest.raises(ValueError, match="cut.ply': the file ends inside face 3"):
        genusmap.read_mesh(write(tmp_path, "cut.ply", whole[:-3]))


def binary_stl(triangles, declared):
    data = b"genusmap test".ljust(80, b" ") + struct.pack("<I", declared)
    return data + b"".join(struct.pack("<12fH", 0, 0, 0, *t, 0) for t in triangles)


TWO = [(0, 0, 0, 1, 0, 0, 0, 1, 0), (1, 0, 0, 1, 1, 0, 0, 1, 0)]


def test_binary_stl_is_widened_exactly_and_welded(tmp_path):
    V, F = genusmap.read_mesh(write(tmp_path, "two.stl", binary_stl([(0.1,) + TWO[0][1:], TWO[1]], 2)))
    assert len(V) == 4 and len(F) == 2
    assert V[0, 0] == float(np.float32(0.1))
    assert F[0, 1] == F[1, 0] and F[0, 2] == F[1, 2]


@pytest.mark.parametrize("content, message", [
    (binary_stl(TWO, 0), "declares 0 triangles"),
    (binary_stl(TWO, 3), r"declares 3 triangles \(234 bytes\) but the file has 184 bytes: it holds only 2"),
    (binary_stl(TWO, 1), "it holds 2 triangles, more than declared"),
    (binary_stl(TWO, 2**32 - 1), "4294967295, the largest count there is"),
    (binary_stl(TWO, 2) + b"\0\0\0", "3 bytes follow the last triangle"),
    (binary_stl(TWO, 2)[:-7], r"it ends inside triangle 1 \(truncated\?\)"),
    (binary_stl([TWO[0], (1, 0, 0, 1, float("nan"), 0, 0, 1, 0)], 2), r"triangle 1 \(byte 134\) has a corner "
                                                                       r"coordinate that is not a finite number"),
    (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n",
     "ends after 1 facets without 'endsolid'"),
    (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", r"ends inside facet 0 \(line 2"),
    (b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
     b"endfacet\nendsolid t\n", "line 7: facet 0 .line 2. has more than 3 vertices"),
], ids=["zero", "too-many", "too-few", "max-count", "trailing", "truncated", "nan", "no-endsolid", "cut-facet",
        "quad-facet"])
def test_broken_stl_files_say_what_is_wrong(tmp_path, content, message):
    with pytest.raises(ValueError, match="broken.stl': .*" + message):
        genusmap.read_mesh(write(tmp_path, "broken.stl", content))


@pytest.mark.parametrize("fmt", TEXT_FORMATS)
def test_empty_files_and_directories_are_named(tmp_path, fmt):
    with pytest.raises(ValueError, match=rf"empty\.{fmt}': the file is empty"):
        genusmap.read_mesh(write(tmp_path, "empty." + fmt, b""))
    folder = tmp_path / ("folder." + fmt)
    folder.mkdir()
    with pytest.raises(ValueError, match="is a directory, not a mesh file"):
        genusmap.read_polygons(folder)
    with pytest.raises(ValueError, match="is a directory, not a mesh file"):  # the native reader says so too
        module().read_polygons(str(folder))


@pytest.mark.parametrize("fmt, content, message", [
    ("obj", "# only\n# comments\n", "it contains no vertices"),
    ("off", "# only\n\n# comments\n", "holds no OFF header"),
    ("off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n5 0 1 2\n", "line 6: face 0 declares 5 vertices but lists 3"),
    ("off", "OFF\n30 1 0\n0 0 0\n1 0 0\n", "declares 30 vertices and 1 faces but ends after 2 vertex lines"),
    ("ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
     "the file ends inside face 0"),
], ids=["obj-comments", "off-comments", "off-face-count", "off-vertex-count", "ply-face-count"])
def test_comment_only_and_lying_files_are_refused(tmp_path, fmt, content, message):
    with pytest.raises(ValueError, match=message):
        genusmap.read_mesh(write(tmp_path, "lie." + fmt, content))


def test_obj_as_artists_write_it(tmp_path):
    obj = ("# exported\r\nmtllib x.mtl\r\no thing\r\ng part\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\n"
           "v 0.5 2 0\r\nvt 0 0 0\r\nvt 1 0 0\r\nvt 1 1 1\r\nvn 0 0 1\r\nusemtl red\r\ns 1\r\n"
           "f 1/1/1 2/2/1 3/3/1 4/1/1\r\nf -2//1 -3//1 -1//1\r\ns off\r\nf 1 2 5 3 4\r\n")
    V, loops, sizes = genusmap.read_polygons(write(tmp_path, "art.obj", obj))
    assert sizes.tolist() == [4, 3, 5]
    assert loops.tolist() == [0, 1, 2, 3, 3, 2, 4, 0, 1, 4, 2, 3]
    assert V[4].tolist() == [0.5, 2.0, 0.0]


def test_eight_translated_by_a_million_reads_exactly_and_has_no_zero_area_face(tmp_path, meshes):
    V, F = genusmap.read_mesh(meshes / "eight.off")
    moved = V + 1e6
    text = f"OFF\n{len(V)} {len(F)} 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in moved.tolist())
    text += "".join(f"3 {a} {b} {c}\n" for a, b, c in F.tolist())
    V2, F2 = genusmap.read_mesh(write(tmp_path, "eight-moved.off", text))
    assert np.array_equal(V2, moved) and np.array_equal(F2, F)
    report = genusmap.analyze(V2, F2)
    assert report["genus"] == 2
    assert not any(w["kind"] == "zero_area_face" for w in report["warnings"])
    assert not any(w["kind"] == "zero_area_face" for w in genusmap.analyze(V, F)["warnings"])
