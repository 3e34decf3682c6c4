# SPDX-License-Identifier: GPL-3.0-or-later
"""Entry in the 3D view's Object > Animation menu (with Bake Action): Bake Morph."""

from ..ops.bake_morph import GENUSMAP_OT_bake_morph


def draw(self, context):
    layout = self.layout
    layout.separator()
    layout.operator(GENUSMAP_OT_bake_morph.bl_idname, icon="SHAPEKEY_DATA")
