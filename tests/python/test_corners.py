"""preview(corners=...): vertex sharpness as the CLI reads it from a scene (SPEC section 7)."""

import numpy as np
import pytest

import roadloop
from conftest import scene_dict

LOOP = [[0, 0], [8, 0], [8, 4], [4, 6], [0, 4]]
HOLE = [[2, 1], [2, 3], [4, 3], [4, 1]]


def with_corners(corners):
    scene = scene_dict(LOOP, [HOLE])
    scene["road"]["corners"] = corners
    return scene


@pytest.mark.parametrize("corners", [
    [],
    [{"ring": 0, "vertex": 2, "sharpness": 10}],
    [{"ring": 1, "vertex": 3, "sharpness": 0.5}, {"ring": 0, "vertex": 0, "sharpness": 3}],
    [{"ring": 0, "vertex": v, "sharpness": 10} for v in range(5)],
])
def test_preview_with_corners_as_the_cli(cli, corners):
    path = cli.write(with_corners(corners))
    for level in (0, 3):
        expected = cli.json("preview", path, "--json", "--level", level)["boundaries"]
        rings = roadloop.preview(LOOP, [HOLE], level=level, corners=corners)
        assert [r.tolist() for r in rings] == expected
        # a scene dict carries its own corners; the argument replaces them
        assert [r.tolist() for r in roadloop.preview(with_corners(corners), level=level)] == expected
        assert [r.tolist() for r in roadloop.preview(with_corners([]), level=level,
                                                    corners=corners)] == expected


def test_sharpness_ten_interpolates_the_vertex():
    level = 4
    smooth = roadloop.preview(LOOP, level=level)[0]
    sharp = roadloop.preview(LOOP, level=level, corners=[{"ring": 0, "vertex": 2, "sharpness": 10}])[0]
    step = 2**level
    assert sharp[2 * step].tolist() == LOOP[2]
    assert smooth[2 * step].tolist() != LOOP[2]
    # only the two spans on either side of the vertex change
    changed = np.flatnonzero((sharp != smooth).any(axis=1))
    assert changed.min() > step and changed.max() < 3 * step


@pytest.mark.parametrize("corners", [
    [{"ring": 0, "vertex": 5, "sharpness": 1}],
    [{"ring": 2, "vertex": 0, "sharpness": 1}],
    [{"ring": 0, "vertex": 1, "sharpness": 11}],
    [{"ring": 0, "vertex": 1, "sharpness": -1}],
    [{"ring": 0, "vertex": 1, "sharpness": float("nan")}],
    [{"ring": 0, "vertex": 1}],
    [{"ring": 0, "vertex": 1.5, "sharpness": 1}],
    [{"ring": 0, "vertex": 1, "sharpness": 1, "name": "x"}],
    [{"ring": 0, "vertex": 1, "sharpness": 1}, {"ring": 0, "vertex": 1, "sharpness": 2}],
    [5],
    {"ring": 0},
])
def test_bad_corners_are_the_reader_messages(cli, corners):
    path = cli.write(with_corners(corners))
    expected = cli.error_without_place(path, "preview", path, "--json")
    assert expected.startswith("road.corners")
    with pytest.raises(ValueError) as e:
        roadloop.preview(LOOP, [HOLE], corners=corners)
    assert str(e.value) == expected[len("road."):]
    with pytest.raises(TypeError):
        roadloop.preview(LOOP, corners=[{"ring": 0, "vertex": 1, "sharpness": object()}])
