"""The one place the genusmap version is written (CMake reads it too)."""

__version__ = "0.1.0"
