"""The demo scene, built from nothing, baked headless, saved and previewed.

Ground, a stone with a prone perch on top, a twig with a hanging perch at
its tip, a breeze at the hover point (a Wind force field, its direction
shown by a pennant) and three dragonflies: one flies two waypoints, holds
still at the hover point facing into the breeze and lands on the stone; one
cruises (seeded zigzag) to the twig, hangs there until a fly (an animated
mesh with the role Prey) comes by, catches it and hangs on the twig again;
one crosses their paths. Saves the baked .blend and renders a strip of
preview frames with Cycles on the CPU.

    .venv/bin/python scripts/blender_demo.py --out out                       # bpy module (Blender 4.5)
    blender -b --factory-startup --python scripts/blender_demo.py -- --out out --addon-zip ZIP
    blender -b --addons bl_ext.user_default.dragonfly_flight --python scripts/blender_demo.py -- --installed

Prints "[demo] core {...}": which dragonfly_core it loaded, from which wheel.
"""

import argparse
import json
import math
import os
import sys
import time

import bpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "python_addon"))
from dragonfly_flight.scripting import exit_now  # noqa: E402  (its add-on is registered below, from the zip or here)


def enable_addon(zip_path, installed):
    """The add-on: installed from its zip the way `blender --command extension
    install-file` does it (the same handler, also in the bpy module, which has
    no command line), or already installed and enabled (--installed), or else
    from the source tree (with the dragonfly_core of sys.path). Returns its
    scripting module."""
    import importlib

    if zip_path:
        from bl_pkg import bl_extension_cli

        code = bl_extension_cli.cli_extension_handler(
            ["install-file", "--repo", "user_default", "--enable", os.path.abspath(zip_path)])
        if code != 0 or not hasattr(bpy.ops.dragonfly, "bake"):
            raise SystemExit(f"installing {zip_path} did not register the add-on (exit {code})")
    if zip_path or installed:
        if not hasattr(bpy.ops.dragonfly, "bake"):
            raise SystemExit("the dragonfly_flight extension is not enabled (blender --addons bl_ext.user_default."
                             "dragonfly_flight)")
        package = "bl_ext.user_default.dragonfly_flight"
    else:
        import dragonfly_flight

        dragonfly_flight.register()
        package = "dragonfly_flight"
    folder, wheel = importlib.import_module(package + ".core").where()
    print("[demo] core " + json.dumps({"folder": folder, "wheel": wheel, "python": "%d.%d" % sys.version_info[:2],
                                       "blender": bpy.app.version_string}))
    return importlib.import_module(package + ".scripting")


def material(name, colour, roughness=0.8):
    m = bpy.data.materials.new(name)
    if m.node_tree is None:  # Blender 4.5; 5.x materials always have nodes
        m.use_nodes = True
    bsdf = m.node_tree.nodes.get("Principled BSDF")
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    return m


def mesh_object(name, verts, faces, mat, location=(0, 0, 0)):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, [], faces)
    mesh.update()
    mesh.materials.append(mat)
    obj = bpy.data.objects.new(name, mesh)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    for polygon in mesh.polygons:
        polygon.use_smooth = True
    return obj


def ground():
    s = 8.0
    verts = [(-s, -s, 0), (s, -s, 0), (s, s, 0), (-s, s, 0)]
    return mesh_object("Ground", verts, [(0, 1, 2, 3)], material("Grass", (0.16, 0.25, 0.08), 1.0))


def stone(centre, radius):
    """A flattened, lumpy sphere; its top at centre.z + 0.6 radius."""
    rings, sides = 10, 16
    verts, faces = [], []
    for i in range(rings + 1):
        v = math.pi * i / rings
        for j in range(sides):
            u = 2 * math.pi * j / sides
            lump = 1.0 + 0.08 * math.sin(3 * u + 1.3) * math.sin(2 * v)
            verts.append((radius * lump * math.sin(v) * math.cos(u), radius * lump * math.sin(v) * math.sin(u),
                          0.6 * radius * math.cos(v)))
    for i in range(rings):
        for j in range(sides):
            a, b = i * sides + j, i * sides + (j + 1) % sides
            faces.append((a, b, b + sides, a + sides))
    return mesh_object("Stone", verts, faces, material("Stone", (0.35, 0.33, 0.3), 0.9), centre)


