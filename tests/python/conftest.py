import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build"))
sys.path.insert(0, str(BUILD / "python"))
sys.path.insert(0, str(ROOT / "tests"))  # shapes.py: the generated test meshes
MESHES = pathlib.Path(os.environ.get("GENUSMAP_MESHES", ROOT.parent / "shared" / "meshes"))


@pytest.fixture(scope="session")
def meshes():
    if not (MESHES / "MANIFEST.md").is_file():
        pytest.fail(f"shared meshes not found at {MESHES} (set GENUSMAP_MESHES)")
    return MESHES
