# SPDX-License-Identifier: GPL-3.0-or-later
"""Errors of the command line."""


class CommandError(Exception):
    """A failure with a one-line reason for the user (printed as ``genusmap: <command>: <reason>``)."""

    exit_code = 1


class UsageError(CommandError):
    """A command line that asks for something refused before any work: a bad option value, an output that is one
    of the inputs. Exit code 2, like argparse's own usage errors."""

    exit_code = 2

    def __init__(self, message, command=None):
        super().__init__(message)
        self.command = command  # the command being parsed (None: the top level), when known
