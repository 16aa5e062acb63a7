// A fit file of gapstiff-calibrate --json in Python: gapstiff.read_fit(path) reads it with the
// library's reader (calibration/fit_file.hpp: a truncated, edited or other-version file raises
// gapstiff.InputError naming it), and Fit.predict gives G with its 95 % confidence and
// prediction intervals at numpy states through the library's prediction.hpp (the delta method
// on ln G with the fit's covariance, Student's t with its degrees of freedom).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <gapstiff/calibration/fit_file.hpp>
#include <gapstiff/calibration/prediction.hpp>
#include <gapstiff/errors.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"

namespace gapstiff::python {

namespace {

namespace cal = gapstiff::calibration;

/// G and its intervals at the states of a predict() call, each of the states' broadcast shape.
struct Prediction {
  py::object G, se_ln_G, confidence_lower, confidence_upper, prediction_lower, prediction_upper;
};

py::array_t<double> covariance_of(const cal::ThetaMatrix& m) {
  py::array_t<double> a({cal::parameter_count, cal::parameter_count});
  auto x = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < cal::parameter_count; ++i) {
    for (py::ssize_t j = 0; j < cal::parameter_count; ++j) x(i, j) = m(i, j);
  }
  return a;
}

/// A particle density of the states: the one given, else the fit's (every row's).
double density_of(const cal::FitFile& fit, std::optional<double> given,
                  const std::optional<double>& of_fit, const char* name) {
  if (given) return *given;
  if (of_fit) return *of_fit;
  throw input_error(name, "the rows of " + fit.input + " (" + fit.source + ") have more than one " +
                              name + ": give " + name + "= (kg/m^3)");
}

Prediction predict(const cal::FitFile& fit, py::handle e, py::handle sigma3, py::handle psi_a,
                   py::handle mu_sigma, std::optional<double> rho_f, std::optional<double> rho_a) {
  const cal::FitUncertainty u = fit.uncertainty();
  (void)u.t_quantile();  // refuses a fit without degrees of freedom before any work
  const double rf = density_of(fit, rho_f, fit.rho_f, "rho_f");
  const double ra = density_of(fit, rho_a, fit.rho_a, "rho_a");
  const py::object psi =
      psi_a.is_none() ? py::object(py::float_(0.0)) : py::reinterpret_borrow<py::object>(psi_a);
  {
    const auto values = py::array_t<double, py::array::forcecast>::ensure(psi);
    if (!values) throw py::error_already_set();
    const double* p = values.data();
    const auto largest = std::max_element(p, p + values.size());
    if (largest != p + values.size()) fit.require_structure("psi_a", *largest);
  }
  Elementwise<double, 4, 6> states({Input{"e", py::reinterpret_borrow<py::object>(e)},
                                    Input{"sigma3", py::reinterpret_borrow<py::object>(sigma3)},
                                    Input{"mu_sigma", py::reinterpret_borrow<py::object>(mu_sigma)},
                                    Input{"psi_a", psi, true}});
  const Diagnostic d = states.run(
      [&](const std::array<const void*, 4>& in, const std::array<void*, 6>& out, Index n) {
        const auto* x = static_cast<const double*>(in[0]);
        const auto* s3 = static_cast<const double*>(in[1]);
        const auto* mu = static_cast<const double*>(in[2]);
        const auto* pa = static_cast<const double*>(in[3]);
        for (Index i = 0; i < n; ++i) {
          try {
            const auto r = cal::shear_modulus_interval(u, Mixture{pa[i], rf, ra, {}},
                                                       State<double>(x[i], s3[i], mu[i]));
            const double values[6] = {r.G,
                                      r.se_ln_G,
                                      r.confidence_lower,
                                      r.confidence_upper,
                                      r.prediction_lower,
                                      r.prediction_upper};
            for (std::size_t k = 0; k < 6; ++k) static_cast<double*>(out[k])[i] = values[k];
          } catch (const invalid_state& ex) {
            Diagnostic refusal = ex.diagnostic();
            refusal.index = i;
            return refusal;
          }
        }
        return Diagnostic{};
      },
      block_length);
  if (!d.ok()) raise(d);
  return Prediction{states.result(0), states.result(1), states.result(2),
                    states.result(3), states.result(4), states.result(5)};
}

}  // namespace

