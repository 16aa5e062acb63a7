/// @file
/// Calibration data given as columns (a dict of numpy arrays or sequences, a pandas DataFrame),
/// made into the library's table, so that the library's one reader and column schema read them
/// as they read a CSV file (io::make_table, then calibration::read_table): the same
/// unit-suffixed names, the same checks, the same messages.
#pragma once

#include <pybind11/pybind11.h>

#include <gapstiff/io/csv.hpp>
#include <string>

namespace gapstiff::python {

namespace py = pybind11;

/// True for data that is a path (str, bytes, os.PathLike) rather than columns.
bool is_path(py::handle data);

/// The name a table given as columns goes by in messages and reports: "<dict>", "<DataFrame>",
/// "<TYPE>" for another mapping.
std::string table_source(py::handle data);

/// The table of `data`'s columns (its keys, in order, are the header): a record per row whose
/// cells are each value's text: a number of a numeric column as its shortest round-trip text
/// (std::to_chars; the reader reads back the very double), anything else as str() gives it. The
/// header has line 0, row r (from 1) line r, every cell column 0: messages name the row and the
/// column's name. Throws a TypeError for names that are not strings or columns that are not
/// one-dimensional, input_error for columns of different lengths.
io::CsvTable table_of_columns(py::handle data, const std::string& source);

}  // namespace gapstiff::python
