"""triangulate() and preview(): invariants and closed forms, arrays that own their memory."""

import gc
import math
import random

import numpy as np
import pytest

import roadloop
from test_validate import star_road


def signed_areas(vertices, triangles):
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def check_triangulation(loop, holes):
    vertices, triangles = roadloop.triangulate(loop, holes)
    assert vertices.dtype == np.float64 and vertices.ndim == 2 and vertices.shape[1] == 2
    assert triangles.dtype == np.int32 and triangles.ndim == 2 and triangles.shape[1] == 3
    n = sum(len(r) for r in [loop] + holes)
    assert len(vertices) == n
    assert triangles.min() >= 0 and triangles.max() < n
    assert len(triangles) == n - 2 + 2 * len(holes)  # no two rings touch
    areas = signed_areas(vertices, triangles)
    assert (areas > 0).all()  # counter-clockwise
    assert areas.sum() == pytest.approx(roadloop.validate(loop, holes)["area"], rel=1e-9)


def test_square_gives_two_triangles():
    vertices, triangles = roadloop.triangulate([[0, 0], [1, 0], [1, 1], [0, 1]])
    assert len(triangles) == 2
    assert signed_areas(vertices, triangles).sum() == 1.0


def test_random_star_roads():
    rng = random.Random(5)
    for _ in range(200):
        loop, _ = star_road(rng)
        if roadloop.validate(loop)["valid"]:
            check_triangulation(loop, [])


def test_ring_roads_with_holes():
    for k in (1, 2, 5):
        loop = [[0, 0], [10 * k, 0], [10 * k, 10], [0, 10]]
        holes = [[[10 * i + 2, 2], [10 * i + 2, 8], [10 * i + 8, 8], [10 * i + 8, 2]] for i in range(k)]
        check_triangulation(loop, holes)


def test_arrays_own_their_memory():
    ring = np.array([[0, 0], [3, 0], [3, 2], [0, 2]], dtype=float)
    vertices, triangles = roadloop.triangulate(ring)
    rings = roadloop.preview(ring, level=2)
    assert vertices.base is not None and triangles.base is not None and rings[0].base is not None
    expected = (vertices.copy(), triangles.copy(), rings[0].copy())
    del ring
    gc.collect()
    t = 2 * math.pi * np.arange(50) / 50
    for _ in range(100):  # would reuse the arrays' memory had it been freed (ASan: an error)
        roadloop.triangulate(np.column_stack([np.cos(t), np.sin(t)]))
    assert (vertices == expected[0]).all() and (triangles == expected[1]).all()
    assert (rings[0] == expected[2]).all()


def bspline_at_vertices(ring):
    """The closed uniform cubic B-spline's limit point at each vertex: (P[i-1] + 4 P[i] + P[i+1]) / 6."""
    ring = np.asarray(ring, dtype=float)
    return (np.roll(ring, 1, axis=0) + 4 * ring + np.roll(ring, -1, axis=0)) / 6


def bspline_at_midpoints(ring):
    """Its point halfway between vertex i and i+1: (P[i-1] + 23 P[i] + 23 P[i+1] + P[i+2]) / 48."""
    ring = np.asarray(ring, dtype=float)
    return (np.roll(ring, 1, axis=0) + 23 * ring + 23 * np.roll(ring, -1, axis=0)
            + np.roll(ring, -2, axis=0)) / 48


@pytest.mark.parametrize("level", range(0, 7))
def test_preview_is_the_bspline(level):
    rng = random.Random(level)
    loop, _ = star_road(rng)
    while not roadloop.validate(loop)["valid"]:
        loop, _ = star_road(rng)
    hole_center = np.mean(loop, axis=0)
    holes = [(hole_center + 0.05 * np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]])).tolist()]
    if not roadloop.validate(loop, holes)["valid"]:
        holes = []
    rings = roadloop.preview(loop, holes, level=level)
    assert len(rings) == 1 + len(holes)
    step = 2**level
    for ring, control in zip(rings, [loop] + holes):
        assert ring.shape == (len(control) * step, 2) and ring.dtype == np.float64
        np.testing.assert_allclose(ring[::step], bspline_at_vertices(control), rtol=1e-12, atol=1e-9)
        if level >= 1:
            np.testing.assert_allclose(ring[step // 2::step], bspline_at_midpoints(control),
                                       rtol=1e-12, atol=1e-9)


def test_preview_level_and_size_errors():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    assert len(roadloop.preview(square)[0]) == 4 * 8  # default level 3
    for level in (-1, 7, 10**30):
        with pytest.raises(ValueError) as e:
            roadloop.preview(square, level=level)
        assert str(e.value) == f"level {level} is not a level: must be an integer 0..6"
    for level in (2.0, "3", True, None):
        with pytest.raises(TypeError):
            roadloop.preview(square, level=level)
    n = 200_000
    t = 2 * math.pi * np.arange(n) / n
    big = np.column_stack([np.cos(t), np.sin(t)])
    with pytest.raises(ValueError) as e:
        roadloop.preview(big, level=6)
    assert str(e.value) == "level 6 gives 12800000.0 preview points, more than 10^7: lower the level"
    assert len(roadloop.preview(big, level=1)[0]) == 2 * n
