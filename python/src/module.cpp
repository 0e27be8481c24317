// The Python module `roadloop` (SPEC section 8): validate, triangulate, preview, load, check
// and validate_many over the C++ libraries, with the CLI's numbers, keys and messages. Input
// conversion holds the GIL; the geometry, the reader and the checks run without it.
#include "input.hpp"
#include "many.hpp"
#include "output.hpp"

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/io.hpp"
#include "roadloop/scene/report.hpp"
#include "roadloop/scene/road_check.hpp"

#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <string>

namespace roadloop::python {
namespace {

constexpr double kMaxPreviewPoints = 1e7;

// roadloop.InvalidRoad, defined in Python when the module loads; never freed.
PyObject* gInvalidRoad = nullptr;

geometry::Validation validateRoad(const geometry::Road& road) {
  py::gil_scoped_release release;
  return geometry::validate(road);
}

/// Raises InvalidRoad for an invalid road: the first problem in the message, all in .problems.
void requireValid(const geometry::Validation& v) {
  if (v.valid) return;
  py::list problems;
  for (const geometry::Problem& p : v.problems) problems.append(toPython(scene::problemJson(p)));
  std::string message = "invalid road";
  if (!v.problems.empty()) {
    const geometry::Problem& first = v.problems.front();
    message += ": " + std::string(geometry::kindName(first.kind)) + ": " + first.message;
    if (v.problems.size() > 1)
      message += " (and " + std::to_string(v.problems.size() - 1) + " more: see .problems)";
  }
  const py::object error =
      py::reinterpret_borrow<py::object>(gInvalidRoad)(py::str(message), problems);
  PyErr_SetObject(gInvalidRoad, error.ptr());
  throw py::error_already_set();
}

/// A scene read from a file, the reader's errors as ValueError (OSError when unreadable).
scene::Scene loadFile(const std::string& path) {
  try {
    py::gil_scoped_release release;
    return scene::loadScene(path);
  } catch (const scene::FileError& e) {
    if (e.kind() == scene::FileError::Kind::Read) {
      PyErr_SetString(PyExc_OSError, e.what());
      throw py::error_already_set();
    }
    throw py::value_error(e.what());
  }
}

/// os.fspath(path) as text, or nullopt when `value` is no path.
std::optional<std::string> pathOf(py::handle value) {
  if (!py::isinstance<py::str>(value) && !py::hasattr(value, "__fspath__")) return std::nullopt;
  const py::object path = py::module_::import("os").attr("fsdecode")(value);
  return path.cast<std::string>();
}

py::object validate(py::handle road, py::handle holes) {
  const scene::Scene s = sceneFromPython(road, holes);
  scene::ValidateResult result;
  {
    py::gil_scoped_release release;
    result = scene::validateScene(s);
  }
  return toPython(scene::validateJson(s, result));
}

py::tuple triangulate(py::handle road, py::handle holes) {
  const scene::Scene s = sceneFromPython(road, holes);
  requireValid(validateRoad(s.road));
  geometry::Triangulation t;
  {
    py::gil_scoped_release release;
    t = geometry::triangulate(s.road);
  }
  return py::make_tuple(pointArray(std::move(t.vertices)), triangleArray(std::move(t.triangles)));
}

py::list preview(py::handle road, py::handle holes, py::handle level, py::handle corners) {
  if (!PyLong_Check(level.ptr()) || PyBool_Check(level.ptr()))
    throw py::type_error("level: expected an integer 0..6, got " +
                         std::string(Py_TYPE(level.ptr())->tp_name));
  const py::int_ levelValue = py::reinterpret_borrow<py::int_>(level);
  long k = PyLong_AsLong(levelValue.ptr());
  if (k == -1 && PyErr_Occurred()) PyErr_Clear(), k = -1;
  if (k < 0 || k > geometry::kMaxPreviewLevel) {
    throw py::value_error("level " + py::str(level).cast<std::string>() +
                          " is not a level: must be an integer 0..6");
  }
  scene::Scene s = sceneFromPython(road, holes);
  if (!corners.is_none()) s.road.corners = cornersFromPython(corners, s.road);
  requireValid(validateRoad(s.road));
  const double points = static_cast<double>(s.road.vertexCount()) * static_cast<double>(1L << k);
  if (points > kMaxPreviewPoints) {
    throw py::value_error("level " + std::to_string(k) + " gives " +
                          py::repr(py::float_(points)).cast<std::string>() +
                          " preview points, more than 10^7: lower the level");
  }
  geometry::PreviewOptions options;
  options.level = static_cast<int>(k);
  geometry::Preview p;
  {
    py::gil_scoped_release release;
    p = geometry::preview(s.road, options);
  }
  py::list rings;
  for (geometry::Ring& ring : p.rings) rings.append(pointArray(std::move(ring)));
  return rings;
}

py::object load(py::handle path) {
  const std::optional<std::string> file = pathOf(path);
  if (!file) {
    throw py::type_error("path: expected a str or os.PathLike, got " +
                         std::string(Py_TYPE(path.ptr())->tp_name));
  }
  const scene::Scene s = loadFile(*file);
  std::string text;
  {
    py::gil_scoped_release release;
    text = scene::serializeScene(s);
  }
  return py::module_::import("json").attr("loads")(py::str(text));
}

/// A finite number option, else a ValueError in the CLI's words.
double numberOption(py::handle value, const char* name) {
  if (PyBool_Check(value.ptr()) || !(PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr())))
    throw py::type_error(std::string(name) + ": expected a number, got " +
                         Py_TYPE(value.ptr())->tp_name);
  return value.cast<double>();
}

py::object check(py::handle sceneArg, py::handle rate, py::handle until) {
  scene::CheckOptions options;
  if (!rate.is_none()) options.rateHz = numberOption(rate, "rate");
  if (!until.is_none()) options.until = numberOption(until, "until");
  scene::Scene s;
  if (const std::optional<std::string> file = pathOf(sceneArg)) {
    s = loadFile(*file);
  } else if (PyDict_Check(sceneArg.ptr())) {
    s = sceneFromDict(sceneArg);
  } else {
    throw py::type_error("scene: expected a path or a scene dict, got " +
                         std::string(Py_TYPE(sceneArg.ptr())->tp_name));
  }
  scene::CheckResult result;
  try {
    py::gil_scoped_release release;
    result = scene::checkRoad(s, options);
  } catch (const scene::CheckError& e) {
    throw py::value_error(e.what());
  }
  return toPython(scene::checkJson(result));
}

constexpr const char* kModuleDoc =
    R"(roadloop: road polygons checked, filled and smoothed (SPEC section 8).

The same numbers as the `roadloop` command: validate() gives the keys of
`roadloop validate --json`, check() those of `roadloop check --json`.

A road is an (n, 2) array-like of x, y (with `holes`, a list of such), a shapely
Polygon or any object with a __geo_interface__ of type Polygon, or a GeoJSON dict
(a Polygon, a Feature holding one, or a FeatureCollection of one such Feature).
Numpy float64 arrays are read in place, any strides; integer and other float
dtypes are converted; other dtypes (bool, complex, object, strings) raise
TypeError. Coordinates must be finite with magnitude at most 1e15.

Bad input raises TypeError (a value of the wrong type) or ValueError (wrong shape
or number) whose message is the scene reader's `PATH: what is wrong`, the path
being the one of the same value in a scene file (road.loop[3][0]) or a GeoJSON
object (coordinates[0][3][0]). The work runs without the GIL.)";

