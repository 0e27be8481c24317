#!/usr/bin/env python3
"""roadloop-view in a real window: run under xvfb-run, driven by xdotool (SPEC section 6).

usage: window_test.py ROADLOOP_VIEW SOURCE_DIR [KEEP_DIR]

Copies scenes/oval.json to a temporary folder, opens it, presses every key of SPEC section 6,
drags, inserts and deletes vertices, undoes, saves with `s` after each step and checks the
saved file; takes screenshots with F12 and checks their pixels (road grey, each shown car's
colour, the red of a crossing); quits with Ctrl+Q through the "Save changes?" question.
Exits 77 (skipped) when xvfb-run or xdotool is missing. Run it through window_test.sh, which
starts the X server. KEEP_DIR (optional) receives the screenshots and the last saved file.
"""

import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def read_png(path):
    """(width, height, rows of RGBA tuples' bytes) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 4
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            check(depth == 8 and colour in (2, 6), f"{path}: unexpected PNG type {depth}/{colour}")
            channels = 4 if colour == 6 else 3
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1 : i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = previous[x]
            c = previous[x - channels] if x >= channels else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def count_near(png, rgb, tolerance):
    width, _, channels, rows = png
    n = 0
    for row in rows:
        for x in range(0, width * channels, channels):
            if (
                abs(row[x] - rgb[0]) <= tolerance
                and abs(row[x + 1] - rgb[1]) <= tolerance
                and abs(row[x + 2] - rgb[2]) <= tolerance
            ):
                n += 1
    return n


def hex_rgb(text):
    return tuple(int(text[i : i + 2], 16) for i in (1, 3, 5))


class Viewer:
    def __init__(self, exe, scene_path, workdir):
        self.workdir = workdir
        self.scene_path = scene_path
        self.log = open(os.path.join(workdir, "viewer.log"), "w+")
        env = dict(os.environ, ROADLOOP_VIEW_SCREENSHOT_DIR=workdir)
        self.proc = subprocess.Popen(
            [exe, scene_path], cwd=workdir, env=env, stdout=self.log, stderr=subprocess.STDOUT, text=True
        )
        out = self.xdo("search", "--sync", "--onlyvisible", "--name", "roadloop", timeout=30)
        self.window = out.split()[0]
        geometry = self.xdo("getwindowgeometry", self.window)
        m = re.search(r"Position: (-?\d+),(-?\d+).*Geometry: (\d+)x(\d+)", geometry, re.S)
        check(m is not None, f"cannot read the window geometry: {geometry!r}")
        self.x, self.y, self.width, self.height = map(int, m.groups())
        time.sleep(1.0)
        # Keyboard focus: XTEST keys go to the focused window; put the pointer over it too.
        self.move(self.width // 2, self.height - 40)
        self.xdo("windowfocus", "--sync", self.window)
        # The viewer writes the first free screenshot number: count those of earlier viewers.
        self.shots = sum(1 for f in os.listdir(workdir) if f.startswith("roadloop-view-screenshot-"))
        self.camera = None

    def xdo(self, *args, timeout=10):
        r = subprocess.run(["xdotool", *args], capture_output=True, text=True, timeout=timeout)
        check(r.returncode == 0, f"xdotool {' '.join(args)} failed: {r.stderr.strip()}")
        return r.stdout

    def alive(self):
        return self.proc.poll() is None

    def key(self, *keys, pause=0.25):
        check(self.alive(), f"roadloop-view exited early: {self.output()}")
        for k in keys:
            self.xdo("key", "--delay", "40", k)
            time.sleep(pause)

    def move(self, px, py):
        self.xdo("mousemove", str(self.x + int(round(px))), str(self.y + int(round(py))))
        time.sleep(0.05)

    def drag(self, start, end, steps=8):
        self.move(*start)
        time.sleep(0.15)
        self.xdo("mousedown", "1")
        time.sleep(0.15)
        for s in range(1, steps + 1):
            f = s / steps
            self.move(start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1]))
        time.sleep(0.15)
        self.xdo("mouseup", "1")
        time.sleep(0.3)

    def click(self, at):
        self.move(*at)
        time.sleep(0.15)
        self.xdo("click", "1")
        time.sleep(0.3)

    def output(self):
        self.log.flush()
        with open(self.log.name) as f:
            return f.read()

    def screenshot(self):
        """Presses F12 and returns the decoded PNG; reads the camera from the viewer's line."""
        name = f"roadloop-view-screenshot-{self.shots}.png"
        self.shots += 1
        path = os.path.join(self.workdir, name)
        self.key("F12", pause=0.1)
        deadline = time.time() + 10
        while time.time() < deadline and name not in self.output():
            time.sleep(0.1)
        check(os.path.exists(path), f"F12 wrote no {name}: {self.output()}")
        m = re.findall(
            r"camera centre (\S+) (\S+), (\S+) units per pixel, (\d+)x(\d+)", self.output()
        )
        check(m, f"no camera line: {self.output()}")
        cx, cy, upp, w, h = m[-1]
        self.camera = (float(cx), float(cy), float(upp), int(w), int(h))
        return read_png(path), path

    def to_window(self, world):
        """Window coordinates of a world point (framebuffer pixels = window pixels here)."""
        cx, cy, upp, w, h = self.camera
        return (0.5 * w + (world[0] - cx) / upp, 0.5 * h - (world[1] - cy) / upp)

    def to_world(self, pixel):
        cx, cy, upp, w, h = self.camera
        return (cx + (pixel[0] - 0.5 * w) * upp, cy - (pixel[1] - 0.5 * h) * upp)

    def saved(self):
        """Presses s and returns the saved file's JSON."""
        before = os.path.getmtime(self.scene_path) if os.path.exists(self.scene_path) else 0
        self.key("s", pause=0.3)
        deadline = time.time() + 5
        while time.time() < deadline and os.path.getmtime(self.scene_path) == before:
            time.sleep(0.1)
        with open(self.scene_path) as f:
            return json.load(f)


