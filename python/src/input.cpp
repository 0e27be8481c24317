#include "input.hpp"

#include "roadloop/geometry/road.hpp"

#include <pybind11/eval.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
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

/// A coordinate's JSON path, `RING[i][j]`, built only when an error needs it: most calls
/// succeed, and building it for every coordinate costs more than reading them.
struct Where {
  const std::string& ring;
  std::size_t i = 0;
  std::size_t j = 0;
  std::string str() const { return at(at(ring, i), j); }
};

[[noreturn]] void typeError(const std::string& path, const std::string& message) {
  throw py::type_error(path + ": " + message);
}

[[noreturn]] void valueError(const std::string& path, const std::string& message) {
  throw py::value_error(path + ": " + message);
}

bool isText(py::handle v) {
  return PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr());
}

bool isArray(py::handle v) {
  return py::isinstance<py::array>(v);
}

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
void checkNumber(double value, const Where& where, py::handle original) {
  if (std::isnan(value))
    valueError(where.str(), "invalid literal \"NaN\" (NaN and Infinity are not JSON numbers)");
  if (std::isinf(value)) {
    valueError(where.str(), std::string("invalid literal \"") +
                                (value < 0 ? "-Infinity" : "Infinity") +
                                "\" (NaN and Infinity are not JSON numbers)");
  }
  if (std::abs(value) > kMaxMagnitude) {
    valueError(where.str(), "number out of range: magnitude above 1e15 (got " +
                                numberText(original, value) + ")");
  }
}

