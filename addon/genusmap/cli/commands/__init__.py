# SPDX-License-Identifier: GPL-3.0-or-later
"""The command table of bin/genusmap.

A command is a module with ``NAME``, ``HELP`` (one line for the command list), ``DESCRIPTION``,
``add_arguments(parser)`` and ``run(args, out) -> exit code``. To add one (cut, unwrap, sphere, morph ...),
write the module and append it to ``COMMANDS``.
"""

from . import analyze, batch, cut, morph, sphere, unwrap

COMMANDS = (
    analyze,
    batch,
    cut,
    unwrap,
    sphere,
    morph,
)
