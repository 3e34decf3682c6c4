# SPDX-License-Identifier: GPL-3.0-or-later
"""The bpy side of the add-on: moving Blender mesh data to and from numpy arrays."""
