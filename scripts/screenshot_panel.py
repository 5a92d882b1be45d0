"""A picture of the Dragonfly sidebar from a real Blender window:
docs/images/panel.png.

    xvfb-run -a -s "-screen 0 1280x1600x24" blender --factory-startup --window-geometry 0 0 1280 1600 \
        --python-exit-code 1 --python scripts/screenshot_panel.py [-- --out docs/images/panel.png]

(`scripts/blender52.sh screenshot` runs it so in the sid chroot's Blender
5.2.) It registers the add-on from the source tree, builds a demo scene (a
rig with a route of three points, a few overrides: one in the panel, one by
script), opens the 3D view's sidebar on the Dragonfly tab, lets Blender draw
it, grabs the X screen with xwd (Blender's own screenshot operator renders
black under Xvfb) and writes the sidebar, cropped, as a PNG. It exits
non-zero if a Python traceback was printed while drawing, or if anything
else fails.
"""

import os
import struct
import subprocess
import sys
import tempfile
import traceback
import zlib

import bpy
from mathutils import Vector

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARGS = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
OUT = ARGS[ARGS.index("--out") + 1] if "--out" in ARGS else os.path.join(ROOT, "docs", "images", "panel.png")
OPEN_ALL = "--open-all" in ARGS  # every sub-panel open: to check that no label is cut off
VIEWPORT_MARGIN = 560  # px of the viewport kept left of the sidebar: the route and its preview path


class _Tee:
    """sys.stderr that also remembers: Blender prints a panel's exception
    through Python's stderr, and the run must fail on it."""

    def __init__(self, stream):
        self.stream, self.text = stream, []

    def write(self, s):
        self.text.append(s)
        return self.stream.write(s)

    def flush(self):
        self.stream.flush()

    def __getattr__(self, name):
        return getattr(self.stream, name)


stderr = _Tee(sys.stderr)
sys.stderr = stderr


def load_addon():
    sys.path.insert(0, os.path.join(ROOT, "python_addon"))
    if os.environ.get("DRAGONFLY_CORE_PATH"):
        sys.path.insert(0, os.environ["DRAGONFLY_CORE_PATH"])
    import dragonfly_flight

    dragonfly_flight.register()
    from dragonfly_flight import scripting, ui

    if OPEN_ALL:  # a panel's first state comes from its class: registered again, without DEFAULT_CLOSED
        for cls in ui.PANELS:
            bpy.utils.unregister_class(cls)
            cls.bl_options = set(getattr(cls, "bl_options", ())) - {"DEFAULT_CLOSED"}
            bpy.utils.register_class(cls)
    return scripting


def build_scene(scripting):
    for obj in list(bpy.data.objects):  # the factory cube, camera and light
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 300
    bpy.ops.mesh.primitive_plane_add(size=8.0, location=(1.5, 1.0, 0.0))  # the ground the perch stands on
    ground = bpy.context.active_object
    ground.name = "Ground"
    rig = scripting.add_rig("Dragonfly", location=(0.0, 0.0, 1.0), heading_deg=0.0)
    points = [scripting.add_point(rig, "WAYPOINT", (1.5, 0.0, 1.2), name="Point.1"),
              scripting.add_point(rig, "HOVER", (2.5, 1.0, 1.1), name="Point.2", duration=1.5),
              scripting.add_point(rig, "PERCH", (1.0, 2.0, 0.01), name="Point.3", style="PRONE")]  # on the ground
    parameters = rig.dragonfly.parameters
    parameters.override("cruise_stroke_plane_deg", 55.0)  # overridden in the panel: editable
    parameters.override("reach_radius", 0.08)
    scripted = rig.dragonfly.overrides.add()  # a scripted override: greyed, marked
    scripted.parameter, scripted.value = "bank_limit_deg", 30.0
    for other in bpy.context.view_layer.objects:
        other.select_set(other == rig)
    bpy.context.view_layer.objects.active = rig
    if bpy.ops.dragonfly.preview_path() != {"FINISHED"}:
        raise RuntimeError("Preview Path failed")
    return rig


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = max((a for a in window.screen.areas if a.type == "VIEW_3D"), key=lambda a: a.width * a.height)
    return window, area


