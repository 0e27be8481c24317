#!/usr/bin/python3
"""The peer of `roadloop batch validate` in bench/RESULTS.md: a Python loop over an NDJSON
file of GeoJSON Features, json.loads + shapely.geometry.shape + is_valid per line (what a GIS
user writes today). Prints the number of valid and invalid roads.

Usage: /usr/bin/python3 bench/batch_shapely.py roads.ndjson
"""
import json
import sys

from shapely.geometry import shape

valid = invalid = 0
with open(sys.argv[1]) as f:
    for line in f:
        if shape(json.loads(line)["geometry"]).is_valid:
            valid += 1
        else:
            invalid += 1
print("valid", valid, "invalid", invalid)
