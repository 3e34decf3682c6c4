# SPDX-License-Identifier: GPL-3.0-or-later
"""Entry in the 3D view's UV menu (edit mode, U)."""

from ..ops.cut_handles import GENUSMAP_OT_cut_handles


def draw(self, context):
    layout = self.layout
    layout.separator()
    layout.operator(GENUSMAP_OT_cut_handles.bl_idname, icon="MOD_EDGESPLIT")
