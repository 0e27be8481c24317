"""Bad input raises TypeError or ValueError with the CLI's message, and never crashes."""

import math
import pickle
import random

import numpy as np
import pytest
from shapely.geometry import LineString, MultiPolygon, Point, Polygon

import roadloop
from conftest import scene_dict

TRIANGLE = [[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]
GEO_SQUARE = [[[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]]]


def with_value(i, j, value):
    ring = [list(p) for p in TRIANGLE]
    ring[i][j] = value
    return ring


# (name, road, holes, the same road in a scene v1 file): the CLI reads the file and its
# error line, without FILE:LINE:COL, is what the module must say.
ARRAY_CASES = [
    ("nan", np.array(with_value(1, 0, math.nan)), None),
    ("inf", np.array(with_value(2, 1, math.inf)), None),
    ("-inf", np.array(with_value(0, 1, -math.inf)), None),
    ("nan in a list", with_value(2, 0, math.nan), None),
    ("magnitude", np.array(with_value(1, 1, 1e16)), None),
    ("negative magnitude", with_value(0, 0, -2.5e15), None),
    ("int magnitude", with_value(0, 0, 10**16), None),
    ("int beyond double", with_value(0, 1, 10**400), None),
    ("n by 3", np.zeros((4, 3)), None),
    ("n by 1", np.zeros((4, 1)), None),
    ("n by 0", np.zeros((4, 0)), None),
    ("1-D", np.arange(6.0), None),
    ("3-D", np.zeros((3, 2, 2)), None),
    ("three numbers", [[0, 0], [1, 0, 5], [1, 1]], None),
    ("one number", [[0, 0], [1], [1, 1]], None),
    ("string", with_value(1, 1, "x"), None),
    ("boolean", with_value(1, 0, True), None),
    ("null point", [[0, 0], None, [1, 1]], None),
    ("null number", with_value(2, 1, None), None),
    ("nested", [[[0, 0]], [1, 0], [1, 1]], None),
    ("string road", "abc", None),
    ("number road", 5, None),
    ("bad hole", TRIANGLE, [with_value(1, 0, math.nan)]),
    ("hole of strings", TRIANGLE, [["ab", "cd", "ef"]]),
    ("holes a number", TRIANGLE, 5),
    ("holes a string", TRIANGLE, "abc"),
    ("hole a number", TRIANGLE, [5]),
]


def as_json(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


@pytest.mark.parametrize("name,road,holes", ARRAY_CASES, ids=[c[0] for c in ARRAY_CASES])
def test_array_errors_are_the_cli_messages(cli, name, road, holes):
    scene = {"format": "roadloop-scene", "version": 1, "road": {"loop": as_json(road)}}
    if holes is not None:
        scene["road"]["holes"] = as_json(holes)
    path = cli.write(scene)
    expected = cli.error_without_place(path, "validate", path)
    with pytest.raises((TypeError, ValueError)) as e:
        roadloop.validate(road, holes)
    assert str(e.value) == expected
    assert not isinstance(e.value, roadloop.InvalidRoad)


GEO_CASES = [
    ("multipolygon", {"type": "MultiPolygon", "coordinates": [GEO_SQUARE]}),
    ("linestring", {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}),
    ("point", {"type": "Point", "coordinates": [0, 0]}),
    ("feature of a linestring",
     {"type": "Feature", "properties": {}, "geometry": {"type": "LineString", "coordinates": []}}),
    ("feature without geometry", {"type": "Feature", "properties": {}, "geometry": None}),
    ("two features", {"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": GEO_SQUARE}}] * 2}),
    ("no features", {"type": "FeatureCollection", "features": []}),
    ("no type", {"coordinates": GEO_SQUARE}),
    ("type a number", {"type": 5, "coordinates": GEO_SQUARE}),
    ("no coordinates", {"type": "Polygon"}),
    ("nan", {"type": "Polygon", "coordinates": [[[0, 0], [4, math.nan], [4, 4], [0, 0]]]}),
    ("magnitude in a feature", {"type": "Feature", "properties": {}, "geometry": {
        "type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 1e300], [0, 0]]]}}),
    ("short position", {"type": "Polygon", "coordinates": [[[0, 0], [4], [4, 4], [0, 0]]]}),
    ("ring a number", {"type": "Polygon", "coordinates": [5]}),
    ("altitude a string", {"type": "Polygon", "coordinates": [[[0, 0], [4, 0, "x"], [4, 4], [0, 0]]]}),
    ("altitude nan", {"type": "Polygon", "coordinates": [[[0, 0], [4, 0, math.nan], [4, 4], [0, 0]]]}),
    ("altitude beyond double", {"type": "Polygon", "coordinates": [[[0, 0], [4, 0, 10**400], [4, 4]]]}),
    ("position a dict", {"type": "Polygon", "coordinates": [[[0, 0], {"x": 1}, [4, 4]]]}),
    ("coordinates a dict", {"type": "Polygon", "coordinates": {"x": 1}}),
    ("coordinates a string", {"type": "Polygon", "coordinates": "abc"}),
    ("bad roadloop member", {"type": "Feature", "properties": {},
                             "geometry": {"type": "Polygon", "coordinates": GEO_SQUARE},
                             "roadloop": {"cars": [{"keyframes": []}]}}),
]


@pytest.mark.parametrize("name,geometry", GEO_CASES, ids=[c[0] for c in GEO_CASES])
def test_geojson_errors_are_the_cli_messages(cli, name, geometry):
    path = cli.write(geometry, suffix=".geojson")
    expected = cli.error_without_place(path, "validate", path)
    with pytest.raises(ValueError) as e:
        roadloop.validate(geometry)
    assert str(e.value) == expected
    if "type" in geometry and geometry["type"] in ("Polygon", "Feature"):
        return
    with pytest.raises(ValueError) as e:  # the same through __geo_interface__
        roadloop.validate(type("Geo", (), {"__geo_interface__": geometry})())
    assert str(e.value) == expected


@pytest.mark.parametrize("shape", [
    MultiPolygon([Polygon([(0, 0), (1, 0), (1, 1)])]),
    LineString([(0, 0), (1, 1)]),
    Point(0, 0),
])
def test_shapely_geometries_that_are_not_polygons(cli, shape):
    path = cli.write(shape.__geo_interface__, suffix=".geojson")
    expected = cli.error_without_place(path, "validate", path)
    with pytest.raises(ValueError) as e:
        roadloop.validate(shape)
    assert str(e.value) == expected
    assert "is not supported" in expected


def test_shapely_polygon_with_bad_numbers_names_the_geojson_path(cli):
    shape = Polygon([(0, 0), (4, 0), (4, math.nan)])
    path = cli.write(shape.__geo_interface__, suffix=".geojson")
    with pytest.raises(ValueError) as e:
        roadloop.validate(shape)
    assert str(e.value) == cli.error_without_place(path, "validate", path)
    assert str(e.value).startswith("coordinates[0][2][1]: ")


@pytest.mark.parametrize("road,holes,error,message", [
    (None, None, TypeError,
     "road: expected an (n, 2) array of points, a Polygon or a GeoJSON dict, got None"),
    (np.zeros((3, 2), dtype=object), None, TypeError,
     "road.loop: expected an array of [x, y] numbers, got a numpy array of dtype object"),
    (np.array([["a", "b"]] * 3), None, TypeError,
     "road.loop: expected an array of [x, y] numbers, got a numpy array of dtype <U1"),
    (np.zeros((3, 2), dtype=bool), None, TypeError,
     "road.loop: expected an array of [x, y] numbers, got a numpy array of dtype bool"),
    (np.zeros((3, 2), dtype=complex), None, TypeError,
     "road.loop: expected an array of [x, y] numbers, got a numpy array of dtype complex128"),
    (np.broadcast_to(np.zeros(2), (10**12, 2)), None, ValueError,
     "road.loop: 1000000000000 points; a road from Python has at most 10^8 vertices"),
    (TRIANGLE, [np.broadcast_to(np.zeros(2), (10**8, 2))], ValueError,
     "road.holes[0]: 100000000 points; a road from Python has at most 10^8 vertices"),
    (Polygon(TRIANGLE), [TRIANGLE], TypeError,
     "holes: only an array road takes holes; a Polygon or a GeoJSON dict carries its own"),
    ({"type": "Polygon", "coordinates": GEO_SQUARE}, [], TypeError,
     "holes: only an array road takes holes; a Polygon or a GeoJSON dict carries its own"),
    ([[0, 0], [1, 0], [1, 1 + 2j]], None, TypeError,
     "road.loop[2][1]: expected a number, got a complex"),
    ([[0, 0], [1, 0], [1, np.bool_(True)]], None, TypeError,
     "road.loop[2][1]: expected a number, got a boolean"),
    ([[0, 0], [1, 0], [1, object()]], None, TypeError,
     "road.loop[2][1]: expected a number, got a object"),
    ({"type": "Polygon", "coordinates": [[{1, 2}]]}, None, TypeError,
     "a set is not JSON: a scene or GeoJSON dict holds dicts, lists, numbers, strings, "
     "booleans and None"),
    (type("Geo", (), {"__geo_interface__": 5})(), None, TypeError,
     "__geo_interface__: expected a GeoJSON dict, got a number"),
])
def test_errors_without_a_file_equivalent(road, holes, error, message):
    with pytest.raises(error) as e:
        roadloop.validate(road, holes)
    assert str(e.value) == message
    for call in (roadloop.triangulate, roadloop.preview):  # the same conversion
        with pytest.raises(error) as e:
            call(road, holes)
        assert str(e.value) == message


def test_numpy_values_in_a_dict_are_read_as_numbers():
    a = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]], dtype=np.int64)
    assert roadloop.validate({"type": "Polygon", "coordinates": [a]}) == roadloop.validate(a[:4])
    assert roadloop.validate({"type": "Polygon", "coordinates": [[list(map(np.float32, p)) for p in a]]}) \
        == roadloop.validate(a[:4])


