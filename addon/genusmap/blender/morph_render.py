# SPDX-License-Identifier: GPL-3.0-or-later
"""Render a baked morph (``blender.morphs``) headless: one PNG per frame, with the Booleans Blender evaluates.

``setup_render`` adds a camera framing the whole morph (the world bounding box of every shape key of the morph
collection's meshes: every frame's positions are blends of them, so every frame lies inside; the Booleans only
take material away), a sun for Cycles, and sets the engine (Workbench, or Cycles on the CPU at few samples), the
resolution and PNG output. ``render_frames`` renders a frame range into ``DIR/frame_NNNN.png``.
"""

import math
import os

import bpy
import numpy as np
from mathutils import Vector

from .morphs import write_atomically

ENGINES = {"workbench": "BLENDER_WORKBENCH", "cycles": "CYCLES"}
FRAME_NAME = "frame_{:04d}.png"  # one file per frame, numbered by the frame (as the mesh sequence's PLY files)
VIEW_DIRECTION = (0.6, -1.0, 0.5)  # where the camera is, seen from the morph: front right, a little above
SUN_DIRECTION = (-0.4, -0.6, 1.0)  # where the sun shines from (Cycles): above, front left
BACKGROUND = (0.05, 0.05, 0.06)  # the world's colour where the scene has no world: dark grey, not the mesh's
MARGIN = 1.1  # the camera's distance over the one that just fits the box's corners


def morph_bounds(collection):
    """``(low, high)``: the world bounding box of every shape key's positions (the mesh's own where it has no keys)
    of the mesh objects in ``collection`` and its children. ValueError when they have no vertices."""
    boxes = []
    for obj in collection.all_objects:
        if obj.type != "MESH" or len(obj.data.vertices) == 0:
            continue
        keys = obj.data.shape_keys
        sources = [block.data for block in keys.key_blocks] if keys is not None else [obj.data.vertices]
        matrix = np.array(obj.matrix_world, dtype=np.float64)
        for data in sources:
            co = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
            data.foreach_get("co", co)
            world = co.reshape(-1, 3).astype(np.float64) @ matrix[:3, :3].T + matrix[:3, 3]
            boxes.append((world.min(axis=0), world.max(axis=0)))
    if not boxes:
        raise ValueError(f"the collection '{collection.name}' has no mesh with vertices to frame")
    return np.min([low for low, _ in boxes], axis=0), np.max([high for _, high in boxes], axis=0)


def frame_camera(camera, low, high, aspect):
    """Place the perspective ``camera`` object looking at the centre of the box (``low``, ``high``) from
    ``VIEW_DIRECTION``, world Z up, just far enough (times ``MARGIN``) for the box's eight corners to be in its view.
    ``aspect``: the image's width over its height."""
    low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    centre = 0.5 * (low + high)
    radius = max(0.5 * float(np.linalg.norm(high - low)), 1e-6)
    data = camera.data
    data.type = "PERSP"
    data.sensor_fit = "AUTO"  # the sensor spans the wider side: data.angle is the wider side's field of view
    half_wide = math.tan(0.5 * data.angle)
    half_x, half_y = (half_wide, half_wide / aspect) if aspect >= 1.0 else (half_wide * aspect, half_wide)
    direction = Vector(VIEW_DIRECTION).normalized()
    rotation = (-direction).to_track_quat("-Z", "Y")  # the camera looks down its -Z, its Y up
    axes = np.array(rotation.to_matrix(), dtype=np.float64)  # columns: the camera's x (right), y (up), z (back)
    corners = np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])
    local = (corners - centre) @ axes  # per corner: right, up, and towards the camera
    # A corner at depth (distance - towards) is in view when |right| <= depth * half_x and |up| <= depth * half_y.
    distance = MARGIN * float(np.max(np.maximum(np.abs(local[:, 0]) / half_x, np.abs(local[:, 1]) / half_y)
                                     + local[:, 2]))
    distance = max(distance, 1.5 * radius)  # never inside the box
    camera.location = Vector(centre) + distance * direction
    camera.rotation_mode = "QUATERNION"
    camera.rotation_quaternion = rotation
    data.clip_start = max(0.5 * (distance - radius), 1e-4 * distance)
    data.clip_end = 2.0 * (distance + radius)


