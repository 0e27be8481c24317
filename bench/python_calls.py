#!/usr/bin/python3
"""Issue 11 item 6: the per-call cost of roadloop.validate at n = 100 from Python against
shapely's is_valid on the same polygons, and validate_many on 1 and 2 threads.

Usage: PYTHONPATH=build/bench/python /usr/bin/python3 bench/python_calls.py
Prints one line per figure: medians of 5 repetitions, CPU and wall.
"""
import math
import random
import statistics
import time

import numpy as np
import roadloop
import shapely.geometry


def star(rng, n=100):
    step = 2 * math.pi / n
    pts = []
    for k in range(n):
        a = k * step + rng.uniform(0, 0.9 * step)
        r = 100.0 * rng.uniform(0.5, 1.0)
        pts.append((r * math.cos(a), r * math.sin(a)))
    return pts


def timed(f, repeat=5):
    walls, cpus = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        f()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus)


def main():
    rng = random.Random(7)
    rings = [star(rng) for _ in range(10000)]
    arrays = [np.array(r, dtype=np.float64) for r in rings]
    polys = [shapely.geometry.Polygon(r) for r in rings]
    assert all(roadloop.validate(a)["valid"] for a in arrays[:100])

    def ours():
        for a in arrays:
            roadloop.validate(a)

    def theirs():
        for p in polys:
            p.is_valid

    def ours_shapely():
        for p in polys:
            roadloop.validate(p)

    for name, f in [("roadloop.validate(numpy (100, 2))", ours),
                    ("roadloop.validate(shapely Polygon)", ours_shapely),
                    ("shapely is_valid", theirs)]:
        wall, cpu = timed(f)
        print(f"{name}: {wall / len(arrays) * 1e6:.2f} us wall, {cpu / len(arrays) * 1e6:.2f} us CPU per call")
    for jobs in (1, 2):
        wall, cpu = timed(lambda: roadloop.validate_many(arrays, jobs=jobs))
        print(f"validate_many(10^4 roads of 100, jobs={jobs}): {wall * 1e3:.1f} ms wall, {cpu * 1e3:.1f} ms CPU")


if __name__ == "__main__":
    main()
