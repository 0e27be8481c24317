"""roadloop: road polygons checked, filled and smoothed (SPEC section 8).

Stub for editors and type checkers; the module itself is roadloop.*.so beside it.
"""

import os
from typing import Any, Iterable, Mapping, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class _GeoInterface(Protocol):
    @property
    def __geo_interface__(self) -> Mapping[str, Any]: ...

#: An (n, 2) array-like of x, y: a numpy array (float64 read in place; integer and other
#: float dtypes converted) or a sequence of [x, y] pairs.
Points = Union[npt.ArrayLike, Sequence[Sequence[float]]]
#: A road: points (holes given apart), a shapely Polygon or any object with a
#: __geo_interface__ of type Polygon, a GeoJSON dict (Polygon, Feature, FeatureCollection of
#: one), or a scene dict as load() returns.
Road = Union[Points, _GeoInterface, Mapping[str, Any]]

class InvalidRoad(ValueError):
    """The road is invalid; .problems holds validate()'s problem dicts."""

    problems: list[dict[str, Any]]
    def __init__(self, message: str, problems: Iterable[dict[str, Any]] = ...) -> None: ...

def validate(road: Road, holes: Optional[Sequence[Points]] = None) -> dict[str, Any]:
    """The dict of `roadloop validate --json`: valid, orientation, vertices, area, perimeter,
    problems, warnings, rings. Raises TypeError/ValueError for bad input."""

def triangulate(
    road: Road, holes: Optional[Sequence[Points]] = None
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]:
    """(vertices (m, 2) float64, triangles (t, 3) int32, counter-clockwise). Raises
    InvalidRoad for an invalid road."""

def preview(
    road: Road,
    holes: Optional[Sequence[Points]] = None,
    level: int = 3,
    corners: Optional[Sequence[Mapping[str, Any]]] = None,
) -> list[npt.NDArray[np.float64]]:
    """One (n * 2**level, 2) float64 array per ring, the loop first. level 0..6; corners a
    list of {"ring", "vertex", "sharpness"} dicts (None: the road's own). Raises InvalidRoad
    for an invalid road."""

def load(path: Union[str, os.PathLike[str]]) -> dict[str, Any]:
    """The scene file as read and checked, as a scene v1 dict. Raises ValueError with the
    reader's FILE:LINE:COL: PATH: what line, OSError for a file that cannot be read."""

def check(
    scene: Union[str, os.PathLike[str], Mapping[str, Any]],
    *,
    rate: Optional[float] = None,
    until: Optional[float] = None,
) -> dict[str, Any]:
    """The dict of `roadloop check --json` (SPEC section 7)."""

def validate_many(roads: Iterable[Road], jobs: int = 0) -> list[dict[str, Any]]:
    """validate() on each road, in order, on `jobs` threads (0: all cores)."""
