#!/usr/bin/env python3
"""Writes the hand-made seed inputs of fuzz/check_fuzz.cpp (fuzz/corpus/check/hand_*).

Each seed spells out a scene in the harness's byte layout (see makeScene() there): the
encoders below mirror its decoders, so a seed says what it holds. Usage:
    fuzz/check_seeds.py [DIR]    (default fuzz/corpus/check)
"""
import math
import os
import struct
import sys

RATES = [60.0, 1.0, 2.0, 4.0, 8.0, 0.5, 10.0, 1e4, 0.1, 3.0, 7.5, 1e-300]


def small(v, r):
    assert -r <= v <= r and v == int(v)
    return [int(v) + r]


def raw(d):
    return list(struct.pack(">d", d))


def head(api=False):
    return [0x80 if api else 0]


def rate(hz):
    return [RATES.index(hz)]


def rate_bad(kind):  # 0, -1, NaN, inf, 1e4 + ulp, -0
    return [200 + ["zero", "negative", "nan", "inf", "ulp", "minus_zero"].index(kind)]


def until(value=None):
    if value is None:
        return [0]
    if value == 1e15:
        return [6, 0]
    if value * 4 == int(value * 4) and -4 <= value <= 4:
        return [4] + small(value * 4, 16)
    return [9] + raw(value)


def rect(x0, y0, x1, y1, quarters=False, reverse=False):
    unit = 0.25 if quarters else 1.0
    kind = 2 | (0x10 if quarters else 0) | (0x20 if reverse else 0)
    out = [kind]
    for v in (x0, x1, y0, y1):
        out += small(v / unit, 8)
    return out


def star(n, cx, cy, radii, integral=False, reverse=False):
    kind = 3 | (0x10 if integral else 0) | (0x20 if reverse else 0)
    out = [kind, (n - 3)] + small(cx, 4) + small(cy, 4)
    return out + [r - 1 for r in radii]


def free(points, reverse=False):
    out = [0x20 if reverse else 0, len(points)]
    for x, y in points:
        out += [0] + small(x, 8) + small(y, 8)
    return out


def road(*rings, corners=()):
    out = [len(rings) - 1]
    for r in rings:
        out += r
    out += [len(corners)]
    for ring, vertex, sharp in corners:
        out += [ring, vertex, [10.0, 0.0, 1.0, 2.5, 0.5, 9.75, 3.0].index(sharp)]
    return out


def size(length, width):
    def one(v):
        if v == 0:
            return [6]
        if v == int(v) and 1 <= v <= 6:
            return [0, int(v) - 1]
        if v * 4 == int(v * 4) and 0.25 <= v <= 4:
            return [3, int(v * 4) - 1]
        if v == 1e-300:
            return [4, 1]
        if v == 1e-20:
            return [4, 0]
        if v == 1e15:
            return [5, 1]
        return [7] + raw(v)

    return [1] + one(length) + one(width)


