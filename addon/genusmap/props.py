# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene-level storage of the last Analyze Topology report per object (for the sidebar)."""

import json

import bpy

from . import jsonutil


class GENUSMAP_PG_object_report(bpy.types.PropertyGroup):
    # ``name`` (inherited) is the object's name.
    report_json: bpy.props.StringProperty(
        name="Report",
        description="Last topology report of this object, as JSON",
        default="",
    )


class GENUSMAP_PG_scene(bpy.types.PropertyGroup):
    reports: bpy.props.CollectionProperty(type=GENUSMAP_PG_object_report)
    last_report_json: bpy.props.StringProperty(
        name="Last Report",
        description="JSON of the last Analyze Topology run: {object name: report}",
        default="",
    )
    use_modifiers: bpy.props.BoolProperty(
        name="Use Modifiers",
        description="Sidebar button: analyze the mesh with its modifiers applied",
        default=False,
    )
    weld: bpy.props.BoolProperty(
        name="Weld",
        description="Sidebar button: merge coincident vertices before the analysis (not written to the mesh)",
        default=False,
    )


def attach():
    bpy.types.Scene.genusmap = bpy.props.PointerProperty(type=GENUSMAP_PG_scene)


def detach():
    if hasattr(bpy.types.Scene, "genusmap"):
        del bpy.types.Scene.genusmap


def store_reports(scene, reports):
    """Store ``{object name: report dict}`` on the scene: one entry per object plus the whole run as JSON."""
    settings = scene.genusmap
    for name, report in reports.items():
        entry = settings.reports.get(name)
        if entry is None:
            entry = settings.reports.add()
            entry.name = name
        entry.report_json = json.dumps(jsonutil.compact_report(report))
    settings.last_report_json = json.dumps({name: jsonutil.compact_report(r) for name, r in reports.items()})


def stored_report(scene, name):
    """The stored report dict of object ``name``, or None."""
    settings = getattr(scene, "genusmap", None)
    entry = settings.reports.get(name) if settings is not None else None
    if entry is None or not entry.report_json:
        return None
    return json.loads(entry.report_json)