def setup_render(scene, collection, engine="workbench", size=(640, 480), samples=16):
    """Make ``scene`` render the morph of ``collection``: a camera ``<collection> camera`` framing it (the scene's
    camera now), for Cycles a sun ``<collection> sun``; the engine (``ENGINES``: Workbench's studio light and cavity,
    or Cycles on the CPU with ``samples`` samples and no denoiser), ``size`` (width, height) at 100%, opaque RGB PNG
    output; a dark world where the scene has none. The objects are linked to the scene's own collection. ValueError
    for an unknown engine, or Cycles not in this Blender."""
    if engine not in ENGINES:
        raise ValueError(f"unknown render engine '{engine}' (one of {', '.join(ENGINES)})")
    width, height = (int(v) for v in size)
    render = scene.render
    try:  # the engines are listed at run time (Cycles is an add-on): an engine this Blender lacks is refused here
        render.engine = ENGINES[engine]
    except TypeError as error:
        raise ValueError(f"this Blender has no {engine} render engine") from error
    render.resolution_x, render.resolution_y, render.resolution_percentage = width, height, 100
    render.film_transparent = False
    render.image_settings.file_format = "PNG"
    render.image_settings.color_mode = "RGB"
    if scene.world is None:
        scene.world = bpy.data.worlds.new(f"{collection.name} world")
        scene.world.color = BACKGROUND
    camera = bpy.data.objects.new(f"{collection.name} camera", bpy.data.cameras.new(f"{collection.name} camera"))
    scene.collection.objects.link(camera)
    frame_camera(camera, *morph_bounds(collection), width / height)
    scene.camera = camera
    if engine == "workbench":
        shading = scene.display.shading
        shading.light = "STUDIO"
        shading.color_type = "SINGLE"
        shading.show_cavity = True
    else:
        scene.cycles.device = "CPU"
        scene.cycles.samples = int(samples)
        scene.cycles.use_denoising = False  # Debian's Blender may lack OpenImageDenoise; few samples show grain
        sun = bpy.data.objects.new(f"{collection.name} sun", bpy.data.lights.new(f"{collection.name} sun", "SUN"))
        sun.data.energy = 3.0
        sun.rotation_mode = "QUATERNION"
        sun.rotation_quaternion = (-Vector(SUN_DIRECTION).normalized()).to_track_quat("-Z", "Y")  # shines down -Z
        scene.collection.objects.link(sun)


def render_frames(scene, folder, frames):
    """Render each frame number of ``frames`` into ``folder``/frame_NNNN.png (the folder made if missing; a file
    of an earlier render with the same number replaced, each written under a temporary name and renamed). Returns
    a function that removes them again; RuntimeError with this run's files removed when a frame
    cannot be rendered or written. Leaves the scene at the frame it was at, and its output path at ``folder``/frame_, so
    that rendering the animation in Blender writes the same files."""
    written = []

    def remove():
        for path in written:
            if os.path.exists(path):
                os.unlink(path)

    current = scene.frame_current
    try:
        os.makedirs(folder, exist_ok=True)
        for number in frames:
            path = os.path.join(folder, FRAME_NAME.format(number))
            scene.frame_set(number)
            bpy.ops.render.render(scene=scene.name)
            write_atomically(path, lambda temporary: bpy.data.images["Render Result"].save_render(
                filepath=temporary, scene=scene), suffix=".png")
            written.append(path)
    except (RuntimeError, OSError) as error:
        remove()
        raise RuntimeError(f"cannot render the morph into '{folder}': {error}") from error
    finally:
        scene.frame_set(current)
    scene.render.filepath = os.path.join(folder, "frame_")
    return remove
