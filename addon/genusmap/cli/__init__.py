# SPDX-License-Identifier: GPL-3.0-or-later
"""Command line interface (bin/genusmap), run inside ``blender --background``."""
