#include "input.hpp"

#include "roadloop/geometry/road.hpp"

#include <pybind11/eval.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <cstring>
#include <string_view>
#include <utility>

namespace roadloop::python {
namespace {

constexpr double kMaxMagnitude = 1e15;

// json.dumps with the conversions a dict of numpy values needs; set by defineInputHelpers.
PyObject* gDictJson = nullptr;

std::string at(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

[[noreturn]] void typeError(const std::string& path, const std::string& message) {
  throw py::type_error(path + ": " + message);
}

[[noreturn]] void valueError(const std::string& path, const std::string& message) {
  throw py::value_error(path + ": " + message);
}

bool isText(py::handle v) { return PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr()); }

bool isArray(py::handle v) { return py::isinstance<py::array>(v); }

/// Values that are no sequence of points or numbers, though some are iterable (text, dicts).
bool isScalar(py::handle v) {
  PyObject* p = v.ptr();
  return p == Py_None || PyBool_Check(p) || PyFloat_Check(p) || PyLong_Check(p) || isText(v) ||
         PyDict_Check(p) || (isArray(v) && py::reinterpret_borrow<py::array>(v).ndim() == 0);
}

/// What the JSON reader would call the value: "null", "a number", "an array", ...
std::string kindOf(py::handle v) {
  PyObject* p = v.ptr();
  if (p == Py_None) return "null";
  if (PyBool_Check(p)) return "a boolean";
  if (isArray(v)) {
    return py::reinterpret_borrow<py::array>(v).ndim() == 0 ? "a number" : "an array";
  }
  if (PyFloat_Check(p) || PyLong_Check(p)) return "a number";
  if (isText(v)) return "a string";
  if (PyDict_Check(p)) return "an object";
  if (PyList_Check(p) || PyTuple_Check(p)) return "an array";
  return std::string("a ") + Py_TYPE(p)->tp_name;
}

/// The text json.dumps writes for a number: what the reader quotes in "(got ...)".
std::string numberText(py::handle original, double value) {
  if (PyLong_Check(original.ptr()) && !PyBool_Check(original.ptr()))
    return py::str(original).cast<std::string>();
  return py::repr(py::float_(value)).cast<std::string>();
}

/// Refuses what the reader refuses in a coordinate: NaN, infinities, magnitudes above 1e15.
void checkNumber(double value, const std::string& path, py::handle original) {
  if (std::isnan(value))
    valueError(path, "invalid literal \"NaN\" (NaN and Infinity are not JSON numbers)");
  if (std::isinf(value)) {
    valueError(path, std::string("invalid literal \"") + (value < 0 ? "-Infinity" : "Infinity") +
                         "\" (NaN and Infinity are not JSON numbers)");
  }
  if (std::abs(value) > kMaxMagnitude) {
    valueError(path, "number out of range: magnitude above 1e15 (got " +
                         numberText(original, value) + ")");
  }
}

/// One coordinate: a Python float or int, a numpy scalar of a real dtype, or anything with
/// __float__ except text and booleans (which JSON would not take as a number).
double number(py::handle v, const std::string& path) {
  PyObject* p = v.ptr();
  double value = 0.0;
  if (PyFloat_Check(p)) {
    value = PyFloat_AS_DOUBLE(p);
  } else if (PyBool_Check(p)) {
    typeError(path, "expected a number, got a boolean");
  } else if (PyLong_Check(p)) {
    value = PyLong_AsDouble(p);
    if (value == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      valueError(path, "number out of range (too large for a double)");
    }
  } else {
    if (isArray(v) && py::reinterpret_borrow<py::array>(v).ndim() > 0)
      typeError(path, "expected a number, got an array");
    if (isArray(v) || PyObject_HasAttrString(p, "dtype") == 1) {  // numpy scalars
      const char kind = py::dtype::from_args(v.attr("dtype")).kind();
      if (kind == 'b') typeError(path, "expected a number, got a boolean");
      if (kind != 'f' && kind != 'i' && kind != 'u') {
        typeError(path, "expected a number, got " + kindOf(v) + " of dtype " +
                            py::str(v.attr("dtype")).cast<std::string>());
      }
    }
    const bool hasFloat = Py_TYPE(p)->tp_as_number && Py_TYPE(p)->tp_as_number->nb_float;
    if (isText(v) || PyComplex_Check(p) || !hasFloat)
      typeError(path, "expected a number, got " + kindOf(v));
    PyObject* f = PyNumber_Float(p);
    if (!f) {
      PyErr_Clear();
      typeError(path, "expected a number, got " + kindOf(v));
    }
    value = PyFloat_AS_DOUBLE(f);
    Py_DECREF(f);
  }
  checkNumber(value, path, v);
  return value;
}

/// Counts vertices against kMaxVertices before a ring of `n` more is allocated.
class VertexBudget {
 public:
  void take(std::size_t n, const std::string& path) {
    if (n > kMaxVertices - used_) {
      valueError(path, std::to_string(n) + " points; a road from Python has at most 10^8 vertices");
    }
    used_ += n;
  }