def key(x, y, heading=0, speed=0, mode="linear", duration=1.0):
    out = []
    for v in (x, y):
        if v == int(v) and -8 <= v <= 8:
            out += [0] + small(v, 8)
        elif v * 4 == int(v * 4) and -8 <= v <= 8:
            out += [3] + small(v * 4, 32)
        else:
            out += [7] + raw(v)
    if heading % 90 == 0:
        out += [0] + small(heading // 90, 8)
    else:
        out += [4] + small(heading, 90)
    out += [0, int(speed)] if speed == int(speed) else [2, int(speed * 4)]
    out += [["linear", "bezier", "circular"].index(mode)]
    if duration * 4 == int(duration * 4) and 0.25 <= duration <= 3:
        out += [0, int(duration * 4) - 1]
    else:
        out += [7] + raw(duration)
    return out


def car(keys, closed=True, body=None):
    out = [(1 if closed else 0) | ((len(keys) - 2) << 1)]
    out += body if body is not None else [0]
    for k in keys:
        out += k
    return out


def cars(*cs):
    out = [len(cs)]
    for c in cs:
        out += c
    return out


SQUARE = rect(-8, -8, 8, 8)


def sliver():
    """A car of length 8 at heading 30 placed at f = 0.5 * 8 * (cos 30, sin 30), width 1e-300:
    its back corners are +-l (l the half width across), its front ones 2 f +- l, where l is
    lost to rounding: a triangle (a sliver from the origin) with one edge of no length."""
    fx, fy = 4.0 * math.cos(math.radians(30.0)), 4.0 * math.sin(math.radians(30.0))
    return fx, fy

SEEDS = {
    # Two cars driving through each other on a square road, at 4 Hz.
    "hand_head_on": head() + rate(4.0) + until() + road(SQUARE)
    + cars(car([key(-4, 0), key(4, 0)], body=size(2, 1)),
           car([key(4, 0, 180), key(-4, 0, 180)], body=size(2, 1))),
    # Bodies touching edge to edge (no collision) and a body touching the road's edge (on road).
    "hand_touching": head() + rate(1.0) + until() + road(SQUARE)
    + cars(car([key(0, 0), key(0, 0)], body=size(2, 2)),
           car([key(2, 0), key(2, 0)], body=size(2, 2)),
           car([key(7, 0, 90), key(7, 0, 90)], body=size(2, 2)),
           car([key(0, 2, 180), key(0, 2, 180)], body=size(2, 2))),
    # A body exactly covering a hole: its corners are on the hole's boundary, its interior is
    # the hole (off road).
    "hand_body_over_hole": head() + rate(1.0) + until() + road(SQUARE, rect(-2, -1, 2, 1))
    + cars(car([key(0, 0), key(0, 0)], body=size(4, 2))),
    # A body inscribed in a hole, corners on its edges.
    "hand_body_in_hole": head() + rate(1.0) + until()
    + road(SQUARE, free([(-4, -2), (4, -2), (0, 6)]))
    + cars(car([key(0, 0), key(0, 0)], body=size(4, 4))),
    # A zero-width body (the API allows it) across a hole.
    "hand_segment_over_hole": head(api=True) + rate(1.0) + until()
    + road(SQUARE, rect(-1, -1, 1, 1))
    + cars(car([key(0, 0), key(0, 0)], body=size(4, 0))),
    # Bezier and circular cars on a star-shaped road with corners.
    "hand_star_modes": head() + rate(2.0) + until()
    + road(star(8, 0, 0, [8, 6, 8, 6, 8, 6, 8, 6], integral=True), corners=[(0, 0, 10.0), (0, 3, 2.5)])
    + cars(car([key(-2, 0, 90, 1, "bezier", 2), key(2, 0, 270, 2, "circular", 2), key(0, 3, 0, 0, "bezier")]),
           car([key(0, -2, 0, 1, "circular"), key(0, 2, 180, 1, "circular")], closed=False, body=size(1.5, 0.75))),
    # A sliver body (one edge of no length) whose middle a square body covers: a collision.
    "hand_sliver_collision": head() + rate(1.0) + until() + road(SQUARE)
    + cars(car([key(*sliver(), 30), key(*sliver(), 30)], body=size(8, 1e-300)),
           car([key(*sliver()), key(*sliver())], body=size(2, 2))),
    # Options CheckError refuses, and a count too large.
    "hand_rate_nan": head() + rate_bad("nan") + until() + road(SQUARE) + cars(car([key(0, 0), key(1, 0)])),
    "hand_until_negative": head() + rate(1.0) + until(-1.0) + road(SQUARE) + cars(car([key(0, 0), key(1, 0)])),
    "hand_too_many_samples": head() + rate(1e4) + until(1e15) + road(SQUARE)
    + cars(car([key(0, 0), key(1, 0)]), car([key(1, 0), key(0, 0)])),
    "hand_no_car_long": head() + rate(1e4) + until(1e15) + road(SQUARE) + cars(),
    # An invalid (bow-tie) road: no findings, no clearances.
    "hand_bow_tie": head() + rate(1.0) + until() + road(free([(-4, -4), (4, 4), (4, -4), (-4, 4)]))
    + cars(car([key(0, 0), key(1, 0)])),
    # A default-sized car (3 % of the road's diagonal) going off the road and back.
    "hand_default_size_off": head() + rate(2.0) + until() + road(rect(-4, -2, 4, 2))
    + cars(car([key(0, 0), key(8, 0), key(0, 0)], closed=False)),
}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "check")
    os.makedirs(out, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(bytes(data))
    print(f"{len(SEEDS)} seeds in {out}")


if __name__ == "__main__":
    main()
