/// @file
/// The result type the module adds to the library's: the gradient of G as Python values.
#pragma once

#include <pybind11/pybind11.h>

namespace gapstiff::python {

/// gapstiff::ShearModulusGradient with each member a float or an array.
struct GradientResult {
  pybind11::object G;
  pybind11::object dG_de;
  pybind11::object dG_dsigma3;
  pybind11::object dlnG_de;
  pybind11::object dlnG_dsigma3;
};

}  // namespace gapstiff::python