void bind_fit(py::module_& m) {
  py::class_<Prediction>(m, "Prediction",
                         "G (Pa) with its 95 % intervals at states (Eq. 12 + Eq. 17 with the "
                         "fit's constants): arrays of the states' broadcast shape")
      .def_readonly("G", &Prediction::G, "G of the fitted model, Pa")
      .def_readonly("se_ln_G", &Prediction::se_ln_G,
                    "the standard error of the fitted model's ln G (delta method)")
      .def_readonly("confidence_lower", &Prediction::confidence_lower,
                    "the confidence interval of the fitted model's G: lower end, Pa")
      .def_readonly("confidence_upper", &Prediction::confidence_upper, "its upper end, Pa")
      .def_readonly("prediction_lower", &Prediction::prediction_lower,
                    "the prediction interval of a new measurement (the residual variance "
                    "added): lower end, Pa")
      .def_readonly("prediction_upper", &Prediction::prediction_upper, "its upper end, Pa");

  py::class_<cal::FitFile>(m, "Fit",
                           "A fit file of gapstiff-calibrate --json (Eqs. 10-17): its constants, "
                           "the covariance of theta = (ln A, alpha, n, eta, phi_tilde), the "
                           "residual variance of ln G and its degrees of freedom")
      .def_readonly("source", &cal::FitFile::source, "the fit file")
      .def_readonly("input", &cal::FitFile::input, "the data the fit was made on")
      .def_readonly("stage", &cal::FitFile::stage, "two-stage or joint")
      .def_readonly("n_rows", &cal::FitFile::rows, "the data's rows")
      .def_readonly("confidence", &cal::FitFile::confidence, "the intervals' level (0.95)")
      .def_property_readonly("parameters", &cal::FitFile::model,
                             "the constants (A in SI), as the programs use them")
      .def_property_readonly(
          "status",
          [](const cal::FitFile& f) {
            py::dict d;
            for (std::size_t k = 0; k < cal::parameter_count; ++k) {
              d[cal::parameter_names[k]] = cal::to_string(f.parameters[k].status);
            }
            return d;
          },
          "per constant: estimated, at-bound, fixed, given, unidentifiable, not-applicable")
      .def_property_readonly(
          "theta_names",
          [](const cal::FitFile&) {
            return py::tuple(py::cast(
                std::vector<std::string>(cal::theta_names.begin(), cal::theta_names.end())));
          },
          "the rows and columns of covariance")
      .def_property_readonly(
          "covariance", [](const cal::FitFile& f) { return covariance_of(f.covariance); },
          "the covariance of theta, 5 x 5 (zero rows and columns for constants not estimated)")
      .def_readonly("residual_variance", &cal::FitFile::residual_variance,
                    "the residual variance of ln G, RSS / dof")
      .def_readonly("dof", &cal::FitFile::residual_dof, "its degrees of freedom, N - p")
      .def_readonly("rho_f", &cal::FitFile::rho_f,
                    "the particle density of the fines of every row (kg/m^3), or None")
      .def_readonly("rho_a", &cal::FitFile::rho_a,
                    "the particle density of the aggregates of every row (kg/m^3), or None")
      .def_property_readonly("notes", &cal::FitFile::notes,
                             "the constants not estimated with an interval, and why: their "
                             "uncertainty is not in the intervals")
      .def("predict", &predict, py::arg("e"), py::arg("sigma3"), py::arg("psi_a") = py::none(),
           py::arg("mu_sigma") = 1.0, py::kw_only(), py::arg("rho_f") = py::none(),
           py::arg("rho_a") = py::none(),
           "G (Pa, Eq. 12 + Eq. 17 with the fit's constants) at the states (numbers or arrays, "
           "broadcast together; sigma3 in Pa) with its 95 % confidence interval (the delta "
           "method on ln G with the fit's covariance, Student's t with its degrees of freedom) "
           "and prediction interval (the residual variance added); the densities are the fit's "
           "unless given. Raises InvalidState for a state the model refuses, InputError for "
           "psi_a > 0 with a fit without eta and phi_tilde.")
      .def("__repr__", [](const cal::FitFile& f) {
        return "<gapstiff.Fit of " + f.input + " (" + f.source + "), " + f.stage + ", " +
               std::to_string(f.rows) + " rows>";
      });

  m.def(
      "read_fit",
      [](const py::object& path) {
        return cal::read_fit_file(py::str(py::module_::import("os").attr("fspath")(path)));
      },
      py::arg("path"),
      "The fit file of gapstiff-calibrate --json at path (Eqs. 10-17: its constants, their "
      "covariance, the residual variance): read with the library's reader, which raises "
      "InputError naming the file for one that is truncated, edited, of another version or "
      "not a fit file.");
}

}  // namespace gapstiff::python
