# SPDX-License-Identifier: GPL-3.0-or-later
"""Entries in the 3D view's UV menu (edit mode, U), next to Blender's own unwrap operators."""

from ..ops.cut_handles import GENUSMAP_OT_cut_handles
from ..ops.unwrap import GENUSMAP_OT_unwrap


def draw(self, context):
    layout = self.layout
    layout.separator()
    layout.operator(GENUSMAP_OT_unwrap.bl_idname, icon="UV")
    layout.operator(GENUSMAP_OT_cut_handles.bl_idname, icon="MOD_EDGESPLIT")
