// Calibration data given as columns, made into the library's table (columns.hpp).
#include "columns.hpp"

#include <pybind11/numpy.h>

#include <array>
#include <charconv>
#include <gapstiff/errors.hpp>
#include <utility>
#include <vector>

namespace gapstiff::python {

namespace {

std::string type_name(py::handle h) { return py::str(h.get_type().attr("__name__")); }

/// The shortest text that reads back as x (std::to_chars).
std::string shortest_text(double x) {
  std::array<char, 32> buffer{};
  const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x).ptr;
  return {buffer.data(), end};
}

/// The texts of one column's values.
std::vector<std::string> column_texts(const std::string& name, py::handle column) {
  const py::array values = py::module_::import("numpy").attr("asarray")(column);
  if (values.ndim() != 1) {
    throw py::type_error("gapstiff: column '" + name + "' must be one-dimensional, not of shape " +
                         std::string(py::str(py::tuple(values.attr("shape")))));
  }
  const auto n = static_cast<std::size_t>(values.shape(0));
  std::vector<std::string> out;
  out.reserve(n);
  const char kind = values.dtype().kind();
  if (kind == 'f' || kind == 'i' || kind == 'u') {
    const auto numbers = py::array_t<double, py::array::forcecast>::ensure(values);
    if (!numbers) throw py::error_already_set();
    const auto x = numbers.unchecked<1>();
    for (py::ssize_t i = 0; i < x.shape(0); ++i) out.push_back(shortest_text(x(i)));
    return out;
  }
  for (const py::handle value : values.attr("tolist")()) out.emplace_back(py::str(value));
  return out;
}

}  // namespace

bool is_path(py::handle data) {
  return py::isinstance<py::str>(data) || py::isinstance<py::bytes>(data) ||
         py::hasattr(data, "__fspath__");
}

std::string table_source(py::handle data) {
  const std::string type = type_name(data);
  return "<" + type + ">";
}

io::CsvTable table_of_columns(py::handle data, const std::string& source) {
  if (!py::hasattr(data, "keys") || !py::hasattr(data, "__getitem__")) {
    throw py::type_error(
        "gapstiff: data must be a CSV file's path, a dict of columns or a pandas DataFrame, not " +
        type_name(data));
  }
  std::vector<io::CsvRecord> records(1);
  std::vector<std::vector<std::string>> columns;
  for (const py::handle key : py::iter(data.attr("keys")())) {
    if (!py::isinstance<py::str>(key)) {
      throw py::type_error("gapstiff: column names must be strings, not " + type_name(key) + " (" +
                           std::string(py::repr(key)) + ")");
    }
    const std::string name = py::str(key);
    columns.push_back(column_texts(name, data[key]));
    if (columns.size() > 1 && columns.back().size() != columns.front().size()) {
      throw input_error(source, "column '" + name + "' has " +
                                    std::to_string(columns.back().size()) + " values, column '" +
                                    records[0].cells.front().text + "' " +
                                    std::to_string(columns.front().size()) +
                                    " (every column needs one value per row)");
    }
    records[0].cells.push_back(io::CsvCell{name, 0, 0, false});
  }
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (std::size_t r = 0; r < rows; ++r) {
    io::CsvRecord record;
    record.cells.reserve(columns.size());
    for (auto& column : columns) {
      record.cells.push_back(io::CsvCell{std::move(column[r]), r + 1, 0, false});
    }
    records.push_back(std::move(record));
  }
  return io::make_table(std::move(records), source);
}

}  // namespace gapstiff::python