/// One coordinate: a Python float or int, a numpy scalar of a real dtype, or anything with
/// __float__ except text and booleans (which JSON would not take as a number).
double number(py::handle v, const Where& where) {
  PyObject* p = v.ptr();
  double value = 0.0;
  if (PyFloat_Check(p)) {
    value = PyFloat_AS_DOUBLE(p);
  } else if (PyBool_Check(p)) {
    typeError(where.str(), "expected a number, got a boolean");
  } else if (PyLong_Check(p)) {
    value = PyLong_AsDouble(p);
    if (value == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      valueError(where.str(), "number out of range (too large for a double)");
    }
  } else {
    if (isArray(v) && py::reinterpret_borrow<py::array>(v).ndim() > 0)
      typeError(where.str(), "expected a number, got an array");
    if (isArray(v) || PyObject_HasAttrString(p, "dtype") == 1) {  // numpy scalars
      const char kind = py::dtype::from_args(v.attr("dtype")).kind();
      if (kind == 'b') typeError(where.str(), "expected a number, got a boolean");
      if (kind != 'f' && kind != 'i' && kind != 'u') {
        typeError(where.str(), "expected a number, got " + kindOf(v) + " of dtype " +
                                   py::str(v.attr("dtype")).cast<std::string>());
      }
    }
    const bool hasFloat = Py_TYPE(p)->tp_as_number && Py_TYPE(p)->tp_as_number->nb_float;
    if (isText(v) || PyComplex_Check(p) || !hasFloat)
      typeError(where.str(), "expected a number, got " + kindOf(v));
    PyObject* f = PyNumber_Float(p);
    if (!f) {
      PyErr_Clear();
      typeError(where.str(), "expected a number, got " + kindOf(v));
    }
    value = PyFloat_AS_DOUBLE(f);
    Py_DECREF(f);
  }
  checkNumber(value, where, v);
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
glm::dvec2 point(py::handle v, const std::string& ringPath, std::size_t index) {
  if (isScalar(v)) typeError(at(ringPath, index), "expected a point [x, y], got " + kindOf(v));
  const py::object seq = fastSequence(v, at(ringPath, index), "a point [x, y]");
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq.ptr());
  PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
  glm::dvec2 result{0.0, 0.0};
  for (Py_ssize_t i = 0; i < n; ++i) {
    if (i == 2) valueError(at(ringPath, index), "a point must be [x, y]: got more than 2 numbers");
    const double c = number(items[i], Where{ringPath, index, static_cast<std::size_t>(i)});
    (i == 0 ? result.x : result.y) = c;
  }
  if (n != 2) {
    valueError(at(ringPath, index), "a point must be [x, y]: got " + std::to_string(n) +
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
      checkNumber(ring[i].x, Where{path, i, 0}, py::none());
      checkNumber(ring[i].y, Where{path, i, 1}, py::none());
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
  if (isArray(v) && ringFromArray(py::reinterpret_borrow<py::array>(v), path, budget, result)) {
    return result;
  }
  if (isScalar(v)) typeError(path, "expected " + expected + ", got " + kindOf(v));
  const py::object seq = fastSequence(v, path, expected);
  const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(seq.ptr()));
  PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
  budget.take(n, path);
  result.reserve(n);
  for (std::size_t i = 0; i < n; ++i) result.push_back(point(items[i], path, i));
  return result;
}

/// The reader's text of the dict, or a TypeError for what JSON cannot hold.
std::string dictJson(py::handle dict) {
  return py::reinterpret_borrow<py::object>(gDictJson)(dict).cast<std::string>();
}

/// A bare GeoJSON Polygon, {"type": "Polygon", "coordinates": [...]} and nothing else (what
/// __geo_interface__ gives), read directly as the reader reads it: a closing point equal to
/// the first dropped, numbers beyond x and y ignored but still numbers. Nullopt for anything
/// else and for any defect: the reader then reads the dict, and its message is the error.
std::optional<scene::Scene> polygonDict(py::handle dict) {
  PyObject* d = dict.ptr();
  if (PyDict_Size(d) != 2) return std::nullopt;
  PyObject* type = PyDict_GetItemString(d, "type");  // borrowed
  PyObject* coordinates = PyDict_GetItemString(d, "coordinates");
  if (!type || !coordinates || !PyUnicode_Check(type) ||
      PyUnicode_CompareWithASCIIString(type, "Polygon") != 0) {
    return std::nullopt;
  }
  const auto isList = [](PyObject* v) { return PyList_Check(v) || PyTuple_Check(v); };
  try {
    if (!isList(coordinates)) return std::nullopt;
    const py::object rings = fastSequence(coordinates, "coordinates", "rings");
    scene::Scene s;
    VertexBudget budget;
    const std::string unused;
    for (Py_ssize_t r = 0; r < PySequence_Fast_GET_SIZE(rings.ptr()); ++r) {
      PyObject* ringObject = PySequence_Fast_GET_ITEM(rings.ptr(), r);
      if (!isList(ringObject)) return std::nullopt;
      const py::object positions = fastSequence(ringObject, unused, "positions");
      const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(positions.ptr()));
      budget.take(n, unused);
      geometry::Ring ring;
      ring.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        PyObject* position = PySequence_Fast_GET_ITEM(positions.ptr(), static_cast<Py_ssize_t>(i));
        if (!isList(position)) return std::nullopt;
        const py::object values = fastSequence(position, unused, "numbers");
        const Py_ssize_t count = PySequence_Fast_GET_SIZE(values.ptr());
        if (count < 2) return std::nullopt;
        PyObject** items = PySequence_Fast_ITEMS(values.ptr());
        ring.push_back({number(items[0], Where{unused}), number(items[1], Where{unused})});
        for (Py_ssize_t k = 2; k < count; ++k) {  // an altitude: any number JSON can hold
          if (!PyFloat_Check(items[k]) && !(PyLong_Check(items[k]) && !PyBool_Check(items[k])))
            return std::nullopt;
          const double v =
              PyFloat_Check(items[k]) ? PyFloat_AS_DOUBLE(items[k]) : PyLong_AsDouble(items[k]);
          if (v == -1.0 && PyErr_Occurred()) {  // an int too large for a double
            PyErr_Clear();
            return std::nullopt;
          }
          if (!std::isfinite(v)) return std::nullopt;
        }
      }
      if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
      s.road.rings.push_back(std::move(ring));
    }
    if (s.road.rings.empty()) s.road.rings.emplace_back();  // as the reader reads "coordinates": []
    s.geojson = scene::GeoJsonSource{};
    s.geojson->kind = scene::GeoJsonSource::Kind::Polygon;
    s.geojson->polygon = scene::Extra::object({{"type", nullptr}, {"coordinates", nullptr}});
    return s;
  } catch (const py::builtin_exception&) {
    return std::nullopt;
  } catch (const py::error_already_set&) {
    return std::nullopt;
  }
}

