# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared helpers of the Blender tests: the samples' expected topology, snapshots of a mesh, running operators
and the command line, and small readers. Imported by the test_*.py modules beside it."""

import argparse
import json
import os
import subprocess
import sys
import types

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.dirname(HERE))  # tests/shapes.py: the generated test meshes

# Expected topology of every sample, copied from ../shared/meshes/MANIFEST.md
# (genus = sum over orientable components; crosscaps for the non-orientable Moebius strip).
EXPECTED = {
    "eight": dict(genus=2, boundary_loops=0, components=1, orientable=True, component_genus=[2]),
    "double-torus-3-holes": dict(genus=2, boundary_loops=3, components=1, orientable=True, component_genus=[2]),
    "holes": dict(genus=0, boundary_loops=7, components=1, orientable=True, component_genus=[0]),
    "knot2": dict(genus=2, boundary_loops=0, components=2, orientable=True, component_genus=[1, 1]),
    "couplingdown": dict(genus=9, boundary_loops=0, components=1, orientable=True, component_genus=[9]),
    "elephant-with-holes": dict(genus=3, boundary_loops=106, components=1, orientable=True, component_genus=[3]),
    "spot": dict(genus=0, boundary_loops=0, components=1, orientable=True, component_genus=[0]),
    "bob_small": dict(genus=1, boundary_loops=0, components=1, orientable=True, component_genus=[1]),
    "moebius": dict(genus=0, boundary_loops=1, components=1, orientable=False, component_genus=[None], crosscaps=[1]),
    "blobby-shuffled": dict(genus=0, boundary_loops=0, components=1, orientable=True, component_genus=[0],
                            repaired=True),  # 3069 misoriented edges: the analysis must say it re-oriented faces
}
# Repair demo without a clean MANIFEST answer (421 non-manifold vertices): the analysis in Blender must agree
# with the analysis of the original file, and must report what it repaired.
REPAIR_DEMOS = {"pig": "messy/pig.stl"}

OPTIONS = argparse.Namespace(zip=None, samples=None, summary=None, meshes=None, build=None, module=None)


# ----------------------------------------------------------------------------------------------- helpers

def snapshot(mesh, selection=False):
    """Raw bytes of everything the add-on must never change: positions, polygons, edges, seams, UV layers (their
    UVs, select and pin flags, which one is active), hide flags, materials, smooth shading, generic attributes; with
    ``selection`` also the vertex, edge and face selection (tests that select in edit mode select first)."""
    def grab(collection, attribute, dtype, per_item=1):
        buffer = np.empty(len(collection) * per_item, dtype=dtype)
        collection.foreach_get(attribute, buffer)
        return buffer.tobytes()

    data = {
        "co": grab(mesh.vertices, "co", np.float32, 3),
        "loop_vertex": grab(mesh.loops, "vertex_index", np.int32),
        "loop_start": grab(mesh.polygons, "loop_start", np.int32),
        "loop_total": grab(mesh.polygons, "loop_total", np.int32),
        "edge_vertices": grab(mesh.edges, "vertices", np.int32, 2),
        "use_seam": grab(mesh.edges, "use_seam", bool),
        "uv_layers": tuple(layer.name for layer in mesh.uv_layers),
        "uv_active": mesh.uv_layers.active_index,
        "hide": tuple(grab(items, "hide", bool) for items in (mesh.vertices, mesh.edges, mesh.polygons)),
        "material_index": grab(mesh.polygons, "material_index", np.int32),
        "use_smooth": grab(mesh.polygons, "use_smooth", bool),
    }
    if selection:
        data["select"] = tuple(grab(items, "select", bool) for items in (mesh.vertices, mesh.edges, mesh.polygons))
    for layer in mesh.uv_layers:
        data["uv:" + layer.name] = grab(layer.data, "uv", np.float32, 2)
        data["uv_flags:" + layer.name] = tuple(grab(layer.data, flag, bool) for flag in ("select", "pin_uv"))
    fields = {"FLOAT": ("value", np.float32, 1), "INT": ("value", np.int32, 1), "BOOLEAN": ("value", bool, 1),
              "INT8": ("value", np.int8, 1), "FLOAT_VECTOR": ("vector", np.float32, 3),
              "FLOAT2": ("vector", np.float32, 2), "FLOAT_COLOR": ("color", np.float32, 4),
              "BYTE_COLOR": ("color", np.float32, 4)}
    # Generic attributes the user made. Left out: internal ones (".select_vert", ".hide_*", ".vs.*" ...), built-in
    # ones Blender creates and drops on an edit-mode round trip (compared through their own keys above) and UV maps
    # (generic attributes from Blender 3.5 on, compared above).
    built_in = {"position", "material_index", "sharp_face", "sharp_edge", "crease", "bevel_weight_edge"}
    uv_names = {layer.name for layer in mesh.uv_layers}
    for attribute in mesh.attributes:
        if attribute.name.startswith(".") or attribute.name in built_in or attribute.name in uv_names:
            continue
        field = fields.get(attribute.data_type)
        if field:
            value = grab(attribute.data, *field)
        elif attribute.data_type == "STRING":
            value = tuple(item.value for item in attribute.data)
        else:
            raise AssertionError(f"snapshot: attribute '{attribute.name}' has a type it cannot compare "
                                 f"({attribute.data_type})")
        data["attribute:" + attribute.name] = (attribute.domain, attribute.data_type, value)
    return data


def select_everything(mesh):
    """Select every vertex, edge and face (object mode), as edit mode's Select All would."""
    for items in (mesh.vertices, mesh.edges, mesh.polygons):
        items.foreach_set("select", np.ones(len(items), dtype=bool))
    mesh.update()


