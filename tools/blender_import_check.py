"""Imports baked files into Blender the way a user would and checks the imported action.

    blender -b --factory-startup --python-exit-code 1 --python tools/blender_import_check.py -- \
        out/bake/reel_character1.bvh out/bake/reel_character1.glb --fps 30 [--song-seconds 71] \
        [--render out/bake/reel_character1.png --at 12.5]

Into one empty scene it imports the BVH (File > Import > Motion Capture, taking the scene's
frame rate and length from the file) and then the glTF binary (File > Import > glTF 2.0),
prints each imported action's frame range and length in seconds, and fails when a length
differs from the BVH's frame count or from --song-seconds by more than a frame, or when the
two armatures' joints are more than a millimetre apart at any of 40 frames across the song.
With --render it renders one frame of the imported glTF with Cycles on the CPU (no GPU
needed): the character on a floor, the camera in front of it.
"""

import argparse
import builtins
import math
import sys

import bpy
from mathutils import Vector


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="blender_import_check.py")
    parser.add_argument("bvh")
    parser.add_argument("glb")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--song-seconds", type=float, default=None)
    parser.add_argument("--render", default=None, help="write a PNG of the imported glTF here")
    parser.add_argument("--at", type=float, default=10.0, help="song time of the rendered frame, seconds")
    return parser.parse_args(argv)


def empty_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


def bvh_frames(path):
    with open(path) as f:
        for line in f:
            if line.startswith("Frames:"):
                return int(line.split()[1])
    raise RuntimeError(f"{path}: no 'Frames:' line")


def report(kind, action, fps, expected_seconds, problems):
    start, end = action.frame_range
    seconds = (end - start) / fps
    print(f"{kind}: action '{action.name}', frames {start:g} to {end:g} at {fps:g} fps = {seconds:.3f} s, "
          f"{len(action.fcurves)} curves")
    for what, value in expected_seconds.items():
        if value is not None and abs(seconds - value) > 1.0 / fps + 1e-6:
            problems.append(f"{kind}: {seconds:.3f} s, but {what} is {value:.3f} s")


def allow_old_open_modes():
    """Debian's Blender 3.4 runs on the system's Python 3.11, where the bundled BVH importer's
    `open(path, 'rU')` fails for every file ("invalid mode: 'rU'"); Blender's own builds carry
    Python 3.10 and are not affected. Give the importer an `open` that drops the old 'U'."""
    from io_anim_bvh import import_bvh

    def open_without_u(path, mode="r", *rest, **options):
        return builtins.open(path, mode.replace("U", ""), *rest, **options)

    if sys.version_info >= (3, 11):
        import_bvh.open = open_without_u
        print("note: patched the BVH importer's open(..., 'rU') for Python 3.11")


def check_bvh(scene, args, problems):
    allow_old_open_modes()
    bpy.ops.import_anim.bvh(filepath=args.bvh, update_scene_fps=True, update_scene_duration=True)
    armature = next(o for o in scene.objects if o.type == "ARMATURE")
    fps = scene.render.fps / scene.render.fps_base
    frames = bvh_frames(args.bvh)
    print(f"BVH: {len(armature.data.bones)} bones, scene frames {scene.frame_start} to {scene.frame_end}")
    report("BVH", armature.animation_data.action, fps,
           {"the file's frames": (frames - 1) / fps, "the song": args.song_seconds}, problems)
    return armature


def allow_old_numpy_aliases():
    """Debian's Blender 3.4 uses the system's NumPy (1.24, package python3-numpy), which has
    dropped the `np.bool` alias the bundled glTF importer still uses; Blender's own builds
    carry an older NumPy. Put the aliases back."""
    import numpy

    for name, kind in (("bool", bool), ("int", int), ("float", float), ("object", object)):
        if name not in numpy.__dict__:
            setattr(numpy, name, kind)
            print(f"note: restored numpy.{name} for the glTF importer")


