/// @file
/// Module functions called through CPython's vectorcall protocol (METH_FASTCALL | METH_KEYWORDS)
/// with their own matching of arguments to parameters. pybind11's dispatcher copies the keyword
/// dict and builds a string per parameter on every call (about a microsecond for a call with two
/// keywords); the model's calls on numbers must cost well under that in all. The signature is
/// given in the docstring's first line, so that inspect.signature and help() show it.
#pragma once

#include <pybind11/pybind11.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "errors.hpp"

namespace gapstiff::python {

namespace py = pybind11;

/// The parameters of a function, in order: the first `positional` may be given by position (the
/// others by keyword only), the first `required` must be given.
struct Signature {
  const char* name;
  std::vector<const char*> parameters;
  std::size_t positional;
  std::size_t required;
  const char* text;  ///< the Python signature, e.g. "(e, sigma3, psi_a=None, *, preset=None)"
};

inline constexpr std::size_t max_parameters = 16;

/// The arguments of one call, by parameter.
class Arguments {
 public:
  Arguments(const Signature& s, const std::array<PyObject*, max_parameters>& slots)
      : signature_(s), slots_(slots) {}

  /// The argument, or `fallback` when it was not given.
  [[nodiscard]] py::object get(std::size_t i, py::object fallback = py::none()) const {
    return slots_[i] ? py::reinterpret_borrow<py::object>(slots_[i]) : std::move(fallback);
  }

  /// A number, or nullopt when the argument was not given or is None.
  [[nodiscard]] std::optional<double> optional_number(std::size_t i) const {
    if (slots_[i] == nullptr || slots_[i] == Py_None) return std::nullopt;
    return number(i, 0.0);
  }

  /// A number (a Python or numpy number), or `fallback` when it was not given.
  [[nodiscard]] double number(std::size_t i, double fallback) const {
    PyObject* x = slots_[i];
    if (x == nullptr) return fallback;
    if (PyFloat_Check(x)) return PyFloat_AS_DOUBLE(x);
    if (PyLong_Check(x) || PyObject_HasAttrString(x, "__float__") ||
        PyObject_HasAttrString(x, "__index__")) {
      const double v = PyFloat_AsDouble(x);
      if (!(v == -1.0 && PyErr_Occurred())) return v;
      PyErr_Clear();
    }
    throw py::type_error(std::string("gapstiff: ") + signature_.parameters[i] +
                         " must be a number, not " + Py_TYPE(x)->tp_name);
  }

 private:
  const Signature& signature_;
  const std::array<PyObject*, max_parameters>& slots_;
};

namespace vectorcall {

struct FastFunction {
  Signature signature;
  std::function<py::object(const Arguments&)> body;
  std::vector<py::object> names;  ///< interned parameter names
  std::string doc;
  PyMethodDef method{};
};

inline PyObject* fast_call(PyObject* self, PyObject* const* args, Py_ssize_t nargs,
                           PyObject* kwnames) {
  auto* f = static_cast<FastFunction*>(PyCapsule_GetPointer(self, nullptr));
  const Signature& s = f->signature;
  try {
    std::array<PyObject*, max_parameters> slots{};
    if (std::size_t(nargs) > s.positional) {
      throw py::type_error(std::string(s.name) + "() takes at most " +
                           std::to_string(s.positional) + " positional arguments (" +
                           std::to_string(nargs) + " given)");
    }
    for (Py_ssize_t i = 0; i < nargs; ++i) slots[std::size_t(i)] = args[i];
    const Py_ssize_t nkw = kwnames ? PyTuple_GET_SIZE(kwnames) : 0;
    for (Py_ssize_t j = 0; j < nkw; ++j) {
      PyObject* key = PyTuple_GET_ITEM(kwnames, j);
      std::size_t at = s.parameters.size();
      for (std::size_t p = 0; p < s.parameters.size() && at == s.parameters.size(); ++p) {
        if (key == f->names[p].ptr()) at = p;
      }
      for (std::size_t p = 0; p < s.parameters.size() && at == s.parameters.size(); ++p) {
        if (PyUnicode_Compare(key, f->names[p].ptr()) == 0) at = p;
      }
      if (at == s.parameters.size()) {
        throw py::type_error(std::string(s.name) + "() got an unexpected keyword argument '" +
                             std::string(py::str(key)) + "'");
      }
      if (slots[at] != nullptr) {
        throw py::type_error(std::string(s.name) + "() got multiple values for argument '" +
                             s.parameters[at] + "'");
      }
      slots[at] = args[nargs + j];
    }
    for (std::size_t i = 0; i < s.required; ++i) {
      if (slots[i] == nullptr) {
        throw py::type_error(std::string(s.name) + "() missing required argument '" +
                             s.parameters[i] + "'");
      }
    }
    return f->body(Arguments(s, slots)).release().ptr();
  } catch (...) {
    set_python_error();
    return nullptr;
  }
}

}  // namespace vectorcall

/// Adds m.<name>(...) with the given signature and docstring; body receives the arguments.
inline void def_fast(py::module_& m, Signature signature, const char* doc,
                     std::function<py::object(const Arguments&)> body) {
  auto* f = new vectorcall::FastFunction{std::move(signature), std::move(body), {}, {}, {}};
  if (f->signature.parameters.size() > max_parameters)
    throw std::logic_error("too many parameters");
  for (const char* p : f->signature.parameters) {
    f->names.push_back(py::reinterpret_steal<py::object>(PyUnicode_InternFromString(p)));
  }
  f->doc = std::string(f->signature.name) + f->signature.text + "\n--\n\n" + doc;
  f->method = PyMethodDef{
      f->signature.name,
      reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&vectorcall::fast_call)),
      METH_FASTCALL | METH_KEYWORDS, f->doc.c_str()};
  py::capsule owner(f, [](void* p) { delete static_cast<vectorcall::FastFunction*>(p); });
  py::object fn = py::reinterpret_steal<py::object>(
      PyCMethod_New(&f->method, owner.ptr(), m.attr("__name__").ptr(), nullptr));
  if (!fn) throw py::error_already_set();
  m.attr(f->signature.name) = fn;
}

}  // namespace gapstiff::python
