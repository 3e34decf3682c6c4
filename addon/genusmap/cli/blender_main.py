# SPDX-License-Identifier: GPL-3.0-or-later
"""Blender-side entry point of bin/genusmap (run by ``blender --background --python THIS -- ARGS``).

It is run as a script from the source tree, so it only finds and imports the genusmap package, then hands over to
``genusmap.cli.main``. The package comes from ``${GENUSMAP_BUILD:-<repo>/build}/python`` (which holds the native
module); if there is no build, the source tree's package is used so that ``--help`` still works and commands say
"build first".
"""

import os
import sys


def _package_parent():
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    build = os.environ.get("GENUSMAP_BUILD") or os.path.join(repo, "build")
    built = os.path.join(build, "python")
    if os.path.isfile(os.path.join(built, "genusmap", "__init__.py")):
        return built, None
    return os.path.join(repo, "addon"), build


def _bootstrap():
    parent, missing_build = _package_parent()
    sys.path.insert(0, parent)
    if missing_build is not None:
        os.environ["GENUSMAP_MISSING_BUILD"] = missing_build
    try:
        import genusmap.cli.main as cli_main
    except Exception as error:  # noqa: BLE001 (report any import failure as a one-line reason)
        hint = ""
        if missing_build is not None:
            hint = (f"; no build at {missing_build}: build first: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "
                    "-DPython3_EXECUTABLE=/usr/bin/python3 && cmake --build build -j2 (or run bin/quickstart)")
        sys.stderr.write(f"genusmap: cannot import the genusmap package from {parent}: {error}{hint}\n")
        sys.exit(2)
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(cli_main.main(argv))


_bootstrap()
