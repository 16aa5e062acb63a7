// gapstiff.hypoelastic_update: the hypoelastic update of gapstiff/elasticity.hpp (G of Eq. 17
// with sigma3 = p', a constant Poisson's ratio) for every quadrature point of an FE mesh in one
// call: the library's hypoelastic_update per point, the call the UMAT makes
// (examples/adapters/abaqus/umat.cpp), with a refusal flag and the library's message per point
// instead of one exception for the whole batch.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <gapstiff/elasticity.hpp>
#include <gapstiff/homogenized.hpp>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"

namespace gapstiff::python {

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The result of one call: per point (flattened in C order as `index`), arrays shaped like the
/// input's points.
struct UpdateArrays {
  py::array stress, e, tangent, secant, G, G_theta, p_mean, phi_a, iterations, refused;
  std::map<py::ssize_t, std::string> reasons;
  std::map<py::ssize_t, std::string> quantities;
};

Integration rule_of(const std::string& name) {
  for (const Integration k :
       {Integration::forward_euler, Integration::midpoint, Integration::backward_euler}) {
    if (name == to_string(k)) return k;
  }
  throw py::value_error("gapstiff: rule = '" + name +
                        "'; allowed: 'forward-euler', 'midpoint', 'backward-euler'");
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    s += std::to_string(a.shape(k));
    s += (a.ndim() == 1 || k + 1 < a.ndim()) ? "," : "";
    if (k + 1 < a.ndim()) s += " ";
  }
  return s + ")";
}

/// The array shape (points..., extra...) as a vector.
std::vector<py::ssize_t> shape_with(const std::vector<py::ssize_t>& points,
                                    std::initializer_list<py::ssize_t> extra) {
  std::vector<py::ssize_t> s = points;
  s.insert(s.end(), extra);
  return s;
}

