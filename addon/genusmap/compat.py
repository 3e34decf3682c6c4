# SPDX-License-Identifier: GPL-3.0-or-later
"""Every Blender-version difference lives here (compare ``bpy.app.version`` tuples, nowhere else).

Also the one place that knows the add-on's own module name (``__package__`` of this top-level module): "genusmap"
as a 3.x add-on, "bl_ext.<repository>.genusmap" as a 4.2+ extension.
"""

import bpy

ADDON_PACKAGE = __package__

BLENDER_VERSION = tuple(bpy.app.version)

# Blender 4.1 computes loop triangles lazily on access; before that they must be computed explicitly.
LOOP_TRIANGLES_NEED_CALC = BLENDER_VERSION < (4, 1, 0)

# Blender 4.2 introduced extensions (blender_manifest.toml); bl_info is ignored there.
IS_EXTENSION = ADDON_PACKAGE.startswith("bl_ext.")


def ensure_loop_triangles(mesh):
    """Make ``mesh.loop_triangles`` valid. Only computes a runtime cache: mesh data is not changed."""
    if LOOP_TRIANGLES_NEED_CALC:
        mesh.calc_loop_triangles()


def addon_preferences(context):
    """This add-on's AddonPreferences, or None if the add-on is not enabled (e.g. when used by bin/genusmap)."""
    addon = context.preferences.addons.get(ADDON_PACKAGE)
    return addon.preferences if addon is not None else None
