"""Human-readable text for topology reports (info bar, sidebar, command line). No bpy."""

import numpy as np


def plural(count, word, plural=None):
    return f"{count} {word if count == 1 else (plural or word + 's')}"


def _component_topology(c):
    if c["orientable"]:
        return f"genus {c['genus']}"
    return f"non-orientable, {plural(c['crosscaps'], 'crosscap')}"


def user_counts(report):
    """(vertices, edges, faces, word for the faces) of the user's mesh: with ``polygons`` in the report (a
    ``tri_polygon`` map was given) the polygons and their edges (``polygon_edges``), else the triangles and their
    edges. ``report`` may be the whole report or one of its components."""
    if report.get("polygons") is not None and report.get("polygon_edges") is not None:
        return report["vertices"], report["polygon_edges"], report["polygons"], "polygons"
    return report["vertices"], report["edges"], report["faces"], "faces"


def topology_text(report):
    """What the surface is: 'genus 2' when every component is orientable; 'non-orientable, 2 crosscaps' when none
    is (one component; several: '2 non-orientable components, 1 + 2 crosscaps'); both parts when mixed, e.g.
    'genus 1 (1 orientable component), 1 non-orientable component (1 crosscap)'."""
    comps = report["components"]
    non_orientable = [c for c in comps if not c["orientable"]]
    if not non_orientable:
        return f"genus {report['genus']}"
    crosscaps = [int(c["crosscaps"]) for c in non_orientable]
    if len(non_orientable) == 1:
        non = f"non-orientable, {plural(crosscaps[0], 'crosscap')}"
    else:
        non = (f"{len(non_orientable)} non-orientable components, "
               f"{' + '.join(str(k) for k in crosscaps)} crosscaps")
    orientable = len(comps) - len(non_orientable)
    if orientable == 0:
        return non
    if len(non_orientable) == 1:
        non = f"1 non-orientable component ({plural(crosscaps[0], 'crosscap')})"
    return f"genus {report['genus']} ({plural(orientable, 'orientable component')}), {non}"


def summary_line(report, name=None):
    """One line for Blender's info bar, e.g. 'Suzanne: genus 2, 0 boundary loops, 1 component, 507 vertices,
    1005 edges, 500 faces, 1 kind of repair' (polygons and their edges when the report has them)."""
    comps = report["components"]
    parts = [topology_text(report)]
    parts.append(plural(report["boundary_loops"], "boundary loop"))
    parts.append(plural(len(comps), "component"))
    vertices, edges, faces, face_word = user_counts(report)
    parts.append(f"{plural(vertices, 'vertex', 'vertices')}, {plural(edges, 'edge')}, "
                 f"{plural(faces, face_word[:-1], face_word)}")
    if report["repairs"]:
        parts.append(plural(len(report["repairs"]), "kind") + " of repair")
    if report["warnings"]:
        parts.append(plural(len(report["warnings"]), "warning"))
    text = ", ".join(parts)
    return f"{name}: {text}" if name else text


REPAIRED_IN_COMPUTATION = "repaired in the computation only"
REPAIRED_IN_ANALYSIS = "repaired in the analysis only"


def report_lines(summary, result, name, details=(), repaired=REPAIRED_IN_COMPUTATION):
    """The report of one mesh as ``[(level, text)]``, for the info bar (``operator.report({level}, text)``) and the
    command line (``console_lines``): ``("INFO", summary)`` first, then ``details`` (the tool's own
    ``(level, text)`` findings), then one line per repair of ``result`` (INFO, "<name>: <repaired>: <message>") and
    per warning (WARNING, "<name>: <message>"). ``level`` is "INFO", "WARNING" or "ERROR"."""
    lines = [("INFO", summary)]
    lines.extend(details)
    for repair in result.get("repairs", []):
        lines.append(("INFO", f"{name}: {repaired}: {repair.get('message', repair)}"))
    for warning in result.get("warnings", []):
        lines.append(("WARNING", f"{name}: {warning.get('message', warning)}"))
    return lines


def analyze_report_lines(report, name):
    """The report of one analyzed mesh (``report_lines``): the summary line, what the analysis repaired (in the
    analysis only) and its warnings."""
    return report_lines(summary_line(report, name=name), report, name, repaired=REPAIRED_IN_ANALYSIS)


def console_lines(lines):
    """``report_lines``' lines as the command line prints them: the summary as it is, each other line indented
    with its level ("  warning: ...")."""
    return [text if number == 0 else f"  {level.lower()}: {text}" for number, (level, text) in enumerate(lines)]


def wrap_text(text, width=48):
    """``text`` as lines of at most ``width`` characters, broken at spaces (longer words are split), for UI labels
    that would otherwise be cut off (a Blender label shows one line and truncates the rest)."""
    import textwrap

    return textwrap.wrap(str(text), width=max(int(width), 8), break_on_hyphens=False) or [""]


def format_report(report, name=None):
    """A multi-line table: totals, one row per component, then repairs and warnings. V, E, F are the user's
    vertices, edges and faces (polygons and their edges when the report has them, with the triangles they were
    cut into in the 'tris' column); chi is the same for both."""
    lines = []
    if name:
        lines.append(name)
    lines.append("  " + summary_line(report))
    poly = user_counts(report)[3] == "polygons"
    header = f"  {'comp':>4} {'V':>8} {'E':>8} {'F':>8} " + (f"{'tris':>8} " if poly else "")
    header += f"{'chi':>6} {'bnd':>5}  topology"
    lines.append(header)
    for c in report["components"]:
        vertices, edges, faces, _ = user_counts(c)
        row = f"  {c['index']:>4} {vertices:>8} {edges:>8} {faces:>8} "
        if poly:
            row += f"{c['faces']:>8} "
        row += f"{c['euler_characteristic']:>6} {c['boundary_loops']:>5}  {_component_topology(c)}"
        row += "" if c["closed"] else ", open"
        lines.append(row)
    for r in report["repairs"]:
        lines.append(f"  repaired: {r['message']}")
    for w in report["warnings"]:
        lines.append(f"  warning: {w['message']}")
    return "\n".join(lines)


def polygon_message(text, tri_polygon):
    """``text`` (a library message naming input triangles as 'face <t>') naming the user's polygons instead:
    'polygon <tri_polygon[t]>' (the native ``polygon_wording``). ``tri_polygon`` None: unchanged."""
    from .native import module, native_available

    if tri_polygon is None or not native_available():  # without the module no library message was made
        return str(text)
    return module().polygon_wording(str(text), np.ascontiguousarray(tri_polygon, dtype=np.int32))


def polygon_findings(result, tri_polygon):
    """A copy of ``result`` whose ``repairs`` and ``warnings`` name the user's polygons (``tri_polygon`` (m,): the
    polygon of each input triangle) instead of input triangles, in their messages and examples."""
    if tri_polygon is None:
        return result
    from .native import module

    tri_polygon = np.ascontiguousarray(tri_polygon, dtype=np.int32)
    result = dict(result)
    for key in ("repairs", "warnings"):
        if result.get(key):
            result[key] = module().findings_by_polygon([dict(item) for item in result[key]], tri_polygon)
    return result
