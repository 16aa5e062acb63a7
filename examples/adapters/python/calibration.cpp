// gapstiff._calibration: the calibration (gapstiff::calibration, Ceres) on a CSV file or on
// columns, as gapstiff-calibrate makes it: the request built by calibration/run.hpp's rules
// (fixed constants, the preset as the reference), the data read by the library's one reader and
// column schema, the fit or the model comparison with the GIL released, and the result with the
// program's text report and JSON document. Built without the model module's vector flags: Ceres
// (built for SSE2) frees Eigen storage with free(), which an AVX build allocates aligned.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <gapstiff/calibration/run.hpp>
#include <gapstiff/io/named_preset.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "columns.hpp"
#include "errors.hpp"
#include "json.hpp"

namespace py = pybind11;
namespace cal = gapstiff::calibration;

namespace gapstiff::python {

namespace {

/// A fit and what it was made of.
struct Calibration {
  cal::Dataset data;
  cal::FitResult fit;
  const Preset* preset = nullptr;

  [[nodiscard]] cal::ReportContext context() const { return {data.source, preset}; }
};

/// A model comparison and what it was made of.
struct Comparison {
  cal::Dataset data;
  std::vector<cal::ModelScore> scores;
  cal::CompareOptions options;

  [[nodiscard]] nlohmann::json json() const {
    return cal::comparison_json(data.source, data, scores, options);
  }
};

/// `number` as the text a message quotes it with (Python's repr).
std::string quoted_number(double number) { return py::repr(py::float_(number)); }

/// A Python number's value; a TypeError naming `what` for anything else.
double number_of(const std::string& what, py::handle x) {
  if (!PyFloat_Check(x.ptr()) && !PyLong_Check(x.ptr()) && !py::hasattr(x, "__float__")) {
    throw py::type_error("gapstiff: " + what + " must be a number, not " +
                         std::string(py::str(x.get_type().attr("__name__"))));
  }
  const double value = PyFloat_AsDouble(x.ptr());
  if (PyErr_Occurred()) throw py::error_already_set();
  return value;
}

/// A positive number given by keyword, refused by name otherwise (as the program's options are).
double positive(const char* name, double value, const char* unit = "") {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw input_error(name, "= " + quoted_number(value) + "; allowed: finite and > 0" + unit);
  }
  return value;
}

/// The request's reading options and preset, from the arguments both calls share.
void read_arguments(cal::RunRequest& r, std::optional<double> rho_f, std::optional<double> rho_a,
                    const std::optional<std::vector<std::string>>& columns, py::handle preset,
                    int max_iterations) {
  if (rho_f) r.read.rho_f = positive("rho_f", *rho_f, " (kg/m^3)");
  if (rho_a) r.read.rho_a = positive("rho_a", *rho_a, " (kg/m^3)");
  if (columns) r.read.only_columns = *columns;
  if (!preset.is_none()) {
    const std::string key = py::isinstance<py::str>(preset)
                                ? preset.cast<std::string>()
                                : std::string(py::str(preset.attr("key")));
    cal::use_preset(r, io::find_preset(key, "preset"));
  }
  if (max_iterations < 0) {
    throw input_error("max_iterations", "= " + std::to_string(max_iterations) + "; allowed: >= 0");
  }
  r.fit.max_iterations = max_iterations;
  r.compare_options.max_iterations = max_iterations;
}

/// The constant `name` held at `value` in the request (calibration/run.hpp's fixed_constant).
void hold(cal::RunRequest& r, const std::string& name, double value, const std::string& option) {
  const auto [k, v] = cal::fixed_constant(name, value, name + "=" + quoted_number(value), option);
  r.fit.fixed[static_cast<std::size_t>(k)] = v;
}

/// The data of a call: a CSV file read by the library, or columns made into its table.
cal::Dataset dataset_of(py::handle data, const cal::ReadOptions& read, std::string& source) {
  if (is_path(data)) {
    const py::object path = py::module_::import("os").attr("fsdecode")(data);
    source = path.cast<std::string>();
    py::gil_scoped_release release;
    return cal::read_csv(source, read);
  }
  source = table_source(data);
  const io::CsvTable table = table_of_columns(data, source);
  py::gil_scoped_release release;
  return cal::read_table(table, read);
}

cal::Stage stage_of(const std::string& s) {
  if (s == "two-stage") return cal::Stage::two_stage;
  if (s == "joint") return cal::Stage::joint;
  throw input_error("stage", "'" + s + "' (allowed: two-stage, joint)");
}

cal::LossKind loss_of(const std::string& s) {
  if (s == "none") return cal::LossKind::none;
  if (s == "huber") return cal::LossKind::huber;
  if (s == "cauchy") return cal::LossKind::cauchy;
  throw input_error("loss", "'" + s + "' (allowed: none, huber, cauchy)");
}

Calibration calibrate(py::handle data, const std::string& stage, const std::string& loss,
                      std::optional<double> loss_scale, py::handle fix, py::handle preset,
                      bool fit_phi_tilde, std::optional<double> rho_f, std::optional<double> rho_a,
                      const std::optional<std::vector<std::string>>& columns, int max_iterations) {
  cal::RunRequest r;
  r.fit.stage = stage_of(stage);
  r.fit.loss = loss_of(loss);
  if (loss_scale) {
    if (r.fit.loss == cal::LossKind::none) {
      throw input_error("loss_scale",
                        "has no effect with loss='none' (give loss='huber' or 'cauchy')");
    }
    r.fit.loss_scale = positive("loss_scale", *loss_scale);
  }
  r.fit.fit_phi_tilde = fit_phi_tilde;
  read_arguments(r, rho_f, rho_a, columns, preset, max_iterations);
  if (!fix.is_none()) {
    if (!py::hasattr(fix, "items")) {
      throw py::type_error("gapstiff: fix must be a dict of the constants' values, not " +
                           std::string(py::str(fix.get_type().attr("__name__"))));
    }
    for (const py::handle item : fix.attr("items")()) {
      const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
      if (!py::isinstance<py::str>(pair[0])) {
        throw py::type_error("gapstiff: fix's keys are the constants' names, not " +
                             std::string(py::repr(pair[0])));
      }
      const std::string name = pair[0].cast<std::string>();
      hold(r, name, number_of("fix['" + name + "']", pair[1]), "fix");
    }
  }
  Calibration out;
  out.preset = r.preset;
  std::string source;
  out.data = dataset_of(data, r.read, source);
  py::gil_scoped_release release;
  out.fit = cal::calibrate(out.data, r.fit);
  cal::require_converged(out.fit, source);
  return out;
}

Comparison compare(py::handle data, std::optional<double> phi_tilde, double nu_m, py::handle preset,
                   std::optional<double> rho_f, std::optional<double> rho_a,
                   const std::optional<std::vector<std::string>>& columns, int max_iterations) {
  cal::RunRequest r;
  r.compare = true;
  if (!(nu_m >= 0.0 && nu_m <= 0.4999)) {
    throw input_error("nu_m", "= " + quoted_number(nu_m) + "; allowed: [0, 0.4999]");
  }
  r.compare_options.nu_m = nu_m;
  read_arguments(r, rho_f, rho_a, columns, preset, max_iterations);
  if (phi_tilde) hold(r, "phi_tilde", *phi_tilde, "phi_tilde");
  Comparison out;
  std::string source;
  out.data = dataset_of(data, r.read, source);
  py::gil_scoped_release release;
  out.options = cal::comparison_options(r, out.data);
  out.scores = cal::compare_models(out.data, out.options);
  return out;
}

/// A dict of the constants by name, one value each.
template <class F>
py::dict by_name(const Calibration& c, F&& value) {
  py::dict d;
  for (std::size_t k = 0; k < cal::parameter_names.size(); ++k) {
    d[cal::parameter_names[k]] = value(c.fit.parameters[k]);
  }
  return d;
}

py::array_t<double> matrix_of(const cal::ThetaMatrix& m) {
  py::array_t<double> a({cal::parameter_count, cal::parameter_count});
  auto x = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < cal::parameter_count; ++i) {
    for (py::ssize_t j = 0; j < cal::parameter_count; ++j) x(i, j) = m(i, j);
  }
  return a;
}