def open_sidebar():
    window, area = view3d()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.screen.screen_full_area()  # the 3D view fills the window
    window, area = view3d()
    space = area.spaces.active
    space.show_region_ui = True
    space.shading.type = "SOLID"
    space.overlay.show_cursor = False
    view = space.region_3d  # the route from behind its start and above
    target, eye = Vector((1.4, 1.0, 0.8)), Vector((-1.2, -2.2, 2.4))
    view.view_perspective = "PERSP"
    view.view_rotation = (target - eye).to_track_quat("-Z", "Y")
    view.view_distance = 1.25 * (target - eye).length
    # The view turns about the middle of the window, which the sidebar half
    # covers: aim to the left of the route so that it lies in the strip kept.
    view.view_location = target - view.view_rotation @ Vector((0.6, 0.0, 0.0))
    return window, area


def grab_screen():
    """The X root window as an (h, w, 3) uint8 array, through xwd."""
    import numpy as np

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "screen.xwd")
        subprocess.run(["xwd", "-root", "-silent", "-out", path], check=True)
        with open(path, "rb") as f:
            data = f.read()
    header = struct.unpack(">25I", data[:100])
    header_size, width, height = header[0], header[4], header[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = header[7], header[11], header[12], header[19]
    if bits_per_pixel != 32:
        raise RuntimeError(f"xwd: {bits_per_pixel} bits per pixel, expected 32 (a 24-bit screen)")
    start = header_size + 12 * ncolors
    pixels = np.frombuffer(data, np.uint8, count=height * bytes_per_line, offset=start)
    pixels = pixels.reshape(height, bytes_per_line)[:, :width * 4].reshape(height, width, 4)
    # red mask 0xff0000: in memory B, G, R, X when the byte order is LSB first
    return pixels[:, :, [2, 1, 0]] if byte_order == 0 else pixels[:, :, [1, 2, 3]]


def write_png(path, rgb):
    """A plain 8-bit RGB PNG (no PIL in the chroot)."""
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(height))

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def crop_to_sidebar(screen, window, area):
    """The sidebar with a strip of the viewport, and down to where the
    panels end (the region's empty rest trimmed)."""
    import numpy as np

    region = next(r for r in area.regions if r.type == "UI")
    top = window.height - (region.y + region.height)  # Blender's y runs up, the screen's down
    left = max(0, region.x - VIEWPORT_MARGIN)
    picture = screen[top:top + region.height, left:region.x + region.width]
    sidebar = picture[:, -region.width:]
    background = sidebar[-2]  # the bottom row: the region's empty background
    content_rows = np.nonzero(np.abs(sidebar.astype(int) - background.astype(int)).max(axis=(1, 2)) > 8)[0]
    bottom = min(len(picture), content_rows.max() + 16) if len(content_rows) else len(picture)
    return picture[:bottom]


STATE = {"step": 0}


def step():
    try:
        STATE["step"] += 1
        if STATE["step"] == 1:
            scripting = load_addon()
            build_scene(scripting)
            bpy.context.preferences.view.ui_scale = 1.0
            open_sidebar()
            return 2.0
        window, area = view3d()
        with bpy.context.temp_override(window=window):
            bpy.ops.wm.redraw_timer(type="DRAW_WIN_SWAP", iterations=2)
        if STATE["step"] == 2:
            # a region's tab can be chosen once it has drawn its panels (it knows its tabs then)
            next(r for r in area.regions if r.type == "UI").active_panel_category = "Dragonfly"
            return 1.0
        if STATE["step"] < 4:
            return 1.0
        picture = crop_to_sidebar(grab_screen(), window, area)
        write_png(OUT, picture)
        print(f"screenshot_panel: wrote {OUT} ({picture.shape[1]} x {picture.shape[0]})")
        # The other panels, drawn once each for the check: each route point active, then nothing.
        view_layer = bpy.context.view_layer
        for obj in [o for o in view_layer.objects if o.type == "EMPTY"] + [None]:
            view_layer.objects.active = obj
            with bpy.context.temp_override(window=window):
                bpy.ops.wm.redraw_timer(type="DRAW_WIN_SWAP", iterations=1)
        failed = "Traceback (most recent call last)" in "".join(stderr.text)
        if failed:
            print("screenshot_panel: a Python traceback was printed while drawing", file=sys.__stderr__)
        finish(1 if failed else 0)
    except Exception:
        traceback.print_exc()
        finish(1)
    return None


def finish(status):
    sys.stdout.flush()
    sys.__stderr__.flush()
    os._exit(status)  # from a timer: Blender's quit operator would exit 0


bpy.app.timers.register(step, first_interval=1.0)
