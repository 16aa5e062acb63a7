/// @file
/// What the module's parts share: the model constants of a call (a preset, parameters and
/// densities given by keyword), the mixture arguments, and how a refusal reaches Python.
#pragma once

#include <pybind11/pybind11.h>

#include <gapstiff/diagnostic.hpp>
#include <gapstiff/parameters.hpp>
#include <gapstiff/presets.hpp>
#include <optional>

namespace gapstiff::python {

namespace py = pybind11;

/// Registers the classes: Parameters, Mixture, Preset (and the presets of Table 2), Evaluation,
/// ShearModulusGradient.
void bind_types(py::module_& m);

/// Registers the model's functions (Eqs. 1-4, 10-17).
void bind_model(py::module_& m);

/// Registers the hypoelastic update of elasticity.hpp over arrays of Gauss points.
void bind_elasticity(py::module_& m);
/// Registers read_fit, Fit and Prediction: a fit file and G with its intervals (fit.cpp).
void bind_fit(py::module_& m);

/// The constants of a call: `preset` (a Preset, its key, or None for gapstiff-evaluate's default
/// dem-spherical) gives the parameters and the densities; `parameters` (a Parameters or None)
/// replaces its parameters.
struct Constants {
  Parameters<double> parameters;
  double rho_f;
  double rho_a;
};
Constants constants_of(py::handle preset, py::handle parameters);

/// The mixture of a call, given either as psi_a (a number or an array) with the densities and
/// e_max_a by keyword (the preset's densities by default), or as one Mixture.
struct MixtureArguments {
  py::object psi_a;
  std::optional<double> psi_a_scalar;  ///< its value when psi_a is a single number
  double rho_f;
  double rho_a;
  std::optional<double> e_max_a;
};
MixtureArguments mixture_of(const Constants& c, py::handle psi_a, std::optional<double> rho_f,
                            std::optional<double> rho_a, std::optional<double> e_max_a,
                            py::handle mixture);

/// Raises gapstiff.InvalidState with the library's message for a refusal.
[[noreturn]] inline void raise(const Diagnostic& d) { throw invalid_state(d); }

}  // namespace gapstiff::python