constexpr const char* kInvalidRoadSource = R"(
class InvalidRoad(ValueError):
    """The road is invalid, so it cannot be triangulated or smoothed.

    str() names the first problem; .problems holds every problem as the dicts
    validate() reports (kind, ring or rings, vertices or edges, point, message).
    """

    def __init__(self, message, problems=()):
        super().__init__(message)
        self.problems = list(problems)

    def __reduce__(self):
        return (type(self), (str(self), self.problems))
)";

}  // namespace
}  // namespace roadloop::python

PYBIND11_MODULE(roadloop, m) {
  using namespace roadloop::python;
  m.doc() = kModuleDoc;
  m.attr("__version__") = ROADLOOP_VERSION;
  py::exec(kInvalidRoadSource, m.attr("__dict__"));
  gInvalidRoad = m.attr("InvalidRoad").ptr();
  Py_INCREF(gInvalidRoad);  // the module is never unloaded
  defineInputHelpers(m);

  m.def("validate", &validate, py::arg("road"), py::arg("holes") = py::none(),
        R"(Check a road: every problem, exactly, and the summary figures.

Returns the dict `roadloop validate --json` prints: valid, orientation ("ccw",
"cw" or None), vertices, area, perimeter, problems (SPEC section 4), warnings
(off_road and speed_clamped, for a dict with cars) and rings. An invalid road is
data, not an error: valid is False and problems says why.

road: an (n, 2) array-like (then holes: None or a list of such), a shapely
Polygon, an object with __geo_interface__, a GeoJSON dict, or a scene dict (as
load() returns; its cars are checked as `roadloop validate` checks them).
Raises TypeError or ValueError for bad input (see the module's doc).)");

  m.def("triangulate", &triangulate, py::arg("road"), py::arg("holes") = py::none(),
        R"(Fill a valid road with CGAL's constrained Delaunay triangles.

Returns (vertices, triangles): a float64 (m, 2) array of the distinct input
points and an int32 (t, 3) array of counter-clockwise triangles indexing them,
inside the road only; their areas sum to the road's area. Both arrays own their
memory (no copy was made). Raises InvalidRoad (a ValueError; .problems lists
the problems) for an invalid road, TypeError or ValueError for bad input.)");

  m.def("preview", &preview, py::arg("road"), py::arg("holes") = py::none(), py::arg("level") = 3,
        py::arg("corners") = py::none(),
        R"(The smooth preview: OpenSubdiv's limit of each ring of a valid road.

Returns a list with one float64 (n * 2**level, 2) array per ring (the loop
first): point m is the closed uniform cubic B-spline of the ring's vertices at
parameter m / 2**level counted from vertex 0. level: an integer 0..6 (else
ValueError; TypeError for a non-integer); more than 10^7 points is refused with
a ValueError. corners: None (the road's own, from a scene or GeoJSON dict; else
none) or a list of {"ring": r, "vertex": i, "sharpness": s} dicts that replaces
them (SPEC section 7: s from 0, the B-spline, to 10, the vertex interpolated with
a corner); bad entries raise ValueError with the reader's message, the path
starting `corners`. Raises InvalidRoad for an invalid road.)");

  m.def("load", &load, py::arg("path"),
        R"(Read a scene file (scene v1 JSON, or GeoJSON for a name ending in .geojson).

Returns the scene as read and checked, as a scene v1 dict (format, version,
road, cars, settings, unknown keys kept), which check() and validate() accept.
Raises ValueError with the reader's line `FILE:LINE:COL: PATH: what is wrong`,
OSError (`FILE: cannot read: REASON`) for a file that cannot be read, TypeError
when path is not a str or os.PathLike.)");

  m.def("check", &check, py::arg("scene"), py::kw_only(), py::arg("rate") = py::none(),
        py::arg("until") = py::none(),
        R"(Road checks of SPEC section 7: car bodies off the road, collisions,
least clearance per car and least radius of curvature per preview ring.

scene: a path (read as load() reads it) or a scene or GeoJSON dict. rate: samples
per second (default 60, at most 10^4); until: the horizon in seconds (default: the
longest car run). Returns the dict `roadloop check --json` prints. Raises
ValueError for bad options or too many samples (the CLI's message) and as load().)");

  m.def("validate_many", &validateMany, py::arg("roads"), py::arg("jobs") = 0,
        R"(validate() on each road of an iterable, on `jobs` threads (0: all cores).

Returns the list of validate()'s dicts, in input order. Each road is converted
with the GIL held (so generators and shapely objects are fine), then validated
without it, a bounded number of roads at a time. Bad input raises as validate()
does, the message starting `roads[i]: `; ValueError for jobs < 0.)");
}
