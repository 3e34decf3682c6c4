"""Loads the compiled module once and remembers why it failed, so the add-on can say so instead of breaking."""

import importlib

_module = None
_error = None


def _load():
    global _module, _error
    if _module is not None or _error is not None:
        return
    try:
        _module = importlib.import_module(__package__.rsplit(".", 1)[0] + "._genusmap")
    except ImportError as exc:  # missing build, wrong Python version, missing shared library
        _error = (
            f"the native module could not be loaded ({exc}). It is built for Python 3.11 on Debian/Ubuntu "
            "x86_64; build it with 'cmake -S . -B build && cmake --build build' (see the README)."
        )


def native_available():
    """True if the compiled module loaded."""
    _load()
    return _module is not None


def native_error():
    """Why the compiled module failed to load, or None."""
    _load()
    return _error


def module():
    """The compiled module; RuntimeError with the reason if it is unavailable."""
    _load()
    if _module is None:
        raise RuntimeError(f"genusmap: {_error}")
    return _module
