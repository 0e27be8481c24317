#!/usr/bin/python3
"""Writes the input of the batch benchmark (bench/RESULTS.md, "roadloop batch vs shapely"):
N GeoJSON Features of 20-200 vertices each, as NDJSON (default) or one FeatureCollection.

Each road is a random star-shaped polygon around its own centre (radius jittered per vertex,
so valid: angles strictly increase); every tenth has two vertices swapped, which makes it
self-intersect, so the validator also reports problems. Coordinates have 6 decimals, the
way GIS exports usually write them. Deterministic for a given --seed.

Usage: bench/batch_input.py [--count N] [--collection] [--seed S] > roads.ndjson
"""
import argparse
import json
import math
import random
import sys


def road(rng, i):
    n = rng.randint(20, 200)
    cx, cy = rng.uniform(-1e5, 1e5), rng.uniform(-1e5, 1e5)
    radius = rng.uniform(10, 1000)
    step = 2 * math.pi / n
    ring = []
    for k in range(n):
        a = k * step + rng.uniform(0, 0.9 * step)
        r = radius * rng.uniform(0.5, 1.0)
        ring.append([round(cx + r * math.cos(a), 6), round(cy + r * math.sin(a), 6)])
    if i % 10 == 9:
        k = rng.randrange(n - 2)
        ring[k], ring[k + 2] = ring[k + 2], ring[k]
    ring.append(ring[0])
    return {"type": "Feature", "id": i, "properties": {"name": "road %d" % i},
            "geometry": {"type": "Polygon", "coordinates": [ring]}}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=100000)
    parser.add_argument("--collection", action="store_true")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    out = sys.stdout
    dumps = json.JSONEncoder(separators=(",", ":")).encode
    if args.collection:
        out.write('{"type":"FeatureCollection","features":[\n')
    for i in range(args.count):
        if args.collection and i:
            out.write(",\n")
        out.write(dumps(road(rng, i)))
        if not args.collection:
            out.write("\n")
    if args.collection:
        out.write("\n]}\n")


if __name__ == "__main__":
    main()
