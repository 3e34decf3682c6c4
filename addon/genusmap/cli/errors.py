# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors of the command line."""


class CommandError(Exception):
    """A failure with a one-line reason for the user (printed as ``genusmap: <command>: <reason>``)."""