def twig(base, tip, radius=0.006):
    """A slanted cylinder from base to tip."""
    sides = 8
    bx, by, bz = base
    tx, ty, tz = tip
    axis = (tx - bx, ty - by, tz - bz)
    length = math.sqrt(sum(a * a for a in axis))
    ux, uy, uz = (a / length for a in axis)
    # two perpendiculars of the axis
    px, py, pz = (-uy, ux, 0.0) if abs(uz) < 0.9 else (1.0, 0.0, 0.0)
    n = math.sqrt(px * px + py * py + pz * pz)
    px, py, pz = px / n, py / n, pz / n
    qx, qy, qz = uy * pz - uz * py, uz * px - ux * pz, ux * py - uy * px
    verts = []
    for end, r in ((base, radius), (tip, 0.5 * radius)):
        for j in range(sides):
            a = 2 * math.pi * j / sides
            c, s = math.cos(a) * r, math.sin(a) * r
            verts.append((end[0] + c * px + s * qx, end[1] + c * py + s * qy, end[2] + c * pz + s * qz))
    faces = [(j, (j + 1) % sides, sides + (j + 1) % sides, sides + j) for j in range(sides)]
    faces.append(tuple(range(sides - 1, -1, -1)))
    faces.append(tuple(range(sides, 2 * sides)))
    return mesh_object("Twig", verts, faces, material("Bark", (0.22, 0.14, 0.07), 0.9))


HOVER_POINT = (2.6, 0.2, 1.0)
BREEZE = (-1.0, 0.0, 0.0)  # where the breeze blows: from +x, so the hovering dragonfly faces +x
BREEZE_SPEED = 0.5  # m/s at the hover point (Wind per strength 1 m/s)
BREEZE_RADIUS = 0.7  # m: a local wind round the hover point, clear of the perches
# The fly: still until FLY_FRAMES[0], then 0.8 m/s along a line 0.7 m in front of the twig's perch,
# across where the hanging dragonfly faces (+y, a little +x: it hangs on the twig's +y side), a little
# above it, closest at frame 409 (17 s), after it has landed (at 11 s).
FLY_FRAMES = (337, 481)
HUNT_FRAME = 401  # the preview's shot of the hunt: 2 frames before the catch (frame 403)
FLY_LINE = ((0.94, 0.83, 1.05), (5.5, -0.71, 1.05))


def breeze(scene):
    """A Wind force field round the hover point, and a pennant streaming
    downwind beside the point, so that the breeze shows in a still."""
    from mathutils import Vector

    bpy.ops.object.effector_add(type="WIND", location=HOVER_POINT)
    field = bpy.context.active_object
    field.name = "Breeze"
    field.rotation_mode = "QUATERNION"
    field.rotation_quaternion = Vector((0.0, 0.0, 1.0)).rotation_difference(Vector(BREEZE))  # Wind blows along +Z
    field.field.strength = BREEZE_SPEED
    field.field.use_max_distance = True
    field.field.distance_max = BREEZE_RADIUS
    field.field.falloff_power = 1.0
    # behind the hover point as the preview's camera sees it (render_previews), a little to the side
    x, y, z = HOVER_POINT[0] - 0.08, HOVER_POINT[1] + 0.18, HOVER_POINT[2] - 0.05
    pole = [(x - 0.002, y, z - 0.12), (x + 0.002, y, z - 0.12), (x + 0.002, y, z + 0.04), (x - 0.002, y, z + 0.04)]
    mesh_object("Pole", pole, [(0, 1, 2, 3)], material("Pole", (0.8, 0.8, 0.75), 0.6))
    d = Vector(BREEZE)
    tip = Vector((x, y, z + 0.02)) + 0.07 * d
    flag = [(x, y, z + 0.04), tuple(tip), (x, y, z)]
    mesh_object("Pennant", flag, [(0, 1, 2)], material("Pennant", (0.9, 0.3, 0.05), 0.5))