template <class F>
py::array_t<double> per_row(std::size_t n, F&& value) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  auto x = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n; ++i) x(static_cast<py::ssize_t>(i)) = value(i);
  return a;
}

/// The residuals as columns (the JSON document's names; numbers as numpy arrays).
py::dict residual_columns(const Calibration& c) {
  const auto& rows = c.data.rows;
  const auto& fit = c.fit.rows;
  const std::size_t n = rows.size();
  py::dict d;
  py::array_t<std::int64_t> line(static_cast<py::ssize_t>(n));
  py::list group;
  py::list used_in;
  for (std::size_t i = 0; i < n; ++i) {
    line.mutable_at(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(rows[i].line);
    group.append(rows[i].group);
    used_in.append(fit[i].used_in);
  }
  d["line"] = line;
  d["group"] = group;
  d["e"] = per_row(n, [&](std::size_t i) { return rows[i].e; });
  d["e_m"] = per_row(n, [&](std::size_t i) { return rows[i].e_m(); });
  d["psi_a"] = per_row(n, [&](std::size_t i) { return rows[i].psi_a; });
  d["phi_a"] = per_row(n, [&](std::size_t i) { return rows[i].phi_a(); });
  d["sigma3_Pa"] = per_row(n, [&](std::size_t i) { return rows[i].sigma3; });
  d["G_Pa"] = per_row(n, [&](std::size_t i) { return rows[i].G; });
  d["G_model_Pa"] = per_row(n, [&](std::size_t i) { return fit[i].G_model; });
  d["residual_ln"] = per_row(n, [&](std::size_t i) { return fit[i].residual_ln; });
  d["relative_error"] = per_row(n, [&](std::size_t i) { return fit[i].relative_error; });
  d["used_in"] = used_in;
  return d;
}

/// What the program's picture draws (calibration/plot.hpp), for matplotlib.
py::dict picture_data(const Calibration& c) {
  const cal::PlotLayout L = cal::plot_layout(c.data, c.fit);
  const std::size_t n = c.data.rows.size();
  py::dict d;
  d["against"] = L.structure ? "phi_a" : "e_m";
  d["e_ref"] = L.e_ref;
  d["levels_Pa"] = per_row(L.levels.size(), [&](std::size_t l) { return L.levels[l]; });
  py::array_t<std::int64_t> level(static_cast<py::ssize_t>(n));
  for (std::size_t i = 0; i < n; ++i) level.mutable_at(static_cast<py::ssize_t>(i)) = L.level_of[i];
  d["level"] = level;
  d["x"] = per_row(n, [&](std::size_t i) {
    return L.structure ? c.data.rows[i].phi_a() : c.data.rows[i].e_m();
  });
  d["G_Pa"] = per_row(n, [&](std::size_t i) { return c.data.rows[i].G; });
  d["G_model_Pa"] = per_row(n, [&](std::size_t i) { return c.fit.rows[i].G_model; });
  d["G_normalised_Pa"] = per_row(n, [&](std::size_t i) { return cal::normalised_G(c.data, L, i); });
  py::list curves;
  for (std::size_t l = 0; l < L.levels.size(); ++l) {
    const std::vector<cal::CurvePoint> curve = cal::level_curve(L, l);
    py::dict one;
    one["level_Pa"] = L.levels[l];
    one["x"] = per_row(curve.size(), [&](std::size_t k) { return curve[k].x; });
    one["G_Pa"] = per_row(curve.size(), [&](std::size_t k) { return curve[k].G; });
    // the 95 % confidence band (NaN where the fit has no degrees of freedom left)
    one["G_lower_Pa"] = per_row(curve.size(), [&](std::size_t k) { return curve[k].G_lower; });
    one["G_upper_Pa"] = per_row(curve.size(), [&](std::size_t k) { return curve[k].G_upper; });
    curves.append(one);
  }
  d["curves"] = curves;
  d["range_Pa"] = py::make_tuple(L.lo * 1e6, L.hi * 1e6);
  return d;
}

const char* const calibrate_doc =
    R"(Calibrates the model's constants on measured small-strain shear moduli, as
gapstiff-calibrate does: A, alpha, n (Hardin's matrix modulus, Eqs. 10-12) from the pure fines,
then eta (the structure variable, Eq. 16) from the mixtures (stage='two-stage', the paper's
Sec. 7), or all at once (stage='joint'); residuals ln G measured - ln G model (Eq. 17); 95 %
intervals from Student's t; constants the data cannot identify held at the preset's value and
reported as such.

data: a CSV file's path, or the same columns as a dict of numpy arrays (or sequences) or a
  pandas DataFrame: e; psi_a or phi_a; sigma3_Pa|sigma3_kPa|sigma3_MPa; G_Pa|G_MPa|G_GPa;
  optional rho_f, rho_a, mu_sigma, e_max_a, e_min_a, group (the unit is part of the name).
  The library's one reader reads them, with the same checks and messages as for a file.
stage: 'two-stage' or 'joint'. loss: 'none', 'huber' or 'cauchy' (robust; loss_scale, the ln G
  residual where it starts, default 0.1). fix: constants to hold, {'alpha': 3.9, 'A_paper':
  0.14, ...} (A in SI, A_paper in Table 2's MPa/kPa). preset: a Table 2 row (key or Preset) to
  compare with and to hold unidentifiable constants at. fit_phi_tilde: estimate phi_tilde too.
  rho_f, rho_a: particle densities (kg/m^3) where the data have none. columns: read only these.

Returns a Calibration. Raises InputError (a ValueError) for data or arguments the fit cannot
use, naming the file, line and column or the table's row and column; RunError when the fit does
not converge.)";

const char* const compare_doc =
    R"(Ranks the paper's model (Eqs. 10-17, the structure variable of Eq. 16) among the
alternatives a user would pick instead (matrix only, Reuss, Mori-Tanaka, self-consistent, the
equivalent void ratio; four void-ratio functions), each fitted to the same data with the same
residual and scored by RMSE, AIC and BIC, as gapstiff-calibrate --compare does.

data, preset, rho_f, rho_a, columns: as for calibrate. phi_tilde: the densest packing the
structure variable holds (else the data's e_min_a, else the preset's). nu_m: the matrix
Poisson's ratio of Mori-Tanaka and the self-consistent model.

Returns a Comparison (its rows: the program's --compare --json models, best first).)";

}  // namespace

}  // namespace gapstiff::python

PYBIND11_MODULE(_calibration, m) {
  using namespace gapstiff::python;
  m.doc() = "gapstiff's calibration (Ceres): the fits of gapstiff-calibrate on files or columns.";
  import_errors();
  register_error_translation();
  const py::object parameters_type = py::module_::import("gapstiff._gapstiff").attr("Parameters");

  py::class_<Calibration>(m, "Calibration",
                          "A fit of the model's constants (Eqs. 10-17) and the data it was made "
                          "on; report and to_dict() are gapstiff-calibrate's text and --json.")
      .def_property_readonly(
          "source", [](const Calibration& c) { return c.data.source; },
          "the data's name: the file as given, '<dict>', '<DataFrame>'")
      .def_property_readonly(
          "n_rows", [](const Calibration& c) { return c.data.rows.size(); }, "data rows")
      .def_property_readonly("stage",
                             [](const Calibration& c) { return cal::to_string(c.fit.stage); })
      .def_property_readonly("loss",
                             [](const Calibration& c) { return cal::to_string(c.fit.loss); })
      .def_property_readonly("converged", [](const Calibration& c) { return c.fit.converged; })
      .def_property_readonly("confidence", [](const Calibration& c) { return c.fit.confidence; })
      .def_property_readonly(
          "preset",
          [](const Calibration& c) {
            return c.preset ? py::object(py::str(std::string(c.preset->key))) : py::none();
          },
          "the Table 2 row compared with, or None")
      .def_property_readonly(
          "names",
          [](const Calibration&) { return py::make_tuple("A", "alpha", "n", "eta", "phi_tilde"); },
          "the constants, in the order of theta = (ln A, alpha, n, eta, phi_tilde)")
      .def_property_readonly(
          "estimates",
          [](const Calibration& c) { return by_name(c, [](auto& e) { return e.value; }); },
          "each constant's value (A in SI: G_m / sigma_r; NaN where not applicable)")
      .def_property_readonly(
          "std_errors",
          [](const Calibration& c) { return by_name(c, [](auto& e) { return e.se; }); },
          "each constant's standard error (A by the delta method; NaN without an interval)")
      .def_property_readonly(
          "intervals",
          [](const Calibration& c) {
            return by_name(c, [](auto& e) { return py::make_tuple(e.lower, e.upper); });
          },
          "each constant's confidence interval (lower, upper), NaN without one")
      .def_property_readonly(
          "status",
          [](const Calibration& c) {
            return by_name(c, [](auto& e) { return cal::to_string(e.status); });
          },
          "how each constant got its value: 'estimated', 'at-bound', 'fixed', 'given', "
          "'unidentifiable' (the data cannot identify it: held at the preset's value), "
          "'not-applicable'")
      .def_property_readonly(
          "notes", [](const Calibration& c) { return by_name(c, [](auto& e) { return e.note; }); },
          "why a constant is held, where its value comes from")
      .def_property_readonly(
          "unidentifiable",
          [](const Calibration& c) {
            py::list out;
            for (std::size_t k = 0; k < cal::parameter_names.size(); ++k) {
              if (c.fit.parameters[k].status == cal::EstimateStatus::fixed_unidentifiable)
                out.append(cal::parameter_names[k]);
            }
            return out;
          },
          "the constants these data cannot identify (held at the preset's value)")
      .def_property_readonly(
          "parameters",
          [parameters_type](const Calibration& c) {
            const gapstiff::Parameters<double> p = c.fit.model();
            return parameters_type(p.A, p.alpha, p.n, p.eta, p.phi_tilde, p.sigma_r);
          },
          "the fitted constants as gapstiff.Parameters, for the model's functions (eta = 0 and "
          "phi_tilde = 0.999 where not applicable)")
      .def_property_readonly(
          "theta_names",
          [](const Calibration&) {
            return py::make_tuple("ln_A", "alpha", "n", "eta", "phi_tilde");
          },
          "the rows and columns of covariance and correlation")
      .def_property_readonly(
          "covariance", [](const Calibration& c) { return matrix_of(c.fit.covariance); },
          "the covariance of theta = (ln A, alpha, n, eta, phi_tilde), 5 x 5 (zero rows and "
          "columns for constants without an interval)")
      .def_property_readonly(
          "correlation", [](const Calibration& c) { return matrix_of(c.fit.correlation); },
          "the correlation of theta, 5 x 5 (NaN where undefined)")
      .def_property_readonly(
          "goodness",
          [](const Calibration& c) {
            return to_python(cal::json_report(c.data, c.fit, c.context())["goodness"]);
          },
          "N, rmse_ln_G, r2_G, max_relative_error and its max_relative_error_line")
      .def_property_readonly("residuals", &residual_columns,
                             "per row, as columns: line (row), group, e, e_m, psi_a, phi_a, "
                             "sigma3_Pa, G_Pa, G_model_Pa, residual_ln, relative_error, used_in")
      .def_property_readonly(
          "stages",
          [](const Calibration& c) {
            return to_python(cal::json_report(c.data, c.fit, c.context())["stages"]);
          },
          "each stage's rows, free constants, Ceres's termination, iterations, cost, dof")
      .def_property_readonly(
          "warnings",
          [](const Calibration& c) {
            std::vector<std::string> w = c.data.warnings;
            w.insert(w.end(), c.fit.warnings.begin(), c.fit.warnings.end());
            return w;
          },
          "what the reader and the fit warn of (densities assumed, constants held, ...)")
      .def_property_readonly(
          "report",
          [](const Calibration& c) { return cal::text_report(c.data, c.fit, c.context()); },
          "the text report of gapstiff-calibrate (the layout of the paper's Table 2)")
      .def(
          "to_dict",
          [](const Calibration& c) {
            return to_python(cal::json_report(c.data, c.fit, c.context()));
          },
          "Everything as gapstiff-calibrate --json writes it, as Python values.")
      .def("picture_data", &picture_data,
           "What gapstiff-calibrate --plot draws: (a) G measured against G_model_Pa; (b) "
           "G_normalised_Pa (G at e_m = e_ref and at its stress level) against x (phi_a, or "
           "e_m for pure fines) per stress level (levels_Pa, each row's level), with each "
           "level's fitted curve (curves: x, G_Pa and its 95 % confidence band G_lower_Pa, "
           "G_upper_Pa); range_Pa of panel (a).")
      .def("__str__",
           [](const Calibration& c) { return cal::text_report(c.data, c.fit, c.context()); })
      .def("__repr__", [](const Calibration& c) {
        std::string s = "<gapstiff.Calibration of " + c.data.source + ": " +
                        std::to_string(c.data.rows.size()) + " rows, " +
                        cal::to_string(c.fit.stage);
        for (std::size_t k = 0; k < cal::parameter_names.size(); ++k) {
          s += std::string(k == 0 ? ", " : " ") + cal::parameter_names[k] + "=" +
               gapstiff::io::format_or_dash(c.fit.parameters[k].value, 4);
        }
        return s + ">";
      });

  py::class_<Comparison>(m, "Comparison",
                         "The model comparison of gapstiff-calibrate --compare: every model "
                         "fitted to the same data, ranked by AIC.")
      .def_property_readonly(
          "source", [](const Comparison& c) { return c.data.source; }, "the data's name")
      .def_property_readonly(
          "rows", [](const Comparison& c) { return to_python(c.json()["models"]); },
          "one dict per model, best first (fitted models ranked by AIC, then those not "
          "applicable): void_ratio_function, mixture_law, fitted, note, rank, free_parameters, "
          "rmse_ln_G, max_relative_error, aic, bic, constants, G_model_Pa")
      .def_property_readonly(
          "phi_tilde",
          [](const Comparison& c) {
            return c.options.phi_tilde ? py::object(py::float_(*c.options.phi_tilde)) : py::none();
          },
          "the phi_tilde the structure variable held")
      .def_property_readonly(
          "report",
          [](const Comparison& c) {
            return cal::comparison_report(c.data.source, c.data, c.scores, c.options);
          },
          "the table gapstiff-calibrate --compare prints")
      .def(
          "to_dict", [](const Comparison& c) { return to_python(c.json()); },
          "Everything as gapstiff-calibrate --compare --json writes it, as Python values.")
      .def("__len__", [](const Comparison& c) { return c.scores.size(); })
      .def("__str__",
           [](const Comparison& c) {
             return cal::comparison_report(c.data.source, c.data, c.scores, c.options);
           })
      .def("__repr__", [](const Comparison& c) {
        return "<gapstiff.Comparison of " + c.data.source + ": " + std::to_string(c.scores.size()) +
               " models>";
      });

  m.def("calibrate", &calibrate, calibrate_doc, py::arg("data"), py::kw_only(),
        py::arg("stage") = "two-stage", py::arg("loss") = "none",
        py::arg("loss_scale") = py::none(), py::arg("fix") = py::none(),
        py::arg("preset") = py::none(), py::arg("fit_phi_tilde") = false,
        py::arg("rho_f") = py::none(), py::arg("rho_a") = py::none(),
        py::arg("columns") = py::none(), py::arg("max_iterations") = 200);
  m.def("compare", &compare, compare_doc, py::arg("data"), py::kw_only(),
        py::arg("phi_tilde") = py::none(), py::arg("nu_m") = 0.25, py::arg("preset") = py::none(),
        py::arg("rho_f") = py::none(), py::arg("rho_a") = py::none(),
        py::arg("columns") = py::none(), py::arg("max_iterations") = 200);
}