def decorate(mesh):
    """Give the mesh a UV layer and a few seams so the no-change checks cover them too."""
    layer = mesh.uv_layers.new(name="GenusmapTestUV")
    uv = np.random.default_rng(1).random(len(mesh.loops) * 2).astype(np.float32)
    layer.data.foreach_set("uv", uv)
    seams = np.zeros(len(mesh.edges), dtype=bool)
    seams[::7] = True
    mesh.edges.foreach_set("use_seam", seams)
    mesh.update()


def open_sample(name):
    path = os.path.join(OPTIONS.samples, name + ".blend")
    bpy.ops.wm.open_mainfile(filepath=path, load_ui=False)
    obj = bpy.data.objects[name]
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    return obj


def open_selected_in_mode(name, mode, prepare=None):
    """(obj, before): sample `name` with a UV layer and seams (decorate), `prepare(mesh)` applied if given, everything
    selected, its snapshot with the selection taken, then `mode` entered: for runs that must change nothing."""
    obj = open_sample(name)
    decorate(obj.data)
    if prepare is not None:
        prepare(obj.data)
    select_everything(obj.data)
    before = snapshot(obj.data, selection=True)
    bpy.ops.object.mode_set(mode=mode)
    return obj, before


def run_operator(**kwargs):
    return bpy.ops.mesh.genusmap_analyze_topology(**kwargs)


def last_report(name):
    stored = json.loads(bpy.context.scene.genusmap.last_report_json)
    return stored[name]


def genusmap_cli(*args, env=None):
    environment = dict(os.environ)
    environment["GENUSMAP_BUILD"] = OPTIONS.build
    environment.update(env or {})
    return subprocess.run(
        [os.path.join(REPO, "bin", "genusmap"), *args],
        capture_output=True, text=True, env=environment, timeout=600,
    )


def genusmap_cli_report(test, *args):
    """Run the command line (with --json among args), require success, return its JSON report."""
    result = genusmap_cli(*args)
    test.assertEqual(result.returncode, 0, result.stderr[-2000:])
    return json.loads(result.stdout)


