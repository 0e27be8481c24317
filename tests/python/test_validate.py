"""validate(): closed forms, the input kinds agreeing, and shapely/GEOS as the oracle."""

import math
import random

import numpy as np
import pytest
from shapely.geometry import Polygon

import roadloop

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
HOLE = np.array([[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]])


def test_square_closed_forms():
    r = roadloop.validate(SQUARE)
    assert r == {
        "valid": True,
        "orientation": "ccw",
        "vertices": 4,
        "area": 16.0,
        "perimeter": 16.0,
        "problems": [],
        "warnings": [],
        "rings": 1,
    }
    assert roadloop.validate(SQUARE[::-1])["orientation"] == "cw"


def test_ring_road_closed_forms():
    r = roadloop.validate(SQUARE, [HOLE])
    assert (r["valid"], r["area"], r["perimeter"], r["vertices"], r["rings"]) == (
        True, 12.0, 24.0, 8, 2)


def test_regular_polygon_area_and_perimeter():
    n, radius = 1000, 3.0
    t = 2 * math.pi * np.arange(n) / n
    r = roadloop.validate(np.column_stack([radius * np.cos(t), radius * np.sin(t)]))
    assert r["valid"]
    assert r["area"] == pytest.approx(0.5 * n * radius**2 * math.sin(2 * math.pi / n), rel=1e-12)
    assert r["perimeter"] == pytest.approx(2 * n * radius * math.sin(math.pi / n), rel=1e-12)


class GeoThing:
    """Not shapely: any object with a __geo_interface__ will do."""

    def __init__(self, geometry):
        self.__geo_interface__ = geometry


def closed(ring):
    ring = [list(map(float, p)) for p in ring]
    return ring + [ring[0]]


def input_kinds(loop, holes):
    """The same road in every form validate() takes."""
    coordinates = [closed(loop)] + [closed(h) for h in holes]
    polygon = {"type": "Polygon", "coordinates": coordinates}
    feature = {"type": "Feature", "properties": {"name": "x"}, "geometry": polygon}
    hole_arrays = [np.asarray(h, dtype=float) for h in holes]
    return {
        "array": (np.asarray(loop, dtype=float), hole_arrays),
        "list": ([list(p) for p in loop], [[list(p) for p in h] for h in holes]),
        "tuples": (tuple(tuple(p) for p in loop), tuple(tuple(tuple(p) for p in h) for h in holes)),
        "float32": (np.asarray(loop, dtype=np.float32), [h.astype(np.float32) for h in hole_arrays]),
        "fortran": (np.asfortranarray(np.asarray(loop, dtype=float)), hole_arrays),
        "strided": (np.repeat(np.asarray(loop, dtype=float), 2, axis=0)[::2], hole_arrays),
        "columns": (np.asarray(loop, dtype=float).T.copy().T, hole_arrays),
        "shapely": (Polygon(loop, holes), None),
        "geo_interface": (GeoThing(polygon), None),
        "polygon_dict": (polygon, None),
        "feature_dict": (feature, None),
        "collection_dict": ({"type": "FeatureCollection", "features": [feature]}, None),
        "unclosed_dict": ({"type": "Polygon", "coordinates": [list(map(list, loop))]
                           + [list(map(list, h)) for h in holes]}, None),
    }


@pytest.mark.parametrize("holes", [[], [HOLE.tolist()]])
def test_input_kinds_agree(holes):
    loop = [[0, 0], [4, 0], [4, 4], [0, 4]]
    expected = roadloop.validate(np.array(loop, dtype=float), [np.array(h) for h in holes])
    for name, (road, h) in input_kinds(loop, holes).items():
        assert roadloop.validate(road, h) == expected, name


def test_input_kinds_agree_on_an_invalid_road():
    bow_tie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    expected = roadloop.validate(bow_tie)
    assert not expected["valid"]
    assert [p["kind"] for p in expected["problems"]] == ["self_intersection"]
    for name, (road, h) in input_kinds(bow_tie, []).items():
        assert roadloop.validate(road, h) == expected, name


def test_integer_and_float_arrays_agree():
    a = np.array([[0, 0], [5, 0], [5, 3], [0, 3]])
    assert a.dtype.kind == "i"
    assert roadloop.validate(a) == roadloop.validate(a.astype(float))
    assert roadloop.validate(a.astype(np.uint16)) == roadloop.validate(a.astype(float))
    assert roadloop.validate(a.astype(">f8")) == roadloop.validate(a.astype(float))


def test_shapely_z_ignored_like_geojson():
    flat = Polygon([(0, 0), (3, 0), (3, 3)])
    with_z = Polygon([(0, 0, 7), (3, 0, 8), (3, 3, 9)])
    assert roadloop.validate(with_z) == roadloop.validate(flat)


def test_empty_shapely_polygon_is_too_few_vertices():
    r = roadloop.validate(Polygon())
    assert not r["valid"]
    assert [p["kind"] for p in r["problems"]] == ["too_few_vertices"]


def grid_road(rng):
    """A small polygon on an integer grid: touching, overlapping and collinear cases abound."""
    if rng.random() < 0.3:
        loop = [(0, 0), (8, 0), (8, 8), (0, 8)]
        holes = [[(rng.randint(0, 8), rng.randint(0, 8)) for _ in range(rng.randint(3, 5))]
                 for _ in range(rng.randint(1, 2))]
        return loop, holes
    return [(rng.randint(0, 4), rng.randint(0, 4)) for _ in range(rng.randint(3, 8))], []


def star_road(rng):
    """A star-shaped polygon: simple by construction."""
    n = rng.randint(3, 60)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(n))
    cx, cy = rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)
    radii = [rng.uniform(0.1, 50) for _ in angles]
    return [(cx + r * math.cos(a), cy + r * math.sin(a)) for r, a in zip(radii, angles)], []


@pytest.mark.parametrize("make", [grid_road, star_road])
def test_verdicts_and_areas_match_shapely(make):
    rng = random.Random(20261216)
    verdicts = {True: 0, False: 0}
    for _ in range(1500):
        loop, holes = make(rng)
        r = roadloop.validate(loop, holes)
        shape = Polygon(loop, holes)
        if any(len(set(ring)) != len(ring) for ring in [loop] + holes):
            # Stricter than OGC: a repeated vertex is a problem even where GEOS allows it.
            assert not r["valid"]
            assert "duplicate_vertex" in [p["kind"] for p in r["problems"]]
            continue
        assert r["valid"] == shape.is_valid, (loop, holes, r["problems"])
        assert roadloop.validate(shape) == r  # read from its WKB
        assert r["valid"] == (r["problems"] == [])
        verdicts[r["valid"]] += 1
        if r["valid"]:
            assert r["area"] == pytest.approx(shape.area, rel=1e-9, abs=1e-9)
            assert r["perimeter"] == pytest.approx(shape.length, rel=1e-9)
            assert r["vertices"] == sum(len(ring) for ring in [loop] + holes)
    if make is grid_road:
        assert min(verdicts.values()) > 100, verdicts  # both verdicts were exercised
    else:
        assert verdicts[True] > 1000, verdicts
