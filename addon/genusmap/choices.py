# SPDX-License-Identifier: GPL-3.0-or-later
"""The words the add-on shows for the API's named choices (unwrap methods, cut modes, join methods, seams modes).

The names themselves are ``core.api``'s tuples (``UNWRAP_METHODS``, ``CUT_MODES``, ``JOIN_METHODS``) and
``SEAMS_MODES`` here; this module only adds a label and a description to each, and ``enum_items`` turns a tuple
into Blender ``EnumProperty`` items in the tuple's order. bpy-free, so plain Python can check that every name has
its words.
"""

from .core import api

SEAMS_MODES = ("auto", "existing", "cut")  # Unwrap: where the charts are cut (the add-on's own choice)

UNWRAP_METHOD_TEXT = {
    "auto": ("Automatic", "Free boundary, flip-free symmetric-Dirichlet refinement (lowest distortion)"),
    "tutte": ("Tutte", "Uniform weights, boundary fixed on a circle (always flip-free, more distortion)"),
    "mvc": ("Mean Value", "Floater's mean value coordinates, boundary fixed on a circle (flip-free)"),
    "harmonic": ("Harmonic", "Cotangent weights, boundary fixed on a circle"),
    "conformal": ("Conformal", "Spectral conformal map with a free boundary (the energy of Blender's Conformal, "
                  "without pins; not guaranteed flip-free)"),
    "bff": ("Boundary First", "Boundary first flattening: conformal, free boundary keeping its lengths (not "
            "guaranteed flip-free)"),
}

CUT_MODE_TEXT = {
    "lee": ("Lee", "Reeb graph of a harmonic field between far-apart seeds, cut paths smoothed by min-cut "
            "(Lee et al. 2006)"),
    "paragraph": ("Para-Graph", "Meridians (iso-contours of a harmonic field with a minimum and equal maxima at the "
                  "protrusion tips) around each handle, smoothed by min-cut (Patanè et al.)"),
}

JOIN_METHOD_TEXT = {
    "geodesic": ("Shortest Paths", "Link each boundary to the nearest one by a shortest path on the surface"),
    "parameter": ("Parameter Domain", "Para-Graph: straight cuts in a disk map of the surface, mapped back "
                  "(independent of the mesh's irregularities, usually longer)"),
}

SEAMS_MODE_TEXT = {
    "auto": ("Automatic", "Use the seams marked on the unwrapped faces if there are any, otherwise cut the handles "
             "automatically"),
    "existing": ("Existing Seams", "The marked seams define the charts; handles are cut only inside charts that are "
                 "not yet disks"),
    "cut": ("Cut Automatically", "Ignore the marked seams (they are replaced when Mark Seams is on) and cut the "
            "handles automatically"),
}

SPHERE_MODE_TEXT = {
    "conformal": ("Conformal", "Keep angles (shapes of small features); long parts get small on the sphere"),
    "area_balanced": ("Area Balanced", "Trade angles for area: every part keeps about its share of the sphere "
                      "(slower)"),
}

# Each choice tuple with its words, for the check that no name lacks them.
CHOICES = (
    (api.UNWRAP_METHODS, UNWRAP_METHOD_TEXT),
    (api.CUT_MODES, CUT_MODE_TEXT),
    (api.JOIN_METHODS, JOIN_METHOD_TEXT),
    (SEAMS_MODES, SEAMS_MODE_TEXT),
    (api.SPHERE_MODES, SPHERE_MODE_TEXT),
)


def enum_items(names, texts):
    """Blender EnumProperty items ``(NAME, label, description)`` for the choice ``names`` in their order; the
    identifier is the name in capitals (operators pass ``value.lower()`` on). A name without words in ``texts`` is
    shown with its own name (``missing_words`` lists such names, and the tests require there are none)."""
    return tuple((name.upper(), *texts.get(name, (name.replace("_", " ").title(), ""))) for name in names)


def missing_words():
    """[(name, "no label")] for API names without words here and [(name, "not an API name")] for words of names the
    API does not have: empty when this table matches the API's tuples."""
    problems = []
    for names, texts in CHOICES:
        problems += [(name, "no label") for name in names if name not in texts]
        problems += [(name, "not an API name") for name in texts if name not in names]
    return problems
