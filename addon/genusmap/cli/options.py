# SPDX-License-Identifier: GPL-3.0-or-later
"""argparse types for numeric options: the same checks (core.arrays) and ranges (core.api) as the Python API, so a
value the API would refuse is refused while the command line is parsed (exit code 2, one line naming the option)."""

import argparse

from ..core import arrays


def _checked(convert, kind, check, *bounds, **open_bounds):
    def parse(text):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not {kind}") from None
        try:
            return check("", value, *bounds, **open_bounds)
        except ValueError as error:  # "<name> must be ...": argparse puts the option's name in front itself
            raise argparse.ArgumentTypeError(str(error).strip()) from None

    parse.__name__ = kind  # argparse names the type in some messages
    return parse


def whole_number(lo, hi):
    """An argparse type: a whole number in [lo, hi]."""
    return _checked(int, "a whole number", arrays.int_option, lo, hi)


def number(lo=None, hi=None, lo_open=False, hi_open=False):
    """An argparse type: a finite number within the bounds (see ``arrays.float_option``)."""
    return _checked(float, "a number", arrays.float_option, lo, hi, lo_open=lo_open, hi_open=hi_open)