UpdateArrays hypoelastic_update_py(const py::object& stress_in, const py::object& e_in,
                                   const py::object& dstrain_in, const py::object& psi_a,
                                   const py::object& preset, const py::object& parameters,
                                   std::optional<double> rho_f, std::optional<double> rho_a,
                                   const py::object& mixture, double nu, const std::string& rule) {
  const Constants c = constants_of(preset, parameters);
  const MixtureArguments mx = mixture_of(c, psi_a, rho_f, rho_a, std::nullopt, mixture);
  if (!mx.psi_a_scalar) {
    throw py::type_error(
        "gapstiff: hypoelastic_update takes psi_a as one number (the mixture of "
        "the whole call)");
  }
  const Mixture mix{*mx.psi_a_scalar, mx.rho_f, mx.rho_a, std::nullopt};
  const Integration integration = rule_of(rule);
  const Diagnostic bad =
      first_failure(check_parameters(c.parameters), check_mixture(mix),
                    check_range("nu", nu, -1.0L, false, 0.5L, false, "(-1, 0.5)"));
  if (!bad.ok()) raise(bad);
  const BulkShearRatio ratio = BulkShearRatio::from_poisson(nu);

  const Doubles stress = Doubles::ensure(stress_in);
  const Doubles dstrain = Doubles::ensure(dstrain_in);
  if (!stress || !dstrain) {
    PyErr_Clear();
    throw py::type_error("gapstiff: stress and dstrain must be arrays of numbers");
  }
  const py::ssize_t ntens = stress.ndim() >= 1 ? stress.shape(stress.ndim() - 1) : 0;
  if (stress.ndim() < 1 || (ntens != 4 && ntens != 6)) {
    throw py::value_error("gapstiff: stress has shape " + shape_text(stress) +
                          "; allowed: (..., 6) (11, 22, 33, 12, 13, 23) or (..., 4) (plane "
                          "strain, axisymmetric: 11, 22, 33, 12)");
  }
  if (dstrain.ndim() != stress.ndim() ||
      !std::equal(stress.shape(), stress.shape() + stress.ndim(), dstrain.shape())) {
    throw py::value_error("gapstiff: dstrain has shape " + shape_text(dstrain) +
                          "; allowed: the shape of stress, " + shape_text(stress));
  }
  const std::vector<py::ssize_t> points(stress.shape(), stress.shape() + stress.ndim() - 1);
  py::ssize_t n = 1;
  for (const py::ssize_t k : points) n *= k;
  // e: one number for every point, or an array of the points' shape
  Doubles e = Doubles::ensure(e_in);
  if (!e) {
    PyErr_Clear();
    throw py::type_error("gapstiff: e must be a number or an array of numbers");
  }
  const bool e_scalar = e.ndim() == 0;
  if (!e_scalar && (e.ndim() != static_cast<py::ssize_t>(points.size()) ||
                    !std::equal(points.begin(), points.end(), e.shape()))) {
    throw py::value_error("gapstiff: e has shape " + shape_text(e) +
                          "; allowed: a number or the points' shape, stress.shape[:-1]");
  }

  UpdateArrays out;
  Doubles s1(shape_with(points, {ntens}));
  Doubles e1(points);
  Doubles tangent(shape_with(points, {ntens, ntens}));
  Doubles secant(shape_with(points, {ntens, ntens}));
  Doubles G(points), G_theta(points), p_mean(points), phi_a(points);
  py::array_t<int> iterations(points);
  py::array_t<bool> refused(points);

  const double* ps = stress.data();
  const double* pd = dstrain.data();
  const double* pe = e.data();
  double* ws = s1.mutable_data();
  double* we = e1.mutable_data();
  double* wt = tangent.mutable_data();
  double* wsec = secant.mutable_data();
  double* wG = G.mutable_data();
  double* wGt = G_theta.mutable_data();
  double* wp = p_mean.mutable_data();
  double* wphi = phi_a.mutable_data();
  int* wit = iterations.mutable_data();
  bool* wref = refused.mutable_data();
  std::vector<std::pair<py::ssize_t, Diagnostic>> refusals;
  {
    py::gil_scoped_release unlocked;
    const Tangent6<double> D_hat = unit_isotropic_tangent(ratio);
    // the UMAT's tangent for a refused increment: isotropic with G = A sigma_r
    const Tangent6<double> fallback = D_hat * (c.parameters.A * c.parameters.sigma_r);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (py::ssize_t i = 0; i < n; ++i) {
      Voigt6<double> s0 = Voigt6<double>::Zero();
      Voigt6<double> de = Voigt6<double>::Zero();
      for (py::ssize_t k = 0; k < ntens; ++k) {
        s0(k) = ps[i * ntens + k];
        de(k) = pd[i * ntens + k];
      }
      const double e0 = pe[e_scalar ? 0 : i];
      const auto r = hypoelastic_update(
          c.parameters, mix, ratio, PointState<double>::from_void_ratio(s0, e0), de, integration);
      const bool ok = r.ok();
      if (!ok) refusals.emplace_back(i, r.diagnostic);
      const Tangent6<double> secant_i = ok ? Tangent6<double>(D_hat * r.G_theta) : fallback;
      for (py::ssize_t k = 0; k < ntens; ++k) {
        ws[i * ntens + k] = ok ? r.stress(k) : s0(k);
        for (py::ssize_t j = 0; j < ntens; ++j) {
          wt[(i * ntens + k) * ntens + j] = ok ? r.tangent(k, j) : fallback(k, j);
          wsec[(i * ntens + k) * ntens + j] = secant_i(k, j);
        }
      }
      we[i] = ok ? r.e : e0;
      wG[i] = ok ? r.G : nan;
      wGt[i] = ok ? r.G_theta : nan;
      wp[i] = ok ? r.p_mean : mean_effective_stress(s0);
      wphi[i] = ok ? r.phi_a : nan;
      wit[i] = ok ? r.iterations : 0;
      wref[i] = !ok;
    }
  }
  for (const auto& [i, d] : refusals) {
    out.reasons[i] = d.message();
    out.quantities[i] = d.quantity != nullptr ? d.quantity : "";
  }
  out.stress = std::move(s1);
  out.e = std::move(e1);
  out.tangent = std::move(tangent);
  out.secant = std::move(secant);
  out.G = std::move(G);
  out.G_theta = std::move(G_theta);
  out.p_mean = std::move(p_mean);
  out.phi_a = std::move(phi_a);
  out.iterations = std::move(iterations);
  out.refused = std::move(refused);
  return out;
}

