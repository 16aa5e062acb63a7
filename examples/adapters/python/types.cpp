// The module's classes: Parameters, Mixture, Preset (Table 2), Evaluation, ShearModulusGradient.
#include "types.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <gapstiff/homogenized.hpp>
#include <string>

#include "bindings.hpp"
#include "fastcall.hpp"

namespace gapstiff::python {

namespace {

std::string repr_number(double x) { return py::repr(py::float_(x)); }

std::string repr_parameters(const Parameters<double>& p) {
  return "Parameters(A=" + repr_number(p.A) + ", alpha=" + repr_number(p.alpha) +
         ", n=" + repr_number(p.n) + ", eta=" + repr_number(p.eta) +
         ", phi_tilde=" + repr_number(p.phi_tilde) + ", sigma_r=" + repr_number(p.sigma_r) + ")";
}

std::string repr_optional(const std::optional<double>& x) {
  return x ? repr_number(*x) : std::string("None");
}

const Preset& preset_by_key(const std::string& key) {
  const Preset* p = presets::find(key);
  if (p == nullptr) {
    std::string known;
    for (const Preset& q : presets::table2)
      known += (known.empty() ? "" : ", ") + std::string(q.key);
    throw py::value_error("gapstiff: unknown preset '" + key + "' (known: " + known + ")");
  }
  return *p;
}

}  // namespace

Constants constants_of(py::handle preset, py::handle parameters) {
  const Preset* p = &presets::dem_spherical;
  if (py::isinstance<py::str>(preset)) {
    p = &preset_by_key(preset.cast<std::string>());
  } else if (!preset.is_none()) {
    if (!py::isinstance<Preset>(preset)) {
      throw py::type_error("gapstiff: preset must be a Preset or a preset's key, not " +
                           std::string(py::str(preset.get_type().attr("__name__"))));
    }
    p = &preset.cast<const Preset&>();
  }
  Constants c{p->parameters, p->rho_f, p->rho_a};
  if (!parameters.is_none()) {
    if (!py::isinstance<Parameters<double>>(parameters)) {
      throw py::type_error("gapstiff: parameters must be a Parameters, not " +
                           std::string(py::str(parameters.get_type().attr("__name__"))));
    }
    c.parameters = parameters.cast<const Parameters<double>&>();
  }
  return c;
}

MixtureArguments mixture_of(const Constants& c, py::handle psi_a, std::optional<double> rho_f,
                            std::optional<double> rho_a, std::optional<double> e_max_a,
                            py::handle mixture) {
  MixtureArguments out{py::float_(0.0), 0.0, rho_f.value_or(c.rho_f), rho_a.value_or(c.rho_a),
                       e_max_a};
  if (!mixture.is_none()) {
    if (!psi_a.is_none() || rho_f || rho_a || e_max_a) {
      throw py::type_error(
          "gapstiff: give the mixture either as mixture=Mixture(...) or as psi_a, rho_f, rho_a, "
          "e_max_a, not both");
    }
    if (!py::isinstance<Mixture>(mixture)) {
      throw py::type_error("gapstiff: mixture must be a Mixture, not " +
                           std::string(py::str(mixture.get_type().attr("__name__"))));
    }
    const auto& m = mixture.cast<const Mixture&>();
    return MixtureArguments{py::float_(m.psi_a), m.psi_a, m.rho_f, m.rho_a, m.e_max_a};
  }
  if (psi_a.is_none()) return out;
  out.psi_a = py::reinterpret_borrow<py::object>(psi_a);
  out.psi_a_scalar.reset();
  if (PyFloat_Check(psi_a.ptr()) || PyLong_Check(psi_a.ptr())) {
    out.psi_a_scalar = py::cast<double>(psi_a);
  } else if (py::isinstance<py::array>(psi_a) &&
             py::reinterpret_borrow<py::array>(psi_a).ndim() == 0) {
    const double x = PyFloat_AsDouble(psi_a.ptr());
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
    } else {
      out.psi_a_scalar = x;
    }
  }
  return out;
}

