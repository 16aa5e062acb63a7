// gapstiff._gapstiff: the extension module under the gapstiff package.
#include <pybind11/pybind11.h>

#include <gapstiff/gapstiff.hpp>

#include "bindings.hpp"
#include "errors.hpp"

PYBIND11_MODULE(_gapstiff, m) {
  m.doc() =
      "gapstiff: the small-strain shear modulus of gap-graded granular soils (Shi, Nie, Zhao & "
      "Gao, the homogenization equation, Eq. 17), the C++ library's model on numbers and numpy "
      "arrays.";
  m.attr("__version__") = std::to_string(GAPSTIFF_VERSION_MAJOR) + "." +
                          std::to_string(GAPSTIFF_VERSION_MINOR) + "." +
                          std::to_string(GAPSTIFF_VERSION_PATCH);
  gapstiff::python::define_errors(m);
  gapstiff::python::register_error_translation();
  gapstiff::python::bind_types(m);
  gapstiff::python::bind_model(m);
  gapstiff::python::bind_elasticity(m);
  gapstiff::python::bind_fit(m);
  pybind11::module_ units =
      m.def_submodule("units", "SI conversions at the edges (gapstiff works in SI: Pa, kg/m^3).");
  units.attr("Pa") = gapstiff::units::Pa;
  units.attr("kPa") = gapstiff::units::kPa;
  units.attr("MPa") = gapstiff::units::MPa;
  units.attr("GPa") = gapstiff::units::GPa;
  units.attr("reference_stress") = gapstiff::units::reference_stress;
  units.attr("quartz_density") = gapstiff::units::quartz_density;
}