const char* const update_doc =
    R"(One hypoelastic increment at every point of an array of Gauss points: the library's
hypoelastic_update (gapstiff/elasticity.hpp), the call the UMAT makes, per point. The law:
d sigma = G(e, p') D_hat d eps, G of Eq. (12) + Eq. (17) with sigma3 = p' = -tr(sigma)/3 and
mu_sigma = 1, K = 2(1 + nu) / (3(1 - 2 nu)) G, e after the increment by Eq. (4); integrated by
the generalised midpoint rule `rule` ('midpoint', 'forward-euler' or 'backward-euler').

stress: (..., 6) in Abaqus order 11, 22, 33, 12, 13, 23, or (..., 4) (plane strain,
axisymmetric: 11, 22, 33, 12), tension-positive, Pa; dstrain: the strain increment, same shape,
engineering shear; e: the void ratio at the start of the increment, one number or an array of
the points' shape stress.shape[:-1]. psi_a (one number), preset, parameters, rho_f, rho_a,
mixture: as for shear_modulus; nu: Poisson's ratio.

Returns a HypoelasticUpdate: stress, e, the consistent tangent DDSDDE = d sigma_1 / d(d eps)
(..., ntens, ntens; not symmetric for a finite increment with rule != 'forward-euler'), the
secant G_theta D_hat (stress - stress_0 = secant @ dstrain), G, G_theta, p_mean, phi_a,
iterations, and per point `refused` with `reasons` / `quantities` by flat (C-order) index: a
point whose increment the library refuses (p' <= 0 at the start or the end, i.e. tension;
phi_a >= phi_tilde; e <= 0; a failed Newton iteration for p'; a non-finite input) keeps its
stress and e, gets the UMAT's fallback tangent (isotropic, G = A sigma_r) and NaN for G, G_theta
and phi_a; the caller cuts the increment (the UMAT's PNEWDT). Invalid constants, mixture or nu
raise InvalidState for the whole call.)";

}  // namespace

void bind_elasticity(py::module_& m) {
  py::class_<UpdateArrays>(m, "HypoelasticUpdate",
                           "The result of hypoelastic_update: per point, arrays shaped like the "
                           "input's points (stress.shape[:-1]).")
      .def_readonly("stress", &UpdateArrays::stress, "end-of-increment stress, Pa")
      .def_readonly("e", &UpdateArrays::e, "end-of-increment void ratio, Eq. (4)")
      .def_readonly("tangent", &UpdateArrays::tangent,
                    "consistent tangent d sigma_1 / d(d eps) (DDSDDE), Pa")
      .def_readonly("secant", &UpdateArrays::secant,
                    "G_theta D_hat: stress - stress_0 = secant @ dstrain, Pa")
      .def_readonly("G", &UpdateArrays::G, "G(e, p') at the end of the increment, Pa")
      .def_readonly("G_theta", &UpdateArrays::G_theta, "the G of the increment, Pa")
      .def_readonly("p_mean", &UpdateArrays::p_mean, "end-of-increment p', Pa")
      .def_readonly("phi_a", &UpdateArrays::phi_a, "end-of-increment phi_a, Eq. (2)")
      .def_readonly("iterations", &UpdateArrays::iterations, "Newton iterations for p'")
      .def_readonly("refused", &UpdateArrays::refused, "True where the increment is refused")
      .def_readonly("reasons", &UpdateArrays::reasons,
                    "the library's message per refused point, by flat (C-order) index")
      .def_readonly("quantities", &UpdateArrays::quantities,
                    "the refused quantity per refused point (\"p' at the end of the "
                    "increment\", \"phi_a\", ...), by flat index");
  m.def("hypoelastic_update", &hypoelastic_update_py, update_doc, py::arg("stress"), py::arg("e"),
        py::arg("dstrain"), py::kw_only(), py::arg("psi_a") = py::none(),
        py::arg("preset") = py::none(), py::arg("parameters") = py::none(),
        py::arg("rho_f") = py::none(), py::arg("rho_a") = py::none(),
        py::arg("mixture") = py::none(), py::arg("nu") = 0.2, py::arg("rule") = "midpoint");
}

}  // namespace gapstiff::python
