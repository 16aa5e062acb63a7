// The library's errors as the package's exceptions (errors.hpp).
#include "errors.hpp"

#include <exception>
#include <gapstiff/diagnostic.hpp>
#include <gapstiff/errors.hpp>
#include <string>

namespace gapstiff::python {

namespace {

/// The exception types of this module's copy of the translation.
struct ErrorTypes {
  py::object invalid_state, input, output, run;
};
ErrorTypes types;

py::object new_type(const char* name, const char* doc, PyObject* base) {
  return py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(name, doc, base, nullptr));
}

py::object position(std::size_t x) {
  return x > 0 ? py::object(py::int_(x)) : py::object(py::none());
}

/// Raises `type` with the message `what` and the attributes set by `fill` on the instance.
template <class Fill>
void raise_with(const py::object& type, const char* what, Fill&& fill) {
  py::object error = type(what);
  fill(error);
  PyErr_SetObject(type.ptr(), error.ptr());
}

}  // namespace

void define_errors(py::module_& m) {
  types.invalid_state = new_type(
      "gapstiff.InvalidState",
      "The model's refusal of an input (gapstiff::invalid_state): the message names the quantity, "
      "its array index when it is an array element, its value and what is allowed.\n\n"
      "Attributes: status, quantity, index (None for a scalar), value, allowed.",
      PyExc_ValueError);
  types.input = new_type(
      "gapstiff.InputError",
      "An input refused before any work (gapstiff::input_error): a file, named with its line and "
      "column ('data.csv:7:3: error: column 'G_MPa': not a number: \"abc\"'), a table given as "
      "columns, named with its row and the column, or an argument.\n\n"
      "Attributes: source (the file, the table or the argument), line and column (None where the "
      "message names no position; the row, from 1, of a table given as columns), reason.",
      PyExc_ValueError);
  types.output = new_type("gapstiff.OutputError",
                          "An output that cannot be written (gapstiff::output_error): the message "
                          "names the path and the system's reason.",
                          PyExc_OSError);
  types.run = new_type("gapstiff.RunError",
                       "A computation that failed while it ran (gapstiff::run_error): a fit that "
                       "did not converge, a DEM run that blew up; the message names what, where "
                       "and why.",
                       PyExc_RuntimeError);
  m.attr("InvalidState") = types.invalid_state;
  m.attr("InputError") = types.input;
  m.attr("OutputError") = types.output;
  m.attr("RunError") = types.run;
}

void import_errors() {
  const py::module_ model = py::module_::import("gapstiff._gapstiff");
  types.invalid_state = model.attr("InvalidState");
  types.input = model.attr("InputError");
  types.output = model.attr("OutputError");
  types.run = model.attr("RunError");
}

void set_python_error() {
  try {
    throw;
  } catch (const invalid_state& ex) {
    const Diagnostic& d = ex.diagnostic();
    raise_with(types.invalid_state, ex.what(), [&](py::object& e) {
      e.attr("status") = to_string(d.status);
      e.attr("quantity") = d.quantity;
      e.attr("index") = d.index >= 0 ? py::object(py::int_(d.index)) : py::object(py::none());
      e.attr("value") = d.value;
      e.attr("allowed") = d.allowed;
    });
  } catch (const input_error& ex) {
    raise_with(types.input, ex.what(), [&](py::object& e) {
      e.attr("source") = ex.source();
      e.attr("line") = position(ex.line());
      e.attr("column") = position(ex.line() > 0 ? ex.column() : 0);
      e.attr("reason") = ex.reason();
    });
  } catch (const output_error& ex) {
    PyErr_SetString(types.output.ptr(), ex.what());
  } catch (const cancelled& ex) {
    if (!PyErr_Occurred()) PyErr_SetString(types.run.ptr(), ex.what());
  } catch (const run_error& ex) {
    PyErr_SetString(types.run.ptr(), ex.what());
  } catch (py::error_already_set& ex) {
    ex.restore();
  } catch (const py::builtin_exception& ex) {
    ex.set_error();
  } catch (const std::bad_alloc&) {
    PyErr_NoMemory();
  } catch (const std::exception& ex) {
    PyErr_SetString(PyExc_RuntimeError, ex.what());
  } catch (...) {
    PyErr_SetString(PyExc_RuntimeError, "gapstiff: unknown C++ exception");
  }
}

void register_error_translation() {
  py::register_local_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const invalid_state&) {
      set_python_error();
    } catch (const input_error&) {
      set_python_error();
    } catch (const output_error&) {
      set_python_error();
    } catch (const run_error&) {
      set_python_error();
    }
  });
}

}  // namespace gapstiff::python