def fly(scene):
    """A fly: a small dark body, animated along FLY_LINE."""
    rings, sides, r = 6, 8, 0.005
    verts, faces = [], []
    for i in range(rings + 1):
        v = math.pi * i / rings
        for j in range(sides):
            u = 2 * math.pi * j / sides
            verts.append((1.6 * r * math.cos(v), r * math.sin(v) * math.cos(u), r * math.sin(v) * math.sin(u)))
    for i in range(rings):
        for j in range(sides):
            a, b = i * sides + j, i * sides + (j + 1) % sides
            faces.append((a, b, b + sides, a + sides))
    obj = mesh_object("Fly", verts, faces, material("Fly", (0.03, 0.03, 0.04), 0.4), FLY_LINE[0])
    obj.rotation_euler = (0.0, 0.0, math.atan2(FLY_LINE[1][1] - FLY_LINE[0][1], FLY_LINE[1][0] - FLY_LINE[0][0]))
    for frame, where in ((1, FLY_LINE[0]), (FLY_FRAMES[0], FLY_LINE[0]), (FLY_FRAMES[1], FLY_LINE[1])):
        obj.location = where
        obj.keyframe_insert("location", frame=frame)
    action = obj.animation_data.action
    bag = action.layers[0].strips[0].channelbag(obj.animation_data.action_slot)
    for curve in bag.fcurves:
        for key in curve.keyframe_points:
            key.interpolation = "LINEAR"
    return obj


def build_demo_scene(scripting):
    """The demo scene, built with the add-on's scripting module."""
    add_rig, add_point = scripting.add_rig, scripting.add_point
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 24, 1.0
    scene.frame_start, scene.frame_end = 1, 25 * 24
    # The cruise's zigzag (the seed) brings the hunter onto the twig facing
    # the fly's line whatever the pilot's control_rate (seed 7, the demo's
    # before, caught the fly only with the pilot deciding at 4 kHz or more).
    scene.dragonfly.seed = 9
    ground()
    stone((2.0, 1.0, 0.12), 0.2)  # its top at z = 0.24
    twig((3.2, -0.8, 0.0), (3.0, -0.6, 0.9))

    a = add_rig("Dragonfly", (0.0, 0.0, 1.0), heading_deg=0.0)
    add_point(a, "WAYPOINT", (1.5, -0.4, 1.2), "A.1")
    add_point(a, "HOVER", HOVER_POINT, "A.2", duration=2.0)
    add_point(a, "PERCH", (2.0, 1.0, 0.25), "A.3", style="PRONE")

    b = add_rig("Dragonfly", (-0.5, 1.5, 1.3), heading_deg=-30.0)
    b.dragonfly.cruise = True
    add_point(b, "WAYPOINT", (0.8, 1.2, 1.1), "B.1")
    add_point(b, "PERCH", (3.0, -0.6, 0.88), "B.2", style="HANGING")
    prey = fly(scene)  # B.3: hunted from the twig
    prey.name = "B.3"
    prey.dragonfly.role = "PREY"
    b.dragonfly.route.objects.link(prey)
    scene.collection.objects.unlink(prey)
    breeze(scene)

    c = add_rig("Dragonfly", (3.5, 2.0, 0.9), heading_deg=-150.0)
    add_point(c, "WAYPOINT", (1.0, -0.5, 1.0), "C.1")
    add_point(c, "WAYPOINT", (-0.5, 0.5, 1.2), "C.2")
    add_point(c, "WAYPOINT", (1.5, 2.2, 1.0), "C.3")
    return scene, (a, b, c)


def camera_and_lights(scene):
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.location = (1.4, -3.6, 1.9)
    cam.rotation_euler = (math.radians(68), 0.0, math.radians(4))
    cam.data.lens = 35
    scene.camera = cam
    sun_and_sky(scene, 3.5, (40, 10, 30), (0.55, 0.7, 0.9), 0.8)