def test_rings_of_fewer_than_three_points(cli):
    """validate() reports them as the CLI does (data, not an error); triangulate and preview
    refuse the road with InvalidRoad, a ValueError."""
    for ring in ([], [[0, 0]], [[0, 0], [1, 1]], np.zeros((0, 2)), [[0, 0], [1, 1], [0, 0]]):
        path = cli.write(scene_dict(ring))
        expected = cli.json("validate", path, "--json")
        assert roadloop.validate(ring) == expected
        assert "too_few_vertices" in [p["kind"] for p in expected["problems"]]
        for call in (roadloop.triangulate, roadloop.preview):
            with pytest.raises(ValueError) as e:
                call(ring)
            assert isinstance(e.value, roadloop.InvalidRoad)
            assert e.value.problems == expected["problems"]


def test_invalid_road_carries_problems_and_pickles():
    bow_tie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    with pytest.raises(roadloop.InvalidRoad) as e:
        roadloop.triangulate(bow_tie)
    assert isinstance(e.value, ValueError)
    assert e.value.problems == roadloop.validate(bow_tie)["problems"]
    assert str(e.value).startswith("invalid road: self_intersection: edges 0 and 2")
    again = pickle.loads(pickle.dumps(e.value))
    assert type(again) is roadloop.InvalidRoad
    assert (str(again), again.problems) == (str(e.value), e.value.problems)


