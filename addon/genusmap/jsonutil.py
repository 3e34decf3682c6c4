# SPDX-License-Identifier: GPL-3.0-or-later
"""bpy-free helpers to turn analysis reports into plain JSON."""

import json


def to_jsonable(value):
    """Recursively convert numpy scalars/arrays, tuples and dicts into JSON-serialisable Python objects."""
    if isinstance(value, dict):
        return {str(key): to_jsonable(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(item) for item in value]
    if hasattr(value, "tolist"):  # numpy arrays and numpy scalars
        return to_jsonable(value.tolist())
    return value


def dumps(value, **kwargs):
    return json.dumps(to_jsonable(value), **kwargs)


def compact_report(report):
    """A copy of ``report`` small enough to keep in a .blend: boundary loop vertex lists become loop lengths."""
    report = to_jsonable(report)
    components = []
    for component in report.get("components", []):
        component = dict(component)
        loops = component.pop("boundary_loop_vertices", None)
        if loops is not None:
            component["boundary_loop_lengths"] = [len(loop) for loop in loops]
        components.append(component)
    report["components"] = components
    return report
