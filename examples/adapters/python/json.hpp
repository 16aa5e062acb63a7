/// @file
/// A JSON document of the library (the programs' --json reports) as Python values: objects as
/// dicts, arrays as lists, numbers as int or float (the same doubles), null as None; so that a
/// result's to_dict() equals json.load of the program's output (a number that is not finite is
/// None, as dump() writes it null).
#pragma once

#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace gapstiff::python {

namespace py = pybind11;

inline py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());  // as dump()
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const nlohmann::json& x : j) out.append(to_python(x));
      return std::move(out);
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = to_python(it.value());
      return std::move(out);
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  return py::none();
}

}  // namespace gapstiff::python
