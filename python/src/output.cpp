#include "output.hpp"

#include <memory>
#include <string>
#include <type_traits>

namespace roadloop::python {
namespace {

/// A numpy array of `Scalar` over the vector's storage, rows of `Columns`; the capsule that
/// owns the vector is the array's base, so the vector lives as long as the array.
template <class Scalar, std::size_t Columns, class Element>
py::array owningArray(std::vector<Element>&& elements) {
  static_assert(sizeof(Element) == Columns * sizeof(Scalar) && std::is_standard_layout_v<Element>);
  auto owned = std::make_unique<std::vector<Element>>(std::move(elements));
  const auto rows = static_cast<py::ssize_t>(owned->size());
  const void* data = owned->data();
  py::capsule base(owned.get(), [](void* p) { delete static_cast<std::vector<Element>*>(p); });
  owned.release();
  return py::array(
      py::dtype::of<Scalar>(), {rows, static_cast<py::ssize_t>(Columns)},
      {static_cast<py::ssize_t>(sizeof(Element)), static_cast<py::ssize_t>(sizeof(Scalar))}, data,
      base);
}

}  // namespace

py::object toPython(const nlohmann::ordered_json& value) {
  using Type = nlohmann::ordered_json::value_t;
  switch (value.type()) {
    case Type::null:
    case Type::discarded:
      return py::none();
    case Type::boolean:
      return py::bool_(value.get<bool>());
    case Type::number_integer:
      return py::int_(value.get<std::int64_t>());
    case Type::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case Type::number_float:
      return py::float_(value.get<double>());
    case Type::string:
      return py::str(value.get_ref<const std::string&>());
    case Type::array: {
      py::list list(value.size());
      std::size_t i = 0;
      for (const auto& element : value) list[i++] = toPython(element);
      return list;
    }
    case Type::object: {
      py::dict dict;
      for (const auto& [key, element] : value.items()) dict[py::str(key)] = toPython(element);
      return dict;
    }
    case Type::binary:
      break;
  }
  throw py::type_error("unexpected binary value in a report");
}

py::array pointArray(std::vector<glm::dvec2>&& points) {
  return owningArray<double, 2>(std::move(points));
}

py::array triangleArray(std::vector<std::array<std::uint32_t, 3>>&& triangles) {
  return owningArray<std::int32_t, 3>(std::move(triangles));
}

}  // namespace roadloop::python
