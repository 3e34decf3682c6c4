"""Renders a strip of frames of one cross-genus morph (genusmap.morph, the Booleans applied) with Blender's Workbench
engine: the frames side by side under one orthographic camera, one PNG.

usage: blender --background --factory-startup --python bench/render_morph_strip.py -- SOURCE TARGET OUT.png
       [--frames 7] [--width 1800] [--path linear|sphere]
(SOURCE and TARGET: mesh files; the build's Python package is taken from $GENUSMAP_BUILD or build/.)
"""

import argparse
import os
import pathlib
import sys

import bpy
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(os.environ.get("GENUSMAP_BUILD", ROOT / "build")) / "python"))
import genusmap  # noqa: E402


def add_frame(name, V, F, offset):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata((V + offset).tolist(), [], F.tolist())
    mesh.update()
    for polygon in mesh.polygons:
        polygon.use_smooth = False
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source")
    parser.add_argument("target")
    parser.add_argument("out")
    parser.add_argument("--frames", type=int, default=7)
    parser.add_argument("--width", type=int, default=1800)
    parser.add_argument("--path", default="linear", help="linear or sphere")
    args = parser.parse_args(argv)

    source, target = genusmap.read_mesh(args.source), genusmap.read_mesh(args.target)
    result = genusmap.morph(source, target, frames=args.frames, path=args.path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    frames = result["frames"]
    size = max(float(np.ptp(V, axis=0).max()) for V, _ in frames)
    spacing = 1.15 * size
    for k, (V, F) in enumerate(frames):
        centre = 0.5 * (V.min(axis=0) + V.max(axis=0))
        add_frame(f"frame {k}", V, F, np.array([k * spacing, 0.0, 0.0]) - centre)
        genus = result["metrics"]["frames"][k]["genus"]
        print(f"frame {k}: u = {result['times'][k]:.3f}, genus {genus}, {len(F)} faces")

    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    camera.data.type = "ORTHO"
    width = spacing * len(frames)
    camera.data.ortho_scale = width
    camera.location = (0.5 * (len(frames) - 1) * spacing, -4.0 * size, 1.2 * size)
    camera.rotation_euler = (np.radians(75.0), 0.0, 0.0)
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "SINGLE"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = args.width
    scene.render.resolution_y = max(64, int(args.width / len(frames) * 1.1))
    scene.render.film_transparent = True
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = str(pathlib.Path(args.out).resolve())
    bpy.ops.render.render(write_still=True)
    print(f"wrote {scene.render.filepath}")


main()
