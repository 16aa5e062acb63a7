/// @file
/// The library's errors as the package's Python exceptions, shared by its extension modules
/// (gapstiff._gapstiff defines the types; gapstiff._calibration and gapstiff._dem take them from
/// it, so that one `except gapstiff.InputError` catches what any of them raises):
/// - gapstiff::invalid_state -> gapstiff.InvalidState (a ValueError), the refusal's parts as
///   attributes (status, quantity, index, value, allowed);
/// - gapstiff::input_error -> gapstiff.InputError (a ValueError), with source, line, column
///   (None where the message names no position) and reason;
/// - gapstiff::output_error -> gapstiff.OutputError (an OSError);
/// - gapstiff::cancelled -> the exception its Cancel left set (KeyboardInterrupt on Ctrl-C:
///   dem.cpp's PythonSignals), else gapstiff.RunError;
/// - gapstiff::run_error -> gapstiff.RunError (a RuntimeError).
/// The message is always the library's what().
#pragma once

#include <pybind11/pybind11.h>

namespace gapstiff::python {

namespace py = pybind11;

/// Creates the exception types as attributes of `m` (gapstiff._gapstiff).
void define_errors(py::module_& m);

/// Takes the exception types from gapstiff._gapstiff (for the other modules).
void import_errors();

/// Registers the translation of the library's exceptions for the functions of this module.
void register_error_translation();

/// Sets the Python error for the exception being handled (in a catch block).
void set_python_error();

}  // namespace gapstiff::python
