"""validate_many(): validate() on each road, in order, whatever the threads."""

import random

import numpy as np
import pytest
from shapely.geometry import Polygon

import roadloop
from test_validate import grid_road, star_road


def mixed_roads(count):
    rng = random.Random(3)
    roads = []
    for i in range(count):
        loop, holes = (grid_road if i % 2 else star_road)(rng)
        roads.append(Polygon(loop, holes) if i % 3 == 0 else
                     {"type": "Polygon", "coordinates": [list(map(list, loop))] + [list(map(list, h)) for h in holes]}
                     if holes else np.asarray(loop, dtype=float))
    return roads


@pytest.mark.parametrize("jobs", [0, 1, 2, 3])
def test_equals_validate_in_order(jobs):
    roads = mixed_roads(700)  # more than one batch at 2 and 3 threads
    expected = [roadloop.validate(r) for r in roads]
    assert len({e["valid"] for e in expected}) == 2
    assert roadloop.validate_many(roads, jobs=jobs) == expected
    assert roadloop.validate_many(iter(roads), jobs) == expected  # any iterable, positionally


def test_generators_and_big_roads():
    n = 300_000  # several roads over one batch's vertex budget
    t = 2 * np.pi * np.arange(n) / n

    def roads():
        for k in range(1, 20):
            yield np.column_stack([k * np.cos(t), k * np.sin(t)])

    results = roadloop.validate_many(roads(), jobs=2)
    assert [r["vertices"] for r in results] == [n] * 19
    assert [r["area"] for r in results] == [roadloop.validate(r)["area"] for r in roads()]


def test_empty_input():
    assert roadloop.validate_many([]) == []


def test_errors_name_the_road():
    good = [[0, 0], [1, 0], [1, 1]]
    with pytest.raises(ValueError) as e:
        roadloop.validate_many([good, good, [[0, 0], [1, float("nan")], [1, 1]]])
    assert str(e.value) == 'roads[2]: road.loop[1][1]: invalid literal "NaN" (NaN and Infinity are not JSON numbers)'
    with pytest.raises(TypeError) as e:
        roadloop.validate_many([good, None])
    assert str(e.value).startswith("roads[1]: road: expected an (n, 2) array")
    with pytest.raises(ValueError) as e:
        roadloop.validate_many([good, {"type": "LineString", "coordinates": []}])
    assert str(e.value).startswith('roads[1]: type: "LineString" is not supported')
    with pytest.raises(TypeError):
        roadloop.validate_many(5)
    with pytest.raises(ValueError) as e:
        roadloop.validate_many([good], jobs=-1)
    assert str(e.value) == "jobs must be >= 0 (0: all cores), got -1"
    with pytest.raises(TypeError):
        roadloop.validate_many([good], jobs=1.5)