 private:
  std::size_t used_ = 0;
};

/// A sequence as a list or tuple (PySequence_Fast), or a TypeError saying what was expected.
py::object fastSequence(py::handle v, const std::string& path, const std::string& expected) {
  PyObject* seq = PySequence_Fast(v.ptr(), "");
  if (!seq) {
    PyErr_Clear();
    typeError(path, "expected " + expected + ", got " + kindOf(v));
  }
  return py::reinterpret_steal<py::object>(seq);
}

/// [x, y]: exactly two numbers (the reader's messages for other counts).
glm::dvec2 point(py::handle v, const std::string& path) {
  const std::string expected = "a point [x, y]";
  if (isScalar(v)) typeError(path, "expected " + expected + ", got " + kindOf(v));
  const py::object seq = fastSequence(v, path, expected);
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq.ptr());
  PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
  glm::dvec2 result{0.0, 0.0};
  for (Py_ssize_t i = 0; i < n; ++i) {
    if (i == 2) valueError(path, "a point must be [x, y]: got more than 2 numbers");
    const double c = number(items[i], at(path, static_cast<std::size_t>(i)));
    (i == 0 ? result.x : result.y) = c;
  }
  if (n != 2) {
    valueError(path, "a point must be [x, y]: got " + std::to_string(n) +
                         (n == 1 ? " number" : " numbers"));
  }
  return result;
}

/// A native float64 (n, 2) array read in place, any strides and alignment.
geometry::Ring ringFromFloat64(const py::array& a, const std::string& path) {
  const auto n = static_cast<std::size_t>(a.shape(0));
  const py::ssize_t s0 = a.strides(0);
  const py::ssize_t s1 = a.strides(1);
  const auto* base = static_cast<const char*>(a.data());
  geometry::Ring ring(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* row = base + static_cast<py::ssize_t>(i) * s0;
    std::memcpy(&ring[i].x, row, sizeof(double));
    std::memcpy(&ring[i].y, row + s1, sizeof(double));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(ring[i].x) || !std::isfinite(ring[i].y) ||
        std::abs(ring[i].x) > kMaxMagnitude || std::abs(ring[i].y) > kMaxMagnitude) {
      const std::string row = at(path, i);
      checkNumber(ring[i].x, at(row, 0), py::none());
      checkNumber(ring[i].y, at(row, 1), py::none());
    }
  }
  return ring;
}

/// A ring from a numpy array: (n, 2) of a real dtype fast, anything else through the
/// sequence reader, which stops at the first element of the wrong shape.
bool ringFromArray(const py::array& a, const std::string& path, VertexBudget& budget,
                   geometry::Ring& ring) {
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    typeError(path, "expected an array of [x, y] numbers, got a numpy array of dtype " +
                        py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() == 0) typeError(path, "expected an array of [x, y] points, got a number");
  if (a.shape(0) == 0) {
    ring.clear();
    return true;
  }
  if (a.ndim() != 2 || a.shape(1) != 2) return false;
  budget.take(static_cast<std::size_t>(a.shape(0)), path);
  if (py::isinstance<py::array_t<double>>(a)) {
    ring = ringFromFloat64(a, path);
  } else {
    // Integers, float32, float128, byte-swapped: one converted copy.
    ring = ringFromFloat64(py::array_t<double, py::array::forcecast>::ensure(a), path);
  }
  return true;
}

geometry::Ring ring(py::handle v, const std::string& path, VertexBudget& budget) {
  const std::string expected = "an array of [x, y] points";
  geometry::Ring result;
  if (isArray(v) &&
      ringFromArray(py::reinterpret_borrow<py::array>(v), path, budget, result)) {
    return result;
  }
  if (isScalar(v)) typeError(path, "expected " + expected + ", got " + kindOf(v));
  const py::object seq = fastSequence(v, path, expected);
  const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(seq.ptr()));
  PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
  budget.take(n, path);
  result.reserve(n);
  for (std::size_t i = 0; i < n; ++i) result.push_back(point(items[i], at(path, i)));
  return result;
}

/// The reader's text of the dict, or a TypeError for what JSON cannot hold.
std::string dictJson(py::handle dict) {
  return py::reinterpret_borrow<py::object>(gDictJson)(dict).cast<std::string>();
}

scene::Scene parseDict(py::handle dict, bool sceneDict) {
  const std::string text = dictJson(dict);
  try {
    py::gil_scoped_release release;
    return scene::parseScene(text, "",
                             sceneDict ? scene::InputFormat::Scene : scene::InputFormat::GeoJson);
  } catch (const scene::FileError& e) {
    throw py::value_error(placelessMessage(e));
  }
}