void bind_types(py::module_& m) {
  py::class_<Parameters<double>>(m, "Parameters",
                                 "The constants of the model, in SI (Eqs. 10, 11, 16).\n\n"
                                 "A: Hardin's coefficient of Eq. (11), dimensionless in G_m / "
                                 "sigma_r (Table 2 prints A in MPa/kPa: A = 1000 x the printed "
                                 "value).\nalpha: void-ratio exponent of Eq. (11), >= 0.\n"
                                 "n: stress exponent of Eq. (10), in [0, 1].\n"
                                 "eta: structure parameter of Eq. (16), >= 0.\n"
                                 "phi_tilde: densest packing fraction of the aggregates, "
                                 "Eq. (14b), in (0, 1).\nsigma_r: reference stress of Eq. (10), "
                                 "Pa (100 kPa).")
      .def(py::init(
               [](double A, double alpha, double n, double eta, double phi_tilde, double sigma_r) {
                 return Parameters<double>{A, alpha, n, eta, phi_tilde, sigma_r};
               }),
           py::arg("A"), py::arg("alpha"), py::arg("n"), py::arg("eta"), py::arg("phi_tilde"),
           py::arg("sigma_r") = units::reference_stress)
      .def_readwrite("A", &Parameters<double>::A)
      .def_readwrite("alpha", &Parameters<double>::alpha)
      .def_readwrite("n", &Parameters<double>::n)
      .def_readwrite("eta", &Parameters<double>::eta)
      .def_readwrite("phi_tilde", &Parameters<double>::phi_tilde)
      .def_readwrite("sigma_r", &Parameters<double>::sigma_r)
      .def("__repr__", &repr_parameters)
      .def("__eq__",
           [](const Parameters<double>& a, const Parameters<double>& b) {
             return a.A == b.A && a.alpha == b.alpha && a.n == b.n && a.eta == b.eta &&
                    a.phi_tilde == b.phi_tilde && a.sigma_r == b.sigma_r;
           })
      .def("__copy__", [](const Parameters<double>& p) { return p; })
      .def(
          "__deepcopy__", [](const Parameters<double>& p, py::handle) { return p; },
          py::arg("memo"));

  py::class_<Mixture>(m, "Mixture",
                      "What the soil is made of: the coarse mass fraction psi_a, the particle "
                      "densities of the fines and of the aggregates (kg/m^3), and optionally the "
                      "loosest void ratio of the aggregates alone, e_max_a, which sets phi_hat "
                      "(Eq. 14a), the end of the matrix-sustained regime.")
      .def(py::init([](double psi_a, double rho_f, double rho_a, std::optional<double> e_max_a) {
             return Mixture{psi_a, rho_f, rho_a, e_max_a};
           }),
           py::arg("psi_a") = 0.0, py::arg("rho_f") = units::quartz_density,
           py::arg("rho_a") = units::quartz_density, py::arg("e_max_a") = py::none())
      .def_readwrite("psi_a", &Mixture::psi_a)
      .def_readwrite("rho_f", &Mixture::rho_f)
      .def_readwrite("rho_a", &Mixture::rho_a)
      .def_readwrite("e_max_a", &Mixture::e_max_a)
      .def("__repr__",
           [](const Mixture& x) {
             return "Mixture(psi_a=" + repr_number(x.psi_a) + ", rho_f=" + repr_number(x.rho_f) +
                    ", rho_a=" + repr_number(x.rho_a) + ", e_max_a=" + repr_optional(x.e_max_a) +
                    ")";
           })
      .def("__eq__", [](const Mixture& a, const Mixture& b) {
        return a.psi_a == b.psi_a && a.rho_f == b.rho_f && a.rho_a == b.rho_a &&
               a.e_max_a == b.e_max_a;
      });

  py::class_<Preset>(m, "Preset",
                     "A row of the paper's Table 2: the fitted constants (SI: A dimensionless, "
                     "1000 x the printed value) with the printed A and the particle densities of "
                     "its source.")
      .def_property_readonly("key", [](const Preset& p) { return std::string(p.key); })
      .def_property_readonly("source", [](const Preset& p) { return std::string(p.source); })
      .def_property_readonly(
          "parameters", [](const Preset& p) { return p.parameters; },
          "the constants in SI (a copy)")
      .def_readonly("A_printed", &Preset::A_printed, "A as printed in Table 2 (MPa/kPa)")
      .def_readonly("rho_f", &Preset::rho_f, "particle density of the fines, kg/m^3")
      .def_readonly("rho_a", &Preset::rho_a, "particle density of the aggregates, kg/m^3")
      .def("__repr__", [](const Preset& p) {
        return "Preset(key='" + std::string(p.key) + "', source='" + std::string(p.source) +
               "', parameters=" + repr_parameters(p.parameters) +
               ", A_printed=" + repr_number(p.A_printed) + ", rho_f=" + repr_number(p.rho_f) +
               ", rho_a=" + repr_number(p.rho_a) + ")";
      });
  py::dict table;
  for (const Preset& p : presets::table2) {
    table[py::str(std::string(p.key))] = py::cast(p, py::return_value_policy::reference);
  }
  m.attr("presets") = table;
  m.attr("A_printed_to_SI") = A_printed_to_SI;

  py::class_<Evaluation>(m, "Evaluation",
                         "The whole picture of one state, as gapstiff-evaluate prints it.")
      .def_readonly("e", &Evaluation::e, "overall void ratio")
      .def_readonly("e_m", &Evaluation::e_m, "matrix void ratio, Eq. (3)")
      .def_readonly("phi_a", &Evaluation::phi_a, "coarse volume fraction, Eq. (2)")
      .def_readonly("psi_a", &Evaluation::psi_a, "coarse mass fraction")
      .def_readonly("sigma3", &Evaluation::sigma3, "confining stress, Pa")
      .def_readonly("G_m", &Evaluation::G_m, "matrix modulus, Eqs. (10)-(12), Pa")
      .def_readonly("xi", &Evaluation::xi, "structure variable, Eq. (16)")
      .def_readonly("G", &Evaluation::G, "overall modulus, Eq. (17), Pa")
      .def_property_readonly(
          "phi_hat",
          [](const Evaluation& v) {
            return v.phi_hat >= 0 ? py::object(py::float_(v.phi_hat)) : py::object(py::none());
          },
          "Eq. (14a), None when e_max_a is unknown")
      .def_property_readonly(
          "regime", [](const Evaluation& v) { return std::string(to_string(v.regime)); },
          "'matrix-sustained' or 'transitional' (phi_hat < phi_a < phi_tilde)")
      .def("__repr__", [](const Evaluation& v) {
        return "Evaluation(e=" + repr_number(v.e) + ", e_m=" + repr_number(v.e_m) +
               ", phi_a=" + repr_number(v.phi_a) + ", psi_a=" + repr_number(v.psi_a) +
               ", sigma3=" + repr_number(v.sigma3) + ", G_m=" + repr_number(v.G_m) +
               ", xi=" + repr_number(v.xi) + ", G=" + repr_number(v.G) +
               ", phi_hat=" + (v.phi_hat >= 0 ? repr_number(v.phi_hat) : std::string("None")) +
               ", regime='" + to_string(v.regime) + "')";
      });

  py::class_<GradientResult>(m, "ShearModulusGradient",
                             "G and its derivatives with respect to the state at a fixed "
                             "mixture: d ln G / d e = -alpha / e - eta phi_a / ((1 + e)(phi_tilde "
                             "- phi_a)), d ln G / d sigma3 = n / sigma3.")
      .def_readonly("G", &GradientResult::G, "Pa")
      .def_readonly("dG_de", &GradientResult::dG_de, "Pa")
      .def_readonly("dG_dsigma3", &GradientResult::dG_dsigma3, "dimensionless (Pa / Pa)")
      .def_readonly("dlnG_de", &GradientResult::dlnG_de)
      .def_readonly("dlnG_dsigma3", &GradientResult::dlnG_dsigma3, "1/Pa")
      .def("__repr__", [](const GradientResult& g) {
        return "ShearModulusGradient(G=" + std::string(py::repr(g.G)) +
               ", dG_de=" + std::string(py::repr(g.dG_de)) +
               ", dG_dsigma3=" + std::string(py::repr(g.dG_dsigma3)) +
               ", dlnG_de=" + std::string(py::repr(g.dlnG_de)) +
               ", dlnG_dsigma3=" + std::string(py::repr(g.dlnG_dsigma3)) + ")";
      });
}

}  // namespace gapstiff::python