scene::Scene parseDict(py::handle dict, bool sceneDict) {
  if (!sceneDict) {
    if (std::optional<scene::Scene> s = polygonDict(dict)) return std::move(*s);
  }
  const std::string text = dictJson(dict);
  try {
    py::gil_scoped_release release;
    return scene::parseScene(text, "",
                             sceneDict ? scene::InputFormat::Scene : scene::InputFormat::GeoJson);
  } catch (const scene::FileError& e) {
    throw py::value_error(placelessMessage(e));
  }
}

/// Reads little- or big-endian WKB (ISO or EWKB flags) of one Polygon; false for anything else.
class WkbPolygon {
 public:
  explicit WkbPolygon(std::string_view bytes) : bytes_(bytes) {}

  /// The rings, x and y of each point (z and m skipped), nothing dropped yet.
  bool read(std::vector<geometry::Ring>& rings, VertexBudget& budget) {
    std::uint8_t order = 0;
    if (!byte(order) || order > 1) return false;
    swap_ = order != kHostLittle;
    std::uint32_t type = 0;
    if (!u32(type)) return false;
    const std::uint32_t base = type & 0x0FFFFFFFu;  // EWKB flags above, ISO thousands below
    const std::uint32_t iso = base / 1000;
    if (base % 1000 != 3 || iso > 3) return false;
    const bool z = (type & 0x80000000u) != 0 || iso == 1 || iso == 3;
    const bool m = (type & 0x40000000u) != 0 || iso == 2 || iso == 3;
    if ((type & 0x20000000u) != 0) {
      std::uint32_t srid = 0;
      if (!u32(srid)) return false;
    }
    const std::size_t dims = 2 + (z ? 1 : 0) + (m ? 1 : 0);
    std::uint32_t count = 0;
    if (!u32(count)) return false;
    for (std::uint32_t r = 0; r < count; ++r) {
      std::uint32_t n = 0;
      if (!u32(n) || n > (bytes_.size() - pos_) / (8 * dims)) return false;
      budget.take(n, at("coordinates", r));
      geometry::Ring ring(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        ring[i] = {f64(), f64()};
        pos_ += 8 * (dims - 2);
      }
      rings.push_back(std::move(ring));
    }
    return pos_ == bytes_.size();
  }

 private:
  static constexpr std::uint8_t kHostLittle = std::endian::native == std::endian::little ? 1 : 0;

  bool byte(std::uint8_t& out) {
    if (pos_ + 1 > bytes_.size()) return false;
    out = static_cast<std::uint8_t>(bytes_[pos_++]);
    return true;
  }
  template <class T>
  T raw() {
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    if (swap_) {
      auto* p = reinterpret_cast<unsigned char*>(&v);
      std::reverse(p, p + sizeof v);
    }
    return v;
  }
  bool u32(std::uint32_t& out) {
    if (pos_ + 4 > bytes_.size()) return false;
    out = raw<std::uint32_t>();
    return true;
  }
  double f64() { return raw<double>(); }  // bounds checked per ring

  std::string_view bytes_;
  std::size_t pos_ = 0;
  bool swap_ = false;
};

