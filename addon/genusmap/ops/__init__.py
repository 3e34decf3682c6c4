# SPDX-License-Identifier: GPL-3.0-or-later
"""Operators, one file per tool; ``job`` holds the plan -> compute -> apply -> report pattern they share."""