def sun_and_sky(scene, energy, rotation_deg, sky_colour, sky_strength):
    """A sun lamp and a plain-coloured world (also scripts/render_gaits.py's)."""
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", type="SUN"))
    sun.data.energy = energy
    sun.rotation_euler = tuple(math.radians(a) for a in rotation_deg)
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("Sky")
    if world.node_tree is None:
        world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (*sky_colour, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = sky_strength
    scene.world = world


def look_at(camera, target, offset):
    """Puts the camera at target + offset, looking at target."""
    from mathutils import Vector

    target = Vector(target)
    camera.location = target + Vector(offset)
    camera.rotation_euler = (target - camera.location).to_track_quat("-Z", "Y").to_euler()


def root_position(rig):
    return (rig.matrix_world @ rig.pose.bones["root"].matrix).translation.copy()


def setup_cycles(scene, size, samples, motion_blur):
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.render.use_motion_blur = motion_blur
    scene.render.motion_blur_shutter = 0.5
    scene.render.image_settings.file_format = "PNG"


def render_shots(scene, shots, path, size, samples, motion_blur=True):
    """Renders (frame, rig, offset[, motion blur]) shots with a close-up
    camera that looks at the rig (or at what a callable gives), side by side
    into one PNG. The camera is moved after the
    .blend was saved; the saved file keeps its wide camera."""
    import numpy as np

    setup_cycles(scene, size, samples, motion_blur)
    camera = scene.camera
    lens, clip = camera.data.lens, camera.data.clip_start
    camera.data.lens, camera.data.clip_start = 50, 0.005
    tiles = []
    for frame, rig, offset, *blur in shots:
        scene.render.use_motion_blur = blur[0] if blur else motion_blur
        scene.frame_set(frame)
        look_at(camera, rig() if callable(rig) else root_position(rig), offset)
        scene.render.filepath = path + f".{frame:04d}.png"
        bpy.ops.render.render(write_still=True)
        image = bpy.data.images.load(scene.render.filepath)
        pixels = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        tiles.append(pixels.reshape(image.size[1], image.size[0], 4))
        bpy.data.images.remove(image)
        os.remove(scene.render.filepath)
    camera.data.lens, camera.data.clip_start = lens, clip
    canvas = np.concatenate(tiles, axis=1)
    strip = bpy.data.images.new(os.path.basename(path), canvas.shape[1], canvas.shape[0])
    strip.pixels.foreach_set(canvas.ravel())
    strip.filepath_raw = path
    strip.file_format = "PNG"
    strip.save()
    bpy.data.images.remove(strip)
    return path


def render_previews(scene, rigs, out, samples=32):
    """The demo at a glance, and the wings at whole frames against motion blur."""
    flier, hanger, crosser = rigs
    prey = bpy.data.objects["B.3"]

    def hunt():  # between the hunter and its fly
        return (root_position(hanger) + prey.matrix_world.translation) / 2

    preview = render_shots(scene, [
        (40, flier, (0.10, -0.22, 0.08)),     # flying to its first waypoint
        (120, flier, (0.14, -0.18, 0.06)),    # holding still at the hover point, facing into the breeze
        (330, flier, (0.12, -0.16, 0.10)),    # perched on the stone, wings at rest
        (HUNT_FRAME, hunt, (0.30, 0.11, 0.08), False),  # closing on the fly, from the side; sharp
        (596, hanger, (-0.07, 0.18, 0.03)),   # hanging from the twig again after the catch, seen along its normal
        (150, crosser, (0.10, -0.20, 0.06)),  # crossing the others' paths
    ], os.path.join(out, "demo-preview.png"), (360, 260), samples)
    frames = list(range(120, 126))  # during the hover: the body still, only the wings move
    beats = []
    for blur in (False, True):
        beats.append(render_shots(scene, [(f, flier, (0.03, -0.12, 0.04)) for f in frames],
                                  os.path.join(out, f"wing-beat-{'blur' if blur else 'frames'}.png"),
                                  (200, 150), samples, motion_blur=blur))
    return [preview] + beats


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    parser = argparse.ArgumentParser(description="Bake and preview the demo scene")
    parser.add_argument("--out", default=os.path.join(ROOT, "out"))
    parser.add_argument("--addon-zip", help="install the add-on from this zip (else from the source tree)")
    parser.add_argument("--installed", action="store_true", help="use the installed, enabled extension")
    parser.add_argument("--no-render", action="store_true")
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    scripting = enable_addon(args.addon_zip, args.installed)
    scene, rigs = build_demo_scene(scripting)
    camera_and_lights(scene)
    started = time.perf_counter()
    result = bpy.ops.dragonfly.bake()
    if result != {"FINISHED"}:
        raise SystemExit(f"the bake failed: {result}")
    print(f"[demo] baked {len(rigs)} dragonflies in {time.perf_counter() - started:.1f} s")
    blend = os.path.join(args.out, "demo_baked.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    print(f"[demo] saved {blend}")
    if not args.no_render:
        for path in render_previews(scene, rigs, args.out):
            print(f"[demo] rendered {path}")


if __name__ == "__main__":
    try:
        main()
    except SystemExit as e:
        if e.code not in (None, 0):
            print(e.code if isinstance(e.code, str) else f"exit {e.code}", file=sys.stderr)
            exit_now(1)
        raise
    except BaseException:
        import traceback

        traceback.print_exc()
        exit_now(1)
    exit_now(0)
