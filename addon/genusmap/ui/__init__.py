# SPDX-License-Identifier: GPL-3.0-or-later
"""User interface, one file per menu/panel it extends."""