/// A shapely Polygon's rings as arrays (numpy over each ring's coords, x and y only), each read
/// like a GeoJSON ring: the closing point dropped, paths `coordinates[r][i][j]`.
scene::Scene sceneFromShapely(py::handle polygon) {
  const py::object asarray = py::module_::import("numpy").attr("asarray");
  scene::Scene s;
  VertexBudget budget;
  const auto addRing = [&](py::handle linearRing) {
    const std::string path = at("coordinates", s.road.rings.size());
    py::array coords = asarray(linearRing.attr("coords"), py::arg("dtype") = "float64");
    if (coords.ndim() == 2 && coords.shape(1) > 2) {
      coords = coords[py::make_tuple(py::slice(py::none(), py::none(), py::none()),
                                     py::slice(0, 2, 1))];  // a z is ignored, as GeoJSON's
    }
    geometry::Ring r;
    if (!ringFromArray(coords, path, budget, r)) typeError(path, "unexpected coordinates array");
    if (r.size() >= 2 && r.front() == r.back()) r.pop_back();
    s.road.rings.push_back(std::move(r));
  };
  if (polygon.attr("is_empty").cast<bool>()) {
    s.road.rings.emplace_back();  // as the reader takes "coordinates": []
    return s;
  }
  addRing(polygon.attr("exterior"));
  for (py::handle interior : polygon.attr("interiors")) addRing(interior);
  return s;
}

bool isShapelyPolygon(py::handle v) {
  const py::handle type = reinterpret_cast<PyObject*>(Py_TYPE(v.ptr()));
  const py::object module = py::getattr(type, "__module__", py::none());
  if (!py::isinstance<py::str>(module)) return false;
  const std::string name = module.cast<std::string>();
  return std::string_view(Py_TYPE(v.ptr())->tp_name) == "Polygon" &&
         (name == "shapely.geometry.polygon" || name == "shapely");
}

}  // namespace

std::string placelessMessage(const scene::FileError& error) {
  return error.path().empty() ? error.message() : error.path() + ": " + error.message();
}

scene::Scene sceneFromDict(py::handle dict) {
  if (!PyDict_Check(dict.ptr())) typeError("scene", "expected a dict, got " + kindOf(dict));
  return parseDict(dict, PyDict_Contains(dict.ptr(), py::str("format").ptr()) == 1);
}

scene::Scene sceneFromPython(py::handle road, py::handle holes) {
  const bool geo = PyDict_Check(road.ptr()) || py::hasattr(road, "__geo_interface__");
  if (geo) {
    if (!holes.is_none()) {
      typeError("holes", "only an array road takes holes; a Polygon or a GeoJSON dict carries "
                         "its own");
    }
    if (PyDict_Check(road.ptr())) return sceneFromDict(road);
    if (isShapelyPolygon(road)) return sceneFromShapely(road);
    const py::object geometry = road.attr("__geo_interface__");
    if (!PyDict_Check(geometry.ptr())) {
      typeError("__geo_interface__", "expected a GeoJSON dict, got " + kindOf(geometry));
    }
    return parseDict(geometry, false);
  }
  if (road.is_none()) {
    typeError("road", "expected an (n, 2) array of points, a Polygon or a GeoJSON dict, got None");
  }
  scene::Scene s;
  VertexBudget budget;
  s.road.rings.push_back(ring(road, "road.loop", budget));
  if (!holes.is_none()) {
    const std::string path = "road.holes";
    if (isScalar(holes))
      typeError(path, "expected an array of rings, got " + kindOf(holes));
    const py::object seq = fastSequence(holes, path, "an array of rings");
    const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(seq.ptr()));
    PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
    for (std::size_t k = 0; k < n; ++k) s.road.rings.push_back(ring(items[k], at(path, k), budget));
  }
  return s;
}

void defineInputHelpers(py::module_& m) {
  py::exec(R"(
import json as _json

def _json_default(value):
    tolist = getattr(value, "tolist", None)  # numpy arrays and scalars
    if tolist is not None:
        return tolist()
    geometry = getattr(value, "__geo_interface__", None)
    if geometry is not None:
        return geometry
    raise TypeError(f"a {type(value).__name__} is not JSON: a scene or GeoJSON dict holds "
                    "dicts, lists, numbers, strings, booleans and None")

def _dict_json(value):
    return _json.dumps(value, allow_nan=True, default=_json_default)
)",
           m.attr("__dict__"));
  gDictJson = m.attr("_dict_json").ptr();
  Py_INCREF(gDictJson);  // lives as long as the process: the module is never unloaded
}

}  // namespace roadloop::python
