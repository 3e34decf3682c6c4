# SPDX-License-Identifier: GPL-3.0-or-later
"""genusmap: topology analysis, handle cutting and unwrapping of any-genus meshes.

This file holds registration only. The numpy API (``genusmap.analyze`` ...) is re-exported from the bpy-free
``core`` so that plain Python can ``import genusmap``; every module that needs ``bpy`` is imported lazily inside
``register()``.

Two-stage registration: the add-on preferences are always registered; operators, panels and menus only when the
native module loaded. Otherwise the preferences panel shows why (``native_error()``).
"""

bl_info = {
    "name": "genusmap",
    "author": "genusmap developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Object / Mesh menu > Analyze Topology; Object / Edge / UV menu > Cut Handles; "
    "Object / UV menu > Unwrap (any genus); Object > Spherical Embedding; Object > Animation > Bake Morph; "
    "View3D > Sidebar > genusmap",
    "description": "Topology analysis (genus, boundaries, components, orientability), handle cutting (seams "
    "that open any genus into a disk), flip-free unwrapping, spherical embedding and genus-n-to-m morphing of meshes "
    "of any genus",
    "category": "Mesh",
}

from .core.api import *  # noqa: E402,F401,F403  (the public numpy API)
from .core import api as _api  # noqa: E402

__version__ = getattr(_api, "__version__", ".".join(str(part) for part in bl_info["version"]))

_registered_classes = ()
_registered_menus = ()
_registered_props = False


def _classes(native):
    """The classes to register, in registration order (unregistered in reverse)."""
    from . import preferences

    if not native:
        return (preferences.GENUSMAP_AddonPreferences,)
    from . import props
    from .ops import analyze_topology, bake_morph, cut_handles, spherical_embedding, unwrap
    from .ui import view3d_pt_genusmap

    return (
        preferences.GENUSMAP_AddonPreferences,
        props.GENUSMAP_PG_object_report,
        props.GENUSMAP_PG_scene,
        analyze_topology.GENUSMAP_OT_analyze_topology,
        cut_handles.GENUSMAP_OT_cut_handles,
        unwrap.GENUSMAP_OT_unwrap,
        spherical_embedding.GENUSMAP_OT_spherical_embedding,
        bake_morph.GENUSMAP_OT_bake_morph,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_topology,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_components,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_cut,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_unwrap,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_sphere,
        view3d_pt_genusmap.VIEW3D_PT_genusmap_morph,
    )


def _menus():
    """(menu type, draw function) pairs appended to Blender's menus."""
    import bpy
    from .ui import (view3d_mt_edit_mesh, view3d_mt_edit_mesh_edges, view3d_mt_object, view3d_mt_object_animation,
                     view3d_mt_uv_map)

    return (
        (bpy.types.VIEW3D_MT_object, view3d_mt_object.draw),
        (bpy.types.VIEW3D_MT_object_animation, view3d_mt_object_animation.draw),
        (bpy.types.VIEW3D_MT_edit_mesh, view3d_mt_edit_mesh.draw),
        (bpy.types.VIEW3D_MT_edit_mesh_edges, view3d_mt_edit_mesh_edges.draw),
        (bpy.types.VIEW3D_MT_uv_map, view3d_mt_uv_map.draw),
    )


def register():
    global _registered_classes, _registered_menus, _registered_props
    import bpy

    if _registered_classes:  # already registered (e.g. register() called twice by a script)
        return
    native = _api.native_available()
    classes = _classes(native)
    done = []
    try:
        for cls in classes:
            bpy.utils.register_class(cls)
            done.append(cls)
        if native:
            from . import props

            props.attach()
            _registered_props = True
            for menu, draw in _menus():
                menu.append(draw)
                _registered_menus += ((menu, draw),)
    except Exception:
        # Never leave a half-registered add-on behind.
        _teardown(done)
        raise
    _registered_classes = classes


def _teardown(classes):
    """Removes menus, properties and the given classes (in reverse order) - whatever register() got to."""
    global _registered_classes, _registered_menus, _registered_props
    import bpy

    for menu, draw in reversed(_registered_menus):
        menu.remove(draw)
    _registered_menus = ()
    if _registered_props:
        from . import props

        props.detach()
        _registered_props = False
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
    _registered_classes = ()


def unregister():
    _teardown(_registered_classes)
