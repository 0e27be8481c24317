#pragma once
// C++ results to Python values: the CLI's JSON objects as dicts and lists (key order kept),
// and point and triangle arrays as numpy arrays over the C++ vectors themselves (no copy; the
// array owns the vector). Everything here needs the GIL.

#include "roadloop/geometry/road.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace roadloop::python {

namespace py = pybind11;

/// The JSON value as Python: null None, numbers int or float, objects dicts in key order.
py::object toPython(const nlohmann::ordered_json& value);

/// A float64 (n, 2) array owning the points.
py::array pointArray(std::vector<glm::dvec2>&& points);

/// An int32 (t, 3) array owning the triangles (indices below 2^31: a road has at most 10^8
/// vertices).
py::array triangleArray(std::vector<std::array<std::uint32_t, 3>>&& triangles);

}  // namespace roadloop::python
