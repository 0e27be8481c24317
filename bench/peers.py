#!/usr/bin/python3
"""Times the peers a user would otherwise pick on the benchmark polygons written by
bench_polygons: GEOS validity (shapely's is_valid) and Mapbox earcut (mapbox_earcut, the C++
earcut.hpp behind a thin binding). Prints one JSON object: {"smooth_1000": {...}, ...}.
Usage: /usr/bin/python3 bench/peers.py DIR [--only geos|earcut] [--shape smooth|jittered]
(--only and --shape time one peer or one shape, for a short quiet window).
"""
import json
import os
import sys
import time

import mapbox_earcut
import numpy as np
from shapely.geometry import Polygon


def timed(fn, budget):
    """Median wall time (ms) of fn over repeats filling about `budget` seconds, at least once."""
    times = []
    start = time.perf_counter()
    while True:
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000.0)
        if time.perf_counter() - start > budget or len(times) >= 50:
            break
    times.sort()
    return times[len(times) // 2]


def size_of(name):
    return int(name[:-4].split("_")[1])


def main():
    folder = sys.argv[1]
    args = sys.argv[2:]
    only = args[args.index("--only") + 1] if "--only" in args else None
    shape_only = args[args.index("--shape") + 1] if "--shape" in args else None
    out = {}
    last = {}  # (shape, peer) -> ms at the previous size
    # A peer whose previous size took over 1 s would take minutes at 10x: it is skipped and
    # reported as at least 10x that time (a lower bound, its growth being at least linear).
    for name in sorted(os.listdir(folder), key=lambda n: (n.split("_")[0], size_of(n) if n.endswith(".f64") else 0)):
        if not name.endswith(".f64"):
            continue
        pts = np.fromfile(os.path.join(folder, name), dtype="<f8").reshape(-1, 2)
        case = name[:-4]
        poly = Polygon(pts)
        shape = case.split("_")[0]
        if shape_only is not None and shape != shape_only:
            continue
        result = {"n": len(pts)}
        ok = []
        if only == "earcut":
            pass
        elif last.get((shape, "geos"), 0) > 1000:
            result["geos_is_valid_ms_at_least"] = 10 * last[(shape, "geos")]
        else:
            result["geos_is_valid_ms"] = timed(lambda: ok.append(poly.is_valid), 1.0)
            result["geos_valid"] = bool(ok[0])
            last[(shape, "geos")] = result["geos_is_valid_ms"]
        rings = np.array([len(pts)], dtype=np.uint32)
        tri = []
        if only == "geos":
            pass
        elif last.get((shape, "earcut"), 0) > 1000:
            result["earcut_ms_at_least"] = 10 * last[(shape, "earcut")]
        else:
            result["earcut_ms"] = timed(lambda: tri.append(mapbox_earcut.triangulate_float64(pts, rings)), 1.0)
            result["earcut_triangles"] = int(len(tri[0]) // 3)
            last[(shape, "earcut")] = result["earcut_ms"]
        out[case] = result
        print(case, result, file=sys.stderr, flush=True)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
