#pragma once
// validate_many: validate() over an iterable of roads on a pool of threads, in input order,
// a bounded batch at a time (conversion with the GIL, validation without it).

#include <pybind11/pybind11.h>

namespace roadloop::python {

namespace py = pybind11;

/// The dicts of validate() for each road of `roads`, in order, on `jobs` threads (0: all
/// cores). Conversion errors are re-raised with `roads[i]: ` in front; ValueError for jobs < 0.
py::list validateMany(py::handle roads, py::handle jobs);

}  // namespace roadloop::python
