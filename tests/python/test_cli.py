"""The module gives the CLI's numbers: validate, triangulate, preview and check, compared with
`roadloop ... --json` of the same build on the same roads and scenes."""

import json
import random

import numpy as np
import pytest

import roadloop
from conftest import SCENES, scene_dict
from test_validate import grid_road, star_road


def test_random_roads_validate_as_the_cli(cli):
    rng = random.Random(11)
    roads = [grid_road(rng) for _ in range(15)] + [star_road(rng) for _ in range(10)]
    roads.append(([[0, 0], [10, 0], [10, 10], [0, 10]],
                  [[[1, 1], [1, 4], [4, 4], [4, 1]], [[4, 4], [4, 7], [7, 7], [7, 4]]]))
    kinds = set()
    for loop, holes in roads:
        path = cli.write(scene_dict(loop, holes))
        expected = cli.json("validate", path, "--json")
        assert roadloop.validate(np.asarray(loop, dtype=float),
                                 [np.asarray(h, dtype=float) for h in holes]) == expected
        kinds.update(p["kind"] for p in expected["problems"])
    assert len(kinds) >= 3, kinds  # several kinds of problem compared, not only valid roads


def test_geojson_file_and_dict_validate_alike(cli):
    feature = {"type": "Feature", "id": 7, "properties": {"name": "plaza"},
               "geometry": {"type": "Polygon", "coordinates": [
                   [[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]], [[2, 2], [2, 4], [4, 4], [4, 2], [2, 2]]]}}
    path = cli.write(feature, suffix=".geojson")
    assert roadloop.validate(feature) == cli.json("validate", path, "--json")


@pytest.mark.parametrize("coordinates", [
    [[[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]]],
    [[[0, 0, 1], [6, 0, 2.5], [6, 6, -3, 4], [0, 6, 0], [0, 0, 1]]],  # altitudes and beyond
    [[[0, 0], [6, 0], [6, 6], [0, 6]]],  # not closed
    [[[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]], [[2, 2], [2, 4], [4, 4], [2, 2]]],
    [[[0, 0], [6, 0], [0, 0]]],
    [[[0.5, 1e15], [-1e15, 0], [0, 0]]],
    [],
    [[]],
])
def test_polygon_dicts_read_as_the_reader_reads_files(cli, coordinates):
    polygon = {"type": "Polygon", "coordinates": coordinates}
    path = cli.write(polygon, suffix=".geojson")
    expected = cli.json("validate", path, "--json")
    assert roadloop.validate(polygon) == expected
    as_tuples = {"type": "Polygon", "coordinates": tuple(tuple(tuple(p) for p in r) for r in coordinates)}
    assert roadloop.validate(as_tuples) == expected
    with_bbox = dict(polygon, bbox=[0, 0, 6, 6])  # not the bare form: through the reader
    assert roadloop.validate(with_bbox) == expected


@pytest.mark.parametrize("scene", SCENES, ids=[p.name for p in SCENES])
def test_scenes_validate_and_check_as_the_cli(cli, scene):
    expected = cli.json("validate", scene, "--json")
    assert roadloop.validate(roadloop.load(scene)) == expected  # cars' warnings included
    if scene.suffix == ".geojson":
        assert roadloop.validate(json.loads(scene.read_text())) == expected
    expected_check = cli.json("check", scene, "--json")
    assert roadloop.check(scene) == expected_check
    assert roadloop.check(str(scene)) == expected_check
    assert roadloop.check(roadloop.load(scene)) == expected_check


def test_check_options_as_the_cli(cli):
    scene = next(p for p in SCENES if p.name == "oval.json")
    assert roadloop.check(scene, rate=10, until=2.5) == cli.json(
        "check", scene, "--json", "--rate", "10", "--until", "2.5")
    for option, value in (("rate", 0), ("rate", 1e5), ("until", -1)):
        message = cli.error("check", scene, f"--{option}", str(value))
        with pytest.raises(ValueError) as e:
            roadloop.check(scene, **{option: value})
        assert str(e.value) == message


@pytest.mark.parametrize("loop,holes", [
    ([[0, 0], [4, 0], [4, 4], [0, 4]], []),
    ([[0, 0], [10, 0], [10, 10], [0, 10]], [[[1, 1], [1, 4], [4, 4], [4, 1]],
                                            [[6, 6], [6, 8], [8, 8], [8, 6]]]),
])
def test_triangulate_and_preview_as_the_cli(cli, loop, holes):
    path = cli.write(scene_dict(loop, holes))
    vertices, triangles = roadloop.triangulate(loop, holes)
    t = cli.json("triangulate", path, "--json")
    assert (len(triangles), len(vertices)) == (t["triangles"], t["vertices"])
    assert roadloop.validate(loop, holes)["area"] == pytest.approx(t["area"], rel=1e-12)
    for level in (0, 2, 4):
        p = cli.json("preview", path, "--json", "--level", level)
        rings = roadloop.preview(loop, holes, level=level)
        assert [r.tolist() for r in rings] == p["boundaries"]


def test_bad_files_load_with_the_cli_line(cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "roadloop-scene", "version": 1,\n "road": {"loop": [[0, 0], [1, "x"]]}}')
    line = cli.error("validate", bad)
    assert line.startswith(f"{bad}:2:")
    for call in (roadloop.load, roadloop.check):
        with pytest.raises(ValueError) as e:
            call(bad)
        assert str(e.value) == line
    missing = tmp_path / "missing.json"
    line = cli.error("validate", missing)
    with pytest.raises(OSError) as e:
        roadloop.load(missing)
    assert str(e.value) == line
    with pytest.raises(TypeError):
        roadloop.load(5)