def grab_array(collection, attribute, dtype, per_item=1):
    buffer = np.empty(len(collection) * per_item, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer.reshape(-1, per_item) if per_item > 1 else buffer


def seam_pairs(mesh):
    """The mesh's seam edges as a set of sorted vertex pairs."""
    edges = grab_array(mesh.edges, "vertices", np.int32, 2)
    marked = grab_array(mesh.edges, "use_seam", bool)
    return {tuple(sorted(pair)) for pair in edges[marked].tolist()}


def selected_pairs(mesh):
    edges = grab_array(mesh.edges, "vertices", np.int32, 2)
    selected = grab_array(mesh.edges, "select", bool)
    return {tuple(sorted(pair)) for pair in edges[selected].tolist()}


def library_cut(mesh, **options):
    """genusmap.cut_handles on the object-mode mesh (read here with foreach_get, not through the add-on)."""
    import importlib

    package = importlib.import_module(OPTIONS.module)
    mesh.calc_loop_triangles()
    V = grab_array(mesh.vertices, "co", np.float32, 3).astype(np.float64)
    F = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
    tri_polygon = grab_array(mesh.loop_triangles, "polygon_index", np.int32)
    return package.cut_handles(V, F, tri_polygon=tri_polygon, **options)


def as_pairs(seams):
    return {tuple(sorted(pair)) for pair in np.asarray(seams).reshape(-1, 2).tolist()}


class UnionFind:
    def __init__(self, size):
        self.parent = list(range(size))

    def find(self, item):
        parent = self.parent
        while parent[item] != item:
            parent[item] = parent[parent[item]]
            item = parent[item]
        return item

    def union(self, first, second):
        first, second = self.find(first), self.find(second)
        if first != second:
            self.parent[first] = second


def cut_open_topology(mesh):
    """[(euler characteristic, boundary loops)] per component of ``mesh`` cut open along its seam edges.

    Independent of genusmap: every polygon corner starts as its own vertex; corners of the same vertex are merged
    across each edge that two polygons share and that is not a seam. A component is a disk iff it gives (1, 1).
    """
    loop_vertex = grab_array(mesh.loops, "vertex_index", np.int32)
    loop_start = grab_array(mesh.polygons, "loop_start", np.int32)
    loop_total = grab_array(mesh.polygons, "loop_total", np.int32)
    following = np.arange(len(loop_vertex)) + 1
    following[loop_start + loop_total - 1] = loop_start
    polygon_of = np.repeat(np.arange(len(loop_start)), loop_total).tolist()
    start, end, following = loop_vertex.tolist(), loop_vertex[following].tolist(), following.tolist()
    cut = seam_pairs(mesh)
    sides = {}
    for side in range(len(start)):
        sides.setdefault(tuple(sorted((start[side], end[side]))), []).append(side)

    def corner(side, vertex):  # the polygon corner of ``side``'s polygon at ``vertex``
        return side if start[side] == vertex else following[side]

    corners, polygons = UnionFind(len(start)), UnionFind(len(loop_start))
    glued, open_sides = [], []
    for key, group in sides.items():
        if len(group) == 2 and key not in cut:
            first, second = group
            glued.append(first)
            polygons.union(polygon_of[first], polygon_of[second])
            for vertex in key:
                corners.union(corner(first, vertex), corner(second, vertex))
        else:
            open_sides.extend(group)
    per_component = {}

    def component(side):
        return per_component.setdefault(polygons.find(polygon_of[side]),
                                         dict(faces=set(), vertices=set(), edges=0, open=[]))

    for side in range(len(start)):
        entry = component(side)
        entry["faces"].add(polygon_of[side])
        entry["vertices"].add(corners.find(side))
    for side in glued:
        component(side)["edges"] += 1
    for side in open_sides:
        entry = component(side)
        entry["edges"] += 1
        entry["open"].append((corners.find(side), corners.find(following[side])))
    result = []
    for entry in per_component.values():
        chi = len(entry["vertices"]) - entry["edges"] + len(entry["faces"])
        ends = sorted({vertex for pair in entry["open"] for vertex in pair})
        index = {vertex: number for number, vertex in enumerate(ends)}
        loops = UnionFind(len(ends))
        for first, second in entry["open"]:
            loops.union(index[first], index[second])
        result.append((chi, len({loops.find(number) for number in range(len(ends))})))
    return sorted(result)


def operator_stub(operator_class, **properties):
    """A stand-in instance of a registered operator class (a real one cannot be made outside a run) with every
    method and class setting of the class and its mixins, its properties' defaults (overridden by
    ``properties``) and a ``reports`` list of ``(level set, text)`` that ``report`` appends to: drives the
    operator's own code (execute, modal, draw ...) headless."""
    namespace = {}
    for klass in reversed(operator_class.__mro__):
        if klass.__module__.startswith(("bpy", "builtins")):
            continue
        namespace.update((key, value) for key, value in vars(klass).items() if not key.startswith("__"))
    stub = type(operator_class.__name__ + "Stub", (), namespace)()
    category, name = operator_class.bl_idname.split(".")
    rna = getattr(getattr(bpy.ops, category), name).get_rna_type()
    for prop in rna.properties:
        if prop.identifier != "rna_type":
            setattr(stub, prop.identifier, prop.default)
    for key, value in properties.items():
        setattr(stub, key, value)
    stub.reports = []
    stub.report = lambda level, text: stub.reports.append((set(level), text))
    return stub


class MockLayout:
    """Stands in for bpy.types.UILayout (panels cannot draw in background mode): records every label text."""

    def __init__(self, texts=None):
        self.texts = texts if texts is not None else []
        self.operators = []
        self.props = []  # (data, property name) of every prop() drawn

    def __getattr__(self, name):
        def method(*args, **kwargs):
            if "text" in kwargs:
                self.texts.append(kwargs["text"])
            if name == "operator":
                properties = types.SimpleNamespace(idname=args[0])
                self.operators.append(properties)
                return properties
            if name == "prop":
                self.props.append((args[0], args[1]))
            child = MockLayout(self.texts)
            child.operators = self.operators
            child.props = self.props
            return child
        return method


CUT_SAMPLES = ("eight", "double-torus-3-holes", "knot2")


class ObjFile:
    """The elements of an OBJ file, 0-based (what genusmap's OBJ writer produces): ``v`` (n, 3) float64 positions,
    ``vt`` (t, 2) float64 texture coordinates, ``f`` one list per face of ``(vertex, vt)`` corners (``vt`` None for a
    corner without one), ``l`` one vertex list per line element."""

    def __init__(self, v, vt, f, l):  # noqa: E741 (the OBJ element's name)
        self.v, self.vt, self.f, self.l = v, vt, f, l

    @property
    def faces(self):
        """The faces as vertex lists."""
        return [[vertex for vertex, _ in face] for face in self.f]

    def fan_triangles(self):
        """``(T, TU)``: (k, 3) int32 vertex indices and (k, 3) int32 ``vt`` indices of the faces fan-triangulated
        from their first corner (a corner without ``vt`` gets -1)."""
        fans = [(face[0], face[k], face[k + 1]) for face in self.f for k in range(1, len(face) - 1)]
        T = np.array([[vertex for vertex, _ in fan] for fan in fans], dtype=np.int32).reshape(-1, 3)
        TU = np.array([[-1 if uv is None else uv for _, uv in fan] for fan in fans], dtype=np.int32).reshape(-1, 3)
        return T, TU

    def uv_areas(self):
        """Signed 'vt' area (twice the area) of every fan triangle (``fan_triangles``)."""
        _, TU = self.fan_triangles()
        a, b, c = self.vt[TU[:, 0]], self.vt[TU[:, 1]], self.vt[TU[:, 2]]
        return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def read_obj(path):
    """The ``v``, ``vt``, ``f`` and ``l`` elements of an OBJ file as an ``ObjFile`` (1-based indices made 0-based;
    other elements are skipped). A tiny reader for checking what the command line wrote."""
    vertices, texture, faces, lines = [], [], [], []
    with open(path) as stream:
        for text in stream:
            fields = text.split()
            if not fields:
                continue
            if fields[0] == "v":
                vertices.append([float(value) for value in fields[1:4]])
            elif fields[0] == "vt":
                texture.append([float(value) for value in fields[1:3]])
            elif fields[0] == "f":
                corners = [value.split("/") for value in fields[1:]]
                faces.append([(int(c[0]) - 1, int(c[1]) - 1 if len(c) > 1 and c[1] else None) for c in corners])
            elif fields[0] == "l":
                lines.append([int(value.split("/")[0]) - 1 for value in fields[1:]])
    return ObjFile(np.array(vertices, dtype=np.float64).reshape(-1, 3),
                   np.array(texture, dtype=np.float64).reshape(-1, 2), faces, lines)


UNWRAP_SAMPLES = ("eight", "double-torus-3-holes")


def genusmap_cli_in(folder, *args, file_size_limit=None):
    """Run the command line with ``folder`` as the working directory (relative paths in ``args`` are relative to it).
    With ``file_size_limit`` (bytes), no file the run writes may grow beyond it (RLIMIT_FSIZE, as ``ulimit -f``): a
    write past it fails as on a full disk."""
    import resource

    def limit():
        if file_size_limit is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_size_limit, file_size_limit))

    environment = dict(os.environ)
    environment["GENUSMAP_BUILD"] = OPTIONS.build
    return subprocess.run(
        [os.path.join(REPO, "bin", "genusmap"), *args],
        capture_output=True, text=True, env=environment, timeout=600, cwd=folder, preexec_fn=limit,
    )


