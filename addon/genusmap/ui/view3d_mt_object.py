# SPDX-License-Identifier: GPL-3.0-or-later
"""Entry in the 3D view's Object menu."""

from ..ops.analyze_topology import GENUSMAP_OT_analyze_topology


def draw(self, context):
    layout = self.layout
    layout.separator()
    layout.operator(GENUSMAP_OT_analyze_topology.bl_idname, icon="MESH_TORUS")
