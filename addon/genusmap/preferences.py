# SPDX-License-Identifier: GPL-3.0-or-later
"""Add-on preferences. Always registered, also when the native module failed to load (then it says why)."""

import bpy

from . import compat
from .core import api


class GENUSMAP_AddonPreferences(bpy.types.AddonPreferences):
    bl_idname = compat.ADDON_PACKAGE

    max_components_shown: bpy.props.IntProperty(
        name="Components Shown",
        description="How many components the sidebar lists per object (the rest are summarised in one line)",
        default=10,
        min=1,
        max=1000,
    )

    def draw(self, context):
        layout = self.layout
        if not api.native_available():
            box = layout.box()
            box.alert = True
            box.label(text="The genusmap native module failed to load; operators are disabled.", icon="ERROR")
            for line in (api.native_error() or "unknown reason").splitlines():
                box.label(text=line)
            box.label(text="Build it: cmake -S . -B build && cmake --build build (see bin/quickstart), "
                      "then reinstall build/genusmap-0.1.0.zip.")
            return
        layout.label(text=f"genusmap {getattr(api, '__version__', '')} — native module loaded", icon="CHECKMARK")
        layout.prop(self, "max_components_shown")