def modes(scene):
    return {k.get("mode", "linear") for car in scene["cars"] for k in car["keyframes"]}


def keyframe_counts(scene):
    return [len(car["keyframes"]) for car in scene["cars"]]


def main():
    if len(sys.argv) < 3:
        print("usage: window_test.py ROADLOOP_VIEW SOURCE_DIR [KEEP_DIR]", file=sys.stderr)
        return 2
    exe, source = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    keep = sys.argv[3] if len(sys.argv) > 3 else None
    if shutil.which("xdotool") is None or not os.environ.get("DISPLAY"):
        print("SKIP: needs xdotool and an X display (run through window_test.sh)")
        return SKIP
    workdir = tempfile.mkdtemp(prefix="roadloop-view-test-")
    scene_path = os.path.join(workdir, "oval.json")
    shutil.copyfile(os.path.join(source, "scenes", "oval.json"), scene_path)
    original = json.load(open(scene_path))
    loop0 = [tuple(p) for p in original["road"]["loop"]]
    n0 = len(loop0)
    try:
        viewer = Viewer(exe, scene_path, workdir)
    except Exception:
        shutil.rmtree(workdir, ignore_errors=True)
        raise
    try:
        png, path = viewer.screenshot()
        print(f"screenshot {path}: {png[0]}x{png[1]}")
        check(count_near(png, (0x9A, 0x9A, 0x9A), 4) > 5000, "no road grey in the first screenshot")
        for car in original["cars"][: original.get("settings", {}).get("cars_shown", 99)]:
            check(count_near(png, hex_rgb(car["color"]), 24) > 30, f"no car colour {car['color']}")

        # 3 4 5 6: keyframes per car; h: back to the scene as loaded.
        viewer.key("6")
        s = viewer.saved()
        check(keyframe_counts(s) == [6] * len(s["cars"]), f"after 6: {keyframe_counts(s)}")
        viewer.key("h")
        s = viewer.saved()
        check(keyframe_counts(s) == keyframe_counts(original), f"after h: {keyframe_counts(s)}")
        check(s["road"] == original["road"] and s["cars"] == original["cars"], "h did not reset")
        for n in (3, 5, 4):
            viewer.key(str(n))
            s = viewer.saved()
            check(keyframe_counts(s) == [n] * len(s["cars"]), f"after {n}: {keyframe_counts(s)}")

        # 0 1 2: the mode of every keyframe (nothing selected).
        for k, name in (("0", "linear"), ("2", "circular"), ("1", "bezier")):
            viewer.key(k)
            s = viewer.saved()
            check(modes(s) == {name}, f"after {k}: modes {modes(s)}")

        # Shift+1..6: cars shown (more cars than the scene has are added).
        for n in (1, 2, 6, 3):
            viewer.key(f"shift+{n}")
            s = viewer.saved()
            check(s["settings"]["cars_shown"] == n, f"after Shift+{n}: {s['settings']}")
            check(len(s["cars"]) >= n, f"after Shift+{n}: {len(s['cars'])} cars")

        # space: start and stop; the extra keys must not break anything.
        viewer.key("space")
        time.sleep(0.7)
        viewer.key("space", "p", "p", "bracketright", "bracketleft", "c", "c", "F1", "F1", "Escape")
        check(viewer.alive(), f"roadloop-view died: {viewer.output()}")

        # r: road editor on. Drag vertex 0 outwards.
        viewer.key("r")
        png, _ = viewer.screenshot()
        v0 = viewer.to_window(loop0[0])
        viewer.drag(v0, (v0[0] + 25, v0[1] - 15))
        s = viewer.saved()
        loop = [tuple(p) for p in s["road"]["loop"]]
        check(len(loop) == n0, f"drag changed the vertex count to {len(loop)}")
        check(loop[0][0] > loop0[0][0] + 2 and loop[0][1] > loop0[0][1] + 1, f"vertex 0 at {loop[0]}")
        check(loop[1:] == loop0[1:], "the drag moved other vertices")

        # Click the middle of edge 10: one more vertex, between 10 and 11.
        a, b = loop0[10], loop0[11]
        mid = viewer.to_window(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
        viewer.click(mid)
        s = viewer.saved()
        loop = [tuple(p) for p in s["road"]["loop"]]
        check(len(loop) == n0 + 1, f"edge click: {len(loop)} vertices, wanted {n0 + 1}")
        check(loop[12] == loop0[11], "the new vertex is not after vertex 10")

        # Drag vertex 36 (old numbering; 37 now) off the window: deleted.
        v36 = viewer.to_window(loop0[36])
        viewer.drag(v36, (viewer.width + 60, viewer.height + 40))
        s = viewer.saved()
        loop = [tuple(p) for p in s["road"]["loop"]]
        check(len(loop) == n0, f"drag off the window: {len(loop)} vertices, wanted {n0}")
        check(loop0[36] not in loop, "vertex 36 is still there")

        # Ctrl+Z undoes the deletion; Ctrl+Shift+Z redoes it, Ctrl+Z again.
        viewer.key("ctrl+z", "ctrl+shift+z", "ctrl+z")
        s = viewer.saved()
        loop = [tuple(p) for p in s["road"]["loop"]]
        check(len(loop) == n0 + 1 and loop0[36] in loop, f"undo: {len(loop)} vertices")

        # A crossing: drag vertex 12 (top) below the bottom of the loop; red is drawn.
        top = viewer.to_window(loop0[12])
        bottom = viewer.to_window((loop0[12][0], loop0[36][1] - 12))
        viewer.drag(top, bottom)
        png, path = viewer.screenshot()
        print(f"screenshot {path} (crossing)")
        check(count_near(png, (0xE0, 0x20, 0x1A), 30) > 20, "the crossing is not drawn in red")
        viewer.key("ctrl+z")

        # l: read the file again (changed behind the viewer's back).
        external = json.load(open(scene_path))
        external["settings"]["cars_shown"] = 2
        external["cars"][0]["keyframes"][0]["speed"] = 7.5
        with open(scene_path, "w") as f:
            json.dump(external, f)
        viewer.key("l")
        s = viewer.saved()
        check(s["settings"]["cars_shown"] == 2, f"l did not load: {s['settings']}")
        check(s["cars"][0]["keyframes"][0]["speed"] == 7.5, "l did not load the speed")

        viewer.key("r")  # road locked again
        png, path = viewer.screenshot()
        print(f"screenshot {path} (after load)")
        check(count_near(png, (0x9A, 0x9A, 0x9A), 4) > 5000, "no road grey after load")
        for car in s["cars"][:2]:
            check(count_near(png, hex_rgb(car["color"]), 24) > 30, f"no car colour {car['color']}")

        # Road editor off: click the red car at its keyframe 0, drag its keyframe 1, turn it with
        # the heading dot, and 2 sets that keyframe's mode only.
        car = s["cars"][0]
        k0, k1 = car["keyframes"][0], car["keyframes"][1]
        viewer.click(viewer.to_window(k0["position"]))
        p1 = viewer.to_window(k1["position"])
        target = (p1[0] + 30, p1[1] + 20)
        viewer.drag(p1, target)
        s = viewer.saved()
        moved = s["cars"][0]["keyframes"][1]["position"]
        want = viewer.to_world(target)
        check(
            math.dist(moved, want) < 2 * viewer.camera[2],
            f"keyframe 1 at {moved}, wanted about {want}",
        )
        check(s["cars"][0]["keyframes"][0] == k0, "keyframe 0 moved instead")
        road = s["road"]["loop"]
        xs, ys = [p[0] for p in road], [p[1] for p in road]
        length = 0.03 * math.hypot(max(xs) - min(xs), max(ys) - min(ys))
        h = s["cars"][0]["keyframes"][1]["heading_deg"]
        tip = (moved[0] + 1.2 * length * math.cos(math.radians(h)), moved[1] + 1.2 * length * math.sin(math.radians(h)))
        turned = (moved[0] + 1.2 * length * math.cos(math.radians(h + 90)), moved[1] + 1.2 * length * math.sin(math.radians(h + 90)))
        viewer.drag(viewer.to_window(tip), viewer.to_window(turned))
        s = viewer.saved()
        h2 = s["cars"][0]["keyframes"][1]["heading_deg"]
        turn = (h2 - h - 90 + 180) % 360 - 180
        check(abs(turn) < 3, f"heading {h} -> {h2}, wanted a quarter turn left")
        viewer.key("2")
        s = viewer.saved()
        check(s["cars"][0]["keyframes"][1]["mode"] == "circular", "2 did not set keyframe 1's mode")
        others = {k["mode"] for c in s["cars"] for k in c["keyframes"]} - {"circular"}
        check(others == {"bezier"}, f"2 changed other keyframes too: {modes(s)}")
        png, path = viewer.screenshot()
        print(f"screenshot {path} (car selected)")
        viewer.key("Escape", "0")
        s = viewer.saved()
        check(modes(s) == {"linear"}, f"0 after Esc: {modes(s)}")

        # Quit with unsaved changes: Ctrl+Q asks; Esc cancels; Ctrl+Q then S saves and quits.
        viewer.key("5")
        viewer.key("ctrl+q", pause=0.5)
        check(viewer.alive(), "quit without asking about unsaved changes")
        viewer.key("Escape", pause=0.5)
        check(viewer.alive(), "Esc in the question quit")
        viewer.key("ctrl+q", pause=0.5)
        viewer.key("s", pause=0.2)
        try:
            code = viewer.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            raise Failure("roadloop-view did not quit after Save")
        check(code == 0, f"roadloop-view exited {code}: {viewer.output()}")
        s = json.load(open(scene_path))
        check(keyframe_counts(s) == [5] * len(s["cars"]), f"quit-save: {keyframe_counts(s)}")
        viewer.log.close()

        # Autosave (SPEC section 10): an edit reaches .oval.json.autosave within 10 s; a kill
        # loses nothing; the next open offers it (keys wait for the answer); R restores it.
        autosave = os.path.join(workdir, ".oval.json.autosave")
        check(not os.path.exists(autosave), "an autosave was left after saving and quitting")
        viewer = Viewer(exe, scene_path, workdir)
        viewer.key("6")
        deadline = time.time() + 10.5
        while time.time() < deadline and not os.path.exists(autosave):
            time.sleep(0.2)
        check(os.path.exists(autosave), "no autosave within 10 s of an edit")
        auto = json.load(open(autosave))
        check(keyframe_counts(auto) == [6] * len(auto["cars"]), f"autosave: {keyframe_counts(auto)}")
        viewer.proc.kill()  # SIGKILL: no chance to clean up
        viewer.proc.wait()
        check(keyframe_counts(json.load(open(scene_path))) == [5] * len(s["cars"]), "file changed")
        viewer.log.close()
        viewer = Viewer(exe, scene_path, workdir)
        png, path = viewer.screenshot()
        print(f"screenshot {path} (autosave offered)")
        viewer.key("3")  # ignored while the question is open
        viewer.key("r")
        s = viewer.saved()
        check(keyframe_counts(s) == [6] * len(s["cars"]), f"restored: {keyframe_counts(s)}")
        check(not os.path.exists(autosave), "the autosave is still there after saving")
        viewer.key("ctrl+q", pause=0.5)
        code = viewer.proc.wait(timeout=10)
        check(code == 0, f"roadloop-view exited {code}")
        viewer.log.close()

        # GeoJSON stays GeoJSON: Shift+2 adds a car to the plaza; s writes the same Feature with
        # the cars in its roadloop member; l reads it back.
        plaza = os.path.join(workdir, "plaza.geojson")
        shutil.copyfile(os.path.join(source, "scenes", "plaza.geojson"), plaza)
        before = json.load(open(plaza))
        viewer = Viewer(exe, plaza, workdir)
        viewer.scene_path = plaza
        viewer.key("shift+2")
        g = viewer.saved()
        check(g.get("type") == "Feature", f"plaza saved as {g.get('type', g.get('format'))}")
        check(g["properties"] == before["properties"], "properties changed")
        check(g["geometry"]["coordinates"] == before["geometry"]["coordinates"], "road changed")
        check(len(g["roadloop"]["cars"]) == 2, f"cars: {len(g['roadloop']['cars'])}")
        viewer.key("l")
        png, path = viewer.screenshot()
        check("cannot load" not in viewer.output(), f"l failed: {viewer.output()}")
        check(count_near(png, (0x9A, 0x9A, 0x9A), 4) > 5000, "no road grey after l on GeoJSON")
        viewer.key("ctrl+q", pause=0.5)
        code = viewer.proc.wait(timeout=10)
        check(code == 0, f"roadloop-view exited {code}")
        print("roadloop-view window test: all checks passed")
        return 0
    except Failure as e:
        print(f"FAIL: {e}", file=sys.stderr)
        print(viewer.output(), file=sys.stderr)
        return 1
    finally:
        if viewer.alive():
            viewer.proc.kill()
            viewer.proc.wait()
        if keep:
            os.makedirs(keep, exist_ok=True)
            for name in os.listdir(workdir):
                shutil.copy(os.path.join(workdir, name), keep)
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