def check_glb(scene, args, problems):
    allow_old_numpy_aliases()
    before = set(scene.objects)
    bpy.ops.import_scene.gltf(filepath=args.glb)
    new = [o for o in scene.objects if o not in before]
    armature = next(o for o in new if o.type == "ARMATURE")
    meshes = [o for o in new if o.type == "MESH"]
    print(f"glTF: {len(armature.data.bones)} bones, {len(meshes)} mesh(es), "
          f"{sum(len(m.data.vertices) for m in meshes)} vertices")
    report("glTF", armature.animation_data.action, args.fps, {"the song": args.song_seconds}, problems)
    return armature, meshes


def joint_positions(scene, armature, frame):
    scene.frame_set(frame)
    return {b.name: armature.matrix_world @ b.head for b in armature.pose.bones}


def compare_poses(scene, bvh, glb, args, problems):
    """Both files hold the same dance: every joint at the same place in Blender's world.
    The BVH's first frame is Blender frame 1, the glTF's time 0 is frame 0."""
    frames = bvh_frames(args.bvh)
    worst = (0.0, None, None)
    for index in range(0, frames, max(1, frames // 40)):
        from_bvh = joint_positions(scene, bvh, index + 1)
        from_glb = joint_positions(scene, glb, index)
        for name, position in from_glb.items():
            distance = (position - from_bvh[name]).length
            if distance > worst[0]:
                worst = (distance, name, index)
    print(f"poses: the two imports differ by at most {worst[0] * 1000:.3f} mm "
          f"({worst[1]}, frame {worst[2]}) over {len(range(0, frames, max(1, frames // 40)))} frames")
    if worst[0] > 1e-3:
        problems.append(f"the BVH and glTF poses differ by {worst[0]:.4f} m")


def render(scene, armature, meshes, args):
    """One frame with Cycles on the CPU: a floor, a sun, a camera in front of the pelvis."""
    scene.frame_set(round(args.at * args.fps))
    pelvis = armature.matrix_world @ armature.pose.bones["Pelvis"].head
    lowest = min((m.matrix_world @ Vector(c)).z for m in meshes for c in m.bound_box)
    print(f"render: frame {scene.frame_current}, pelvis at {tuple(round(x, 3) for x in pelvis)}, "
          f"mesh bounding box from z = {lowest:.3f} m")
    bpy.ops.mesh.primitive_plane_add(size=12, location=(0, 0, 0))
    floor = bpy.context.object
    floor_material = bpy.data.materials.new("Floor")
    floor_material.diffuse_color = (0.45, 0.3, 0.2, 1)
    floor_material.use_nodes = True
    floor_material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.45, 0.3, 0.2, 1)
    floor.data.materials.append(floor_material)
    bpy.ops.object.light_add(type="SUN", rotation=(math.radians(50), 0, math.radians(30)))
    bpy.context.object.data.energy = 3
    world = bpy.data.worlds.new("World")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.06, 0.08, 1)
    scene.world = world
    # In front of the dancer (glTF +Z, its front, is Blender's -Y), a little above the pelvis.
    bpy.ops.object.camera_add(location=(pelvis.x + 0.8, pelvis.y - 4.2, pelvis.z + 0.5),
                              rotation=(math.radians(84), 0, math.radians(11)))
    scene.camera = bpy.context.object
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 24
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 640, 480
    scene.render.filepath = args.render
    bpy.ops.render.render(write_still=True)
    print(f"render: wrote {args.render}")


def main():
    args = parse_args()
    problems = []
    scene = empty_scene()
    bvh = check_bvh(scene, args, problems)
    glb, meshes = check_glb(scene, args, problems)
    compare_poses(scene, bvh, glb, args, problems)
    if args.render:
        render(scene, glb, meshes, args)
    if problems:
        raise SystemExit("FAILED: " + "; ".join(problems))
    print("OK: both files import, their actions last as long as the song and hold the same poses")


main()
