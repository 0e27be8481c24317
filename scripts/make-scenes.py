#!/usr/bin/env python3
"""Writes the example scenes in scenes/ (deterministic; rerun after changing a design, then
normalise the JSON ones with `roadloop convert F --out F`, which writes one point per line).

oval.json         the default: an oval road, one car per interpolation mode
ring_road.json    a ring road (loop + one hole) with two cars driving round it
figure_eight.json an invalid loop that crosses itself
plaza.geojson     a GeoJSON Polygon with two holes (roadloop reads GeoJSON directly)
large_star.json   a jittered star of 100 000 vertices, for speed
"""
import json
import math
import os
import random

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes")


def ellipse(a, b, n, cx=0.0, cy=0.0, phase=0.0, ccw=True):
    pts = []
    for i in range(n):
        t = phase + 2 * math.pi * i / n
        if not ccw:
            t = -t
        pts.append([round(cx + a * math.cos(t), 6), round(cy + b * math.sin(t), 6)])
    return pts


def keyframes_on_ellipse(a, b, n, mode, duration, phase=0.0, ccw=True):
    """Keyframes at n points of an ellipse, facing along it, at the speed that covers it."""
    s = 1 if ccw else -1
    frames = []
    for i in range(n):
        t = s * (phase + 2 * math.pi * i / n)
        x, y = a * math.cos(t), b * math.sin(t)
        dx, dy = -a * math.sin(t) * s, b * math.cos(t) * s
        heading = math.degrees(math.atan2(dy, dx))
        chord = math.hypot(a * math.cos(t + s * 2 * math.pi / n) - x, b * math.sin(t + s * 2 * math.pi / n) - y)
        frames.append({"position": [round(x, 4), round(y, 4)], "heading_deg": round(heading, 4),
                       "speed": round(chord / duration, 4), "mode": mode, "duration": duration})
    return frames


def write(name, doc, compact=False):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=None if compact else 2, separators=(",", ":") if compact else None)
        f.write("\n")


def main():
    os.makedirs(HERE, exist_ok=True)
    write("oval.json", {
        "format": "roadloop-scene", "version": 1,
        "road": {"loop": ellipse(100, 60, 48)},
        "cars": [
            {"name": "red", "color": "#d03030",
             "keyframes": [
                 {"position": [-50, -30], "heading_deg": 0, "speed": 20, "mode": "linear", "duration": 2},
                 {"position": [50, -30], "heading_deg": 90, "speed": 20, "mode": "linear", "duration": 1.2},
                 {"position": [50, 30], "heading_deg": 180, "speed": 20, "mode": "linear", "duration": 2},
                 {"position": [-50, 30], "heading_deg": 270, "speed": 20, "mode": "linear", "duration": 1.2}]},
            {"name": "blue", "color": "#2f6fd8", "keyframes": keyframes_on_ellipse(72, 40, 5, "bezier", 1.5)},
            {"name": "green", "color": "#2fa84f", "keyframes": keyframes_on_ellipse(84, 48, 6, "circular", 1.25, phase=0.3)},
        ],
        "settings": {"cars_shown": 3, "preview_level": 3},
    })
    outer = ellipse(120, 70, 64)
    inner = ellipse(80, 35, 48, ccw=False)
    write("ring_road.json", {
        "format": "roadloop-scene", "version": 1,
        "road": {"loop": outer, "holes": [inner]},
        "cars": [
            {"name": "orange", "color": "#e07b1a", "keyframes": keyframes_on_ellipse(100, 52, 6, "circular", 1.5)},
            {"name": "purple", "color": "#8a3fd0", "keyframes": keyframes_on_ellipse(100, 52, 6, "bezier", 1.5, phase=math.pi, ccw=False)},
        ],
        "settings": {"cars_shown": 2, "preview_level": 3},
    })
    write("figure_eight.json", {
        "format": "roadloop-scene", "version": 1,
        "road": {"loop": [[-60, -30], [0, 0], [60, 30], [90, 0], [60, -30], [0, 0.5], [-60, 30], [-90, 0]]},
        "cars": [],
    })
    plaza = {
        "type": "Feature",
        "properties": {"name": "plaza"},
        "geometry": {"type": "Polygon", "coordinates": [
            [[0, 0], [200, 0], [200, 120], [0, 120], [0, 0]],
            [[30, 30], [30, 90], [80, 90], [80, 30], [30, 30]],
            [[120, 30], [120, 90], [170, 90], [170, 30], [120, 30]],
        ]},
    }
    with open(os.path.join(HERE, "plaza.geojson"), "w") as f:
        json.dump(plaza, f, indent=2)
        f.write("\n")
    rng = random.Random(7)
    n = 100000
    star = []
    for i in range(n):
        t = 2 * math.pi * i / n
        r = 1000 * (1 + 0.05 * math.sin(12 * t)) * rng.uniform(0.9, 1.1)
        star.append([round(r * math.cos(t), 6), round(r * math.sin(t), 6)])
    write("large_star.json", {"format": "roadloop-scene", "version": 1, "road": {"loop": star},
                              "cars": [], "settings": {"preview_level": 2}}, compact=True)


if __name__ == "__main__":
    main()
