# SPDX-License-Identifier: GPL-3.0-or-later
"""Entries in the 3D view's Object menu."""

from ..ops.analyze_topology import GENUSMAP_OT_analyze_topology
from ..ops.cut_handles import GENUSMAP_OT_cut_handles
from ..ops.spherical_embedding import GENUSMAP_OT_spherical_embedding
from ..ops.unwrap import GENUSMAP_OT_unwrap


def draw(self, context):
    layout = self.layout
    layout.separator()
    layout.operator(GENUSMAP_OT_analyze_topology.bl_idname, icon="MESH_TORUS")
    layout.operator(GENUSMAP_OT_cut_handles.bl_idname, icon="MOD_EDGESPLIT")
    layout.operator(GENUSMAP_OT_unwrap.bl_idname, icon="UV")
    layout.operator(GENUSMAP_OT_spherical_embedding.bl_idname, icon="SPHERE")