/// A shapely Polygon's rings, each read like a GeoJSON ring (the closing point dropped, z
/// ignored, paths `coordinates[r][i][j]`): from its WKB, one GEOS call; through numpy over
/// each ring's coords if the WKB is not a plain Polygon.
scene::Scene sceneFromShapely(py::handle polygon) {
  scene::Scene s;
  VertexBudget budget;
  const py::bytes wkb = polygon.attr("wkb");
  if (!WkbPolygon(std::string_view(wkb)).read(s.road.rings, budget)) {
    s.road.rings.clear();
    budget = VertexBudget{};
    const py::object asarray = py::module_::import("numpy").attr("asarray");
    const auto addRing = [&](py::handle linearRing) {
      const std::string path = at("coordinates", s.road.rings.size());
      py::array coords = asarray(linearRing.attr("coords"), py::arg("dtype") = "float64");
      if (coords.ndim() == 2 && coords.shape(1) > 2) {
        coords = coords[py::make_tuple(py::slice(py::none(), py::none(), py::none()),
                                       py::slice(0, 2, 1))];  // a z is ignored, as GeoJSON's
      }
      geometry::Ring r;
      if (!ringFromArray(coords, path, budget, r)) typeError(path, "unexpected coordinates array");
      s.road.rings.push_back(std::move(r));
    };
    if (!polygon.attr("is_empty").cast<bool>()) {
      addRing(polygon.attr("exterior"));
      for (py::handle interior : polygon.attr("interiors")) addRing(interior);
    }
  }
  for (std::size_t r = 0; r < s.road.rings.size(); ++r) {
    geometry::Ring& ring = s.road.rings[r];
    const std::string path = at("coordinates", r);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!std::isfinite(ring[i].x) || !std::isfinite(ring[i].y) ||
          std::abs(ring[i].x) > kMaxMagnitude || std::abs(ring[i].y) > kMaxMagnitude) {
        checkNumber(ring[i].x, Where{path, i, 0}, py::none());
        checkNumber(ring[i].y, Where{path, i, 1}, py::none());
      }
    }
    if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
  }
  if (s.road.rings.empty()) s.road.rings.emplace_back();  // as the reader takes "coordinates": []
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
  const auto refuseHoles = [&] {
    if (!holes.is_none()) {
      typeError("holes",
                "only an array road takes holes; a Polygon or a GeoJSON dict carries "
                "its own");
    }
  };
  if (PyDict_Check(road.ptr())) {
    refuseHoles();
    return sceneFromDict(road);
  }
  if (isShapelyPolygon(road)) {  // before __geo_interface__, which shapely builds on each call
    refuseHoles();
    return sceneFromShapely(road);
  }
  const bool plain = isArray(road) || PyList_Check(road.ptr()) || PyTuple_Check(road.ptr());
  const py::object geometry =
      plain ? py::object(py::none()) : py::getattr(road, "__geo_interface__", py::none());
  if (!geometry.is_none()) {
    refuseHoles();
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
    if (isScalar(holes)) typeError(path, "expected an array of rings, got " + kindOf(holes));
    const py::object seq = fastSequence(holes, path, "an array of rings");
    const auto n = static_cast<std::size_t>(PySequence_Fast_GET_SIZE(seq.ptr()));
    PyObject** items = PySequence_Fast_ITEMS(seq.ptr());
    for (std::size_t k = 0; k < n; ++k) s.road.rings.push_back(ring(items[k], at(path, k), budget));
  }
  return s;
}

std::vector<geometry::Corner> cornersFromPython(py::handle corners, const geometry::Road& road) {
  // The reader checks corners against ring sizes only: a scene of that many placeholder points
  // per ring gets its exact checks and messages, with no second copy of its rules here.
  const auto placeholder = [](std::string& text, std::size_t n) {
    text += '[';
    for (std::size_t i = 0; i < n; ++i) text += i ? ",[0,0]" : "[0,0]";
    text += ']';
  };
  std::string text = R"({"format":"roadloop-scene","version":1,"road":{"loop":)";
  placeholder(text, road.rings.empty() ? 0 : road.rings[0].size());
  text += R"(,"holes":[)";
  for (std::size_t r = 1; r < road.rings.size(); ++r) {
    if (r > 1) text += ',';
    placeholder(text, road.rings[r].size());
  }
  text += R"(],"corners":)" + dictJson(corners) + "}}";
  try {
    py::gil_scoped_release release;
    return scene::parseScene(text, "", scene::InputFormat::Scene).road.corners;
  } catch (const scene::FileError& e) {
    std::string message = placelessMessage(e);
    constexpr std::string_view kPrefix = "road.corners";  // the argument is called corners
    if (std::string_view(message).substr(0, kPrefix.size()) == kPrefix)
      message.erase(0, std::string_view("road.").size());
    throw py::value_error(message);
  }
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