def random_value(rng, depth=0):
    leaves = [
        lambda: None, lambda: math.nan, lambda: -math.inf, lambda: "s", lambda: b"b",
        lambda: 1e300, lambda: -0.0, lambda: True, lambda: 10**400, lambda: rng.random(),
        lambda: rng.randint(-5, 5), lambda: {}, lambda: object(), lambda: 1j,
        lambda: np.zeros(rng.choice([(0,), (3,), (3, 2), (2, 3), (3, 2, 1)]),
                         dtype=rng.choice([float, int, bool, object, "U2", complex, np.float32])),
        lambda: np.float32(rng.random()), lambda: np.int8(3),
        lambda: {"type": rng.choice(["Polygon", "Feature", "MultiPolygon", 3]),
                 "coordinates": random_value(rng, depth + 1),
                 "geometry": random_value(rng, depth + 1)},
    ]
    if depth > 3 or rng.random() < 0.4:
        return rng.choice(leaves)()
    return [random_value(rng, depth + 1) for _ in range(rng.randint(0, 5))]


def test_random_garbage_raises_type_or_value_errors():
    rng = random.Random(7)
    outcomes = {"ok": 0, "error": 0}
    for _ in range(3000):
        road, holes = random_value(rng), rng.choice([None, random_value(rng)])
        for call in (roadloop.validate, roadloop.triangulate, roadloop.preview):
            try:
                call(road, holes)
                outcomes["ok"] += 1
            except (TypeError, ValueError):
                outcomes["error"] += 1
    assert outcomes["error"] > 1000, outcomes
    with pytest.raises((TypeError, ValueError)):
        roadloop.validate_many([random_value(rng) for _ in range(50)] + [None])


def test_a_million_point_road_is_read_in_place():
    n = 10**6
    t = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([np.cos(t), np.sin(t)])
    r = roadloop.validate(ring)
    assert r["valid"] and r["vertices"] == n
    assert r["area"] == pytest.approx(0.5 * n * math.sin(2 * math.pi / n), rel=1e-12)
