#pragma once
// Python values to scenes: an (n, 2) array-like road with holes, a shapely Polygon or any
// object with a __geo_interface__, a GeoJSON or scene dict. Errors name the JSON path the
// scene reader names for the same input written to a file, with the reader's words; there is
// no file, line or column. Everything here needs the GIL.

#include "roadloop/scene/io.hpp"
#include "roadloop/scene/scene.hpp"

#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <vector>

namespace roadloop::python {

namespace py = pybind11;

/// Most vertices a road from Python may have over all its rings (1.6 GB of points); more is
/// refused before anything is allocated (a broadcast view can claim any size).
inline constexpr std::size_t kMaxVertices = 100'000'000;

/// The scene `road` and `holes` stand for. An array-like road (numpy array, list of [x, y]
/// pairs, any sequence of sequences of numbers) is ring 0 and `holes` (None or a sequence of
/// such) the further rings, with the paths `road.loop[i][j]` and `road.holes[k][i][j]`; a
/// float64 array is read in place (any strides), integer and other float dtypes are converted,
/// every other dtype refused. A dict, a shapely Polygon or an object's `__geo_interface__` is
/// read as GeoJSON (paths such as `coordinates[0][3][0]`, or `geometry.coordinates...` for a
/// Feature; a closing point equal to the first is dropped), a dict with "format" as a scene
/// (cars included); `holes` must then be None. Throws py::type_error for a value of the wrong
/// Python type and py::value_error for a wrong shape, a non-finite number or one above 1e15.
scene::Scene sceneFromPython(py::handle road, py::handle holes);

/// A dict read by the scene reader: scene v1 when it has "format", else GeoJSON. Values that
/// are not JSON (numpy arrays and scalars, objects with __geo_interface__) are converted first;
/// NaN and Infinity are refused by the reader as in a file. Throws py::value_error with the
/// reader's `PATH: what`, py::type_error when the dict holds something JSON cannot.
scene::Scene sceneFromDict(py::handle dict);

/// The `corners` argument of preview(): a list of {"ring", "vertex", "sharpness"} dicts,
/// checked by the scene reader against the road's ring sizes, sorted by (ring, vertex).
/// Throws py::value_error with the reader's message, its path starting `corners`
/// (`corners[1].sharpness: sharpness must be a number from 0 to 10, got 11`), py::type_error
/// when the list holds something JSON cannot.
std::vector<geometry::Corner> cornersFromPython(py::handle corners, const geometry::Road& road);

/// Defines the module's private `_dict_json` (json.dumps converting numpy values and objects
/// with a __geo_interface__) that sceneFromDict uses; called once when the module loads.
void defineInputHelpers(py::module_& m);

/// The reader's message without a place: `PATH: what`, or `what` when there is no path.
std::string placelessMessage(const scene::FileError& error);

}  // namespace roadloop::python
