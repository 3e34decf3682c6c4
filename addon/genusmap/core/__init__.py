"""bpy-free core of genusmap: moves numpy arrays to and from the native module and interprets its results.

Nothing in this package imports bpy, so plain pytest covers it.
"""