def write_torus_obj(path, rings=24, sides=12):
    """A quad torus (genus 1, rings x sides vertices and quads) as an OBJ file, for command-line tests."""
    lines = []
    for i in range(rings):
        for j in range(sides):
            u, v = 2 * np.pi * i / rings, 2 * np.pi * j / sides
            lines.append(f"v {(1 + 0.4 * np.cos(v)) * np.cos(u):.9f} {(1 + 0.4 * np.cos(v)) * np.sin(u):.9f} "
                         f"{0.4 * np.sin(v):.9f}")
    for i in range(rings):
        for j in range(sides):
            a, b = i * sides + j, ((i + 1) % rings) * sides + j
            c, d = ((i + 1) % rings) * sides + (j + 1) % sides, i * sides + (j + 1) % sides
            lines.append(f"f {a + 1} {b + 1} {c + 1} {d + 1}")
    with open(path, "w") as stream:
        stream.write("\n".join(lines) + "\n")


def stored_uv_metrics(obj, layer=None):
    """genusmap's metrics of a UV layer (default the active one) as Blender stores it (float32, per loop):
    ``(metrics, uv, positions)`` with the per-triangle-corner UVs (m, 3, 2) and the object-space positions."""
    import importlib

    api = importlib.import_module(OPTIONS.module + ".core.api")
    mesh = obj.data
    mesh.calc_loop_triangles()
    V = grab_array(mesh.vertices, "co", np.float32, 3).astype(np.float64)
    F = grab_array(mesh.loop_triangles, "vertices", np.int32, 3)
    loops = grab_array(mesh.loop_triangles, "loops", np.int32, 3)
    data = (mesh.uv_layers[layer] if layer else mesh.uv_layers.active).data
    uv = grab_array(data, "uv", np.float32, 2).astype(np.float64)[loops]
    return api.uv_metrics(V, F, uv, overlaps=False), uv, V
