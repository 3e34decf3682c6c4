"""Human-readable text for topology reports (info bar, sidebar, command line). No bpy."""


def _component_topology(c):
    if c["orientable"]:
        return f"genus {c['genus']}"
    return f"non-orientable, {c['crosscaps']} crosscap(s)"


def summary_line(report, name=None):
    """One line for Blender's info bar, e.g. 'Suzanne: genus 2, 0 boundary loops, 1 component, 1 repair'."""
    comps = report["components"]
    parts = []
    non_orientable = [c for c in comps if not c["orientable"]]
    if non_orientable:
        parts.append(f"genus {report['genus']} (orientable parts), {len(non_orientable)} non-orientable component(s)")
    else:
        parts.append(f"genus {report['genus']}")
    parts.append(f"{report['boundary_loops']} boundary loop(s)")
    parts.append(f"{len(comps)} component(s)")
    if report["repairs"]:
        parts.append(f"{len(report['repairs'])} kind(s) of repair")
    if report["warnings"]:
        parts.append(f"{len(report['warnings'])} warning(s)")
    text = ", ".join(parts)
    return f"{name}: {text}" if name else text


def format_report(report, name=None):
    """A multi-line table: totals, one row per component, then repairs and warnings."""
    lines = []
    if name:
        lines.append(name)
    lines.append("  " + summary_line(report))
    poly = "polygons" in report
    header = f"  {'comp':>4} {'V':>8} {'E':>8} {'F':>8} " + (f"{'polys':>8} " if poly else "")
    header += f"{'chi':>6} {'bnd':>5}  topology"
    lines.append(header)
    for c in report["components"]:
        row = f"  {c['index']:>4} {c['vertices']:>8} {c['edges']:>8} {c['faces']:>8} "
        if poly:
            row += f"{c.get('polygons', 0):>8} "
        row += f"{c['euler_characteristic']:>6} {c['boundary_loops']:>5}  {_component_topology(c)}"
        row += "" if c["closed"] else ", open"
        lines.append(row)
    for r in report["repairs"]:
        lines.append(f"  repaired: {r['message']}")
    for w in report["warnings"]:
        lines.append(f"  warning: {w['message']}")
    return "\n".join(lines)
