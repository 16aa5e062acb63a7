// The model's functions on numbers and numpy arrays: G (Eq. 12 + 17) and its gradient, the
// matrix modulus (Eqs. 10-11), the structure variable (Eq. 16), the phase relations (Eqs. 1-4,
// 14) and their inverses. Numbers go to the library's scalar entry points; arrays of doubles to
// the checked array path of homogenized.hpp read in place (a StateView), arrays of floats to its
// float path.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <gapstiff/homogenized.hpp>
#include <limits>
#include <tuple>
#include <utility>

#include "arrays.hpp"
#include "bindings.hpp"
#include "fastcall.hpp"
#include "types.hpp"

namespace gapstiff::python {

namespace {

template <class V>
struct tag {
  using type = V;
};

/// An array type for n values: on the stack for a block, on the heap for all the flattened states
/// of a refusal.
template <class Scalar, class F>
Diagnostic with_array_type(Index n, F&& f) {
  if (n <= block_length) {
    return f(tag<Eigen::Array<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, block_length, 1>>{});
  }
  return f(tag<Eigen::Array<Scalar, Eigen::Dynamic, 1>>{});
}

/// The diagnostic of a library call that throws invalid_state (other exceptions pass).
template <class F>
Diagnostic attempt(F&& f) {
  try {
    f();
  } catch (const invalid_state& ex) {
    return ex.diagnostic();
  }
  return {};
}

template <class Scalar>
ConstArrayView<Scalar> view(const void* p, Index offset, Index n) {
  return ConstArrayView<Scalar>(static_cast<const Scalar*>(p) + offset, n);
}
template <class Scalar>
ArrayView<Scalar> view(void* p, Index offset, Index n) {
  return ArrayView<Scalar>(static_cast<Scalar*>(p) + offset, n);
}

/// Calls f(mixture, offset, length) for every run of equal psi_a among n states (the library's
/// Mixture holds one psi_a), once with no states when n = 0. A refusal of psi_a names the first
/// state of its run.
template <class F>
Diagnostic for_each_mixture(const double* psi, Index n, bool uniform, const MixtureArguments& mx,
                            F&& f) {
  const auto mixture = [&](double psi_a) { return Mixture{psi_a, mx.rho_f, mx.rho_a, mx.e_max_a}; };
  if (n == 0) return f(mixture(mx.psi_a_scalar.value_or(0.0)), 0, 0);
  for (Index start = 0; start < n;) {
    Index end = uniform ? n : start + 1;
    while (end < n && psi[end] == psi[start]) ++end;
    Diagnostic d = f(mixture(psi[start]), start, end - start);
    if (!d.ok()) {
      if (d.index >= 0) {
        d.index += start;
      } else if (std::string_view(d.quantity) == "psi_a") {
        d.index = start;
      }
      return d;
    }
    start = end;
  }
  return {};
}

// --- G, its gradient, and the whole picture of one state -------------------------------------

struct StateArguments {
  py::object e, sigma3, mu_sigma;
};

bool all_numbers(std::initializer_list<py::handle> values) {
  for (const py::handle h : values) {
    if (!is_python_number(h)) return false;
  }
  return true;
}

std::array<Input, 4> state_inputs(const StateArguments& s, const MixtureArguments& mx) {
  return {Input{"e", s.e}, Input{"sigma3", s.sigma3}, Input{"mu_sigma", s.mu_sigma},
          Input{"psi_a", mx.psi_a, true}};
}

template <class Scalar>
py::object shear_modulus_arrays(const Constants& c, const MixtureArguments& mx,
                                const StateArguments& s, py::handle out) {
  Elementwise<Scalar, 4, 1> states(state_inputs(s, mx), out);
  const Parameters<Scalar> p = c.parameters.template cast<Scalar>();
  const bool psi_uniform = states.uniform(3);
  const Diagnostic d = states.run(
      [&](const std::array<const void*, 4>& in, const std::array<void*, 1>& g, Index n) {
        return for_each_mixture(
            static_cast<const double*>(in[3]), n, psi_uniform, mx,
            [&](const Mixture& m, Index i, Index len) {
              return try_shear_modulus(
                  p, m,
                  StateView<Scalar>{view<Scalar>(in[0], i, len), view<Scalar>(in[1], i, len),
                                    view<Scalar>(in[2], i, len)},
                  view<Scalar>(g[0], i, len));
            });
      },
      std::numeric_limits<Index>::max());
  if (!d.ok()) raise(d);
  return states.result();
}

py::object shear_modulus_py(const Constants& c, const MixtureArguments& mx, const StateArguments& s,
                            py::handle out) {
  if (out.is_none() && all_numbers({s.e, s.sigma3, mx.psi_a, s.mu_sigma})) {
    const Mixture m{number_value(mx.psi_a), mx.rho_f, mx.rho_a, mx.e_max_a};
    return py::float_(shear_modulus(
        c.parameters, m,
        State<double>{number_value(s.e), number_value(s.sigma3), number_value(s.mu_sigma)}));
  }
  if (precision_of(state_inputs(s, mx)) == Precision::single) {
    return shear_modulus_arrays<float>(c, mx, s, out);
  }
  return shear_modulus_arrays<double>(c, mx, s, out);
}

template <class Scalar>
GradientResult gradient_arrays(const Constants& c, const MixtureArguments& mx,
                               const StateArguments& s) {
  Elementwise<Scalar, 4, 5> states(state_inputs(s, mx));
  const Parameters<Scalar> p = c.parameters.template cast<Scalar>();
  const bool psi_uniform = states.uniform(3);
  const Diagnostic d = states.run(
      [&](const std::array<const void*, 4>& in, const std::array<void*, 5>& out, Index n) {
        return for_each_mixture(static_cast<const double*>(in[3]), n, psi_uniform, mx,
                                [&](const Mixture& m, Index i, Index len) {
                                  return with_array_type<Scalar>(len, [&](auto t) {
                                    using A = typename decltype(t)::type;
                                    return attempt([&] {
                                      const State<A> state{A(view<Scalar>(in[0], i, len)),
                                                           A(view<Scalar>(in[1], i, len)),
                                                           A(view<Scalar>(in[2], i, len))};
                                      const ShearModulusGradient<A> g =
                                          shear_modulus_gradient(p, m, state);
                                      view<Scalar>(out[0], i, len) = g.G;
                                      view<Scalar>(out[1], i, len) = g.dG_de;
                                      view<Scalar>(out[2], i, len) = g.dG_dsigma3;
                                      view<Scalar>(out[3], i, len) = g.dlnG_de;
                                      view<Scalar>(out[4], i, len) = g.dlnG_dsigma3;
                                    });
                                  });
                                });
      },
      block_length);
  if (!d.ok()) raise(d);
  return GradientResult{states.result(0), states.result(1), states.result(2), states.result(3),
                        states.result(4)};
}

GradientResult gradient_py(const Constants& c, const MixtureArguments& mx,
                           const StateArguments& s) {
  if (all_numbers({s.e, s.sigma3, mx.psi_a, s.mu_sigma})) {
    const Mixture m{number_value(mx.psi_a), mx.rho_f, mx.rho_a, mx.e_max_a};
    const auto g = shear_modulus_gradient(
        c.parameters, m,
        State<double>{number_value(s.e), number_value(s.sigma3), number_value(s.mu_sigma)});
    return GradientResult{py::float_(g.G), py::float_(g.dG_de), py::float_(g.dG_dsigma3),
                          py::float_(g.dlnG_de), py::float_(g.dlnG_dsigma3)};
  }
  if (precision_of(state_inputs(s, mx)) == Precision::single) {
    return gradient_arrays<float>(c, mx, s);
  }
  return gradient_arrays<double>(c, mx, s);
}

Evaluation evaluate_py(const Constants& c, const MixtureArguments& mx, const StateArguments& s) {
  const auto one = [](const char* name, py::handle x) {
    if (!is_python_number(x)) {
      throw py::type_error(std::string("gapstiff: evaluate takes one state: ") + name +
                           " must be a number (arrays: shear_modulus and the relations)");
    }
    return number_value(x);
  };
  return evaluate(
      c.parameters, Mixture{one("psi_a", mx.psi_a), mx.rho_f, mx.rho_a, mx.e_max_a},
      State<double>{one("e", s.e), one("sigma3", s.sigma3), one("mu_sigma", s.mu_sigma)});
}

// --- element-wise relations: the matrix modulus, xi, the phase relations ---------------------

/// relation(x...) element-wise over K arguments: the library's checked function on numbers, on
/// blocks of arrays otherwise (relation is generic in the scalar: double, or arrays of float or
/// double).
template <class Scalar, std::size_t K, class Relation>
py::object relation_arrays(const std::array<Input, K>& inputs, py::handle out,
                           const Relation& relation) {
  Elementwise<Scalar, K, 1> args(inputs, out);
  const Diagnostic d = args.run(
      [&](const std::array<const void*, K>& in, const std::array<void*, 1>& result, Index n) {
        return with_array_type<Scalar>(n, [&](auto t) {
          using A = typename decltype(t)::type;
          return attempt([&] {
            std::array<A, K> x;
            for (std::size_t k = 0; k < K; ++k) x[k] = view<Scalar>(in[k], 0, n);
            view<Scalar>(result[0], 0, n) = std::apply(relation, x);
          });
        });
      },
      block_length);
  if (!d.ok()) raise(d);
  return args.result();
}

template <std::size_t K, class Relation>
py::object relation(const std::array<Input, K>& inputs, py::handle out, const Relation& r) {
  bool numbers = out.is_none();
  for (const Input& in : inputs) numbers = numbers && is_python_number(in.value);
  if (numbers) {
    std::array<double, K> x;
    for (std::size_t k = 0; k < K; ++k) x[k] = number_value(inputs[k].value);
    return py::float_(std::apply(r, x));
  }
  if (precision_of(inputs) == Precision::single) return relation_arrays<float>(inputs, out, r);
  return relation_arrays<double>(inputs, out, r);
}

/// The scalar S of a value of type T (the element of an array).
template <class T>
using scalar_of = gapstiff::detail::element_t<std::decay_t<T>>;

py::object matrix_shear_modulus_py(py::object e_m, py::object sigma3, py::object mu_sigma,
                                   py::handle preset, py::handle parameters, py::handle out) {
  const Parameters<double> p = constants_of(preset, parameters).parameters;
  return relation(
      std::array<Input, 3>{Input{"e_m", e_m}, Input{"sigma3", sigma3}, Input{"mu_sigma", mu_sigma}},
      out, [&](const auto& x, const auto& s3, const auto& mu) {
        using S = scalar_of<decltype(x)>;
        return matrix_shear_modulus(p.template cast<S>(), x, s3, mu);
      });
}

py::object structure_variable_py(py::object phi_a, std::optional<double> eta,
                                 std::optional<double> phi_tilde, py::handle preset,
                                 py::handle parameters, py::handle out) {
  if (eta.has_value() != phi_tilde.has_value()) {
    throw py::type_error("gapstiff: give eta and phi_tilde together, or neither");
  }
  if (eta && (!preset.is_none() || !parameters.is_none())) {
    throw py::type_error(
        "gapstiff: give eta and phi_tilde, or a preset or parameters to take them from, not both");
  }
  const Parameters<double> p = constants_of(preset, parameters).parameters;
  const double h = eta.value_or(p.eta);
  const double pt = phi_tilde.value_or(p.phi_tilde);
  return relation(std::array<Input, 1>{Input{"phi_a", phi_a}}, out, [&](const auto& x) {
    using S = scalar_of<decltype(x)>;
    return structure_variable(x, S(h), S(pt));
  });
}

/// A relation of the arguments `names` (K of them), optionally followed by the densities rho_f,
/// rho_a (quartz by default), with out= by keyword.
template <std::size_t K, bool with_densities, class F>
void def_relation(py::module_& m, const char* name, std::array<const char*, K> names,
                  const char* text, const char* doc, F f) {
  Signature s{name, std::vector<const char*>(names.begin(), names.end()), K, K, text};
  if constexpr (with_densities) {
    s.parameters.push_back("rho_f");
    s.parameters.push_back("rho_a");
    s.positional += 2;
  }
  s.parameters.push_back("out");
  def_fast(m, s, doc, [names, f](const Arguments& a) {
    std::array<Input, K> in;
    for (std::size_t k = 0; k < K; ++k) in[k] = Input{names[k], a.get(k)};
    const double rho_f = with_densities ? a.number(K, units::quartz_density) : 0.0;
    const double rho_a = with_densities ? a.number(K + 1, units::quartz_density) : 0.0;
    const py::object out = a.get(with_densities ? K + 2 : K);
    return relation(in, out, [&](const auto& first, const auto&... rest) {
      using S = scalar_of<decltype(first)>;
      if constexpr (with_densities) {
        return f(first, rest..., S(rho_f), S(rho_a));
      } else {
        return f(first, rest...);
      }
    });
  });
}

// Generic forwarders to the library's function templates (a template cannot be passed as such).
#define GAPSTIFF_FORWARD(fn) [](const auto&... x) { return gapstiff::fn(x...); }

/// The parameters of the calls on a state: e, sigma3, psi_a, mu_sigma, then by keyword the
/// constants and the mixture.
const std::vector<const char*> state_parameters{"e",       "sigma3",     "psi_a", "mu_sigma",
                                                "preset",  "parameters", "rho_f", "rho_a",
                                                "e_max_a", "mixture"};
const char* const state_signature =
    "(e, sigma3, psi_a=None, mu_sigma=1.0, *, preset=None, parameters=None, rho_f=None, "
    "rho_a=None, e_max_a=None, mixture=None";

struct StateCall {
  Constants constants;
  MixtureArguments mixture;
  StateArguments state;
};

StateCall state_call(const Arguments& a) {
  const Constants c = constants_of(a.get(4), a.get(5));
  MixtureArguments mx = mixture_of(c, a.get(2), a.optional_number(6), a.optional_number(7),
                                   a.optional_number(8), a.get(9));
  return StateCall{c, std::move(mx), StateArguments{a.get(0), a.get(1), a.get(3, py::float_(1.0))}};
}

}  // namespace

void bind_model(py::module_& m) {
  std::vector<const char*> with_out = state_parameters;
  with_out.push_back("out");
  static const std::string shear_modulus_text = std::string(state_signature) + ", out=None)";
  def_fast(m, Signature{"shear_modulus", with_out, 4, 2, shear_modulus_text.c_str()},
           R"(The homogenized small-strain shear modulus G (Pa), Eq. (12) + Eq. (17):
G = xi(phi_a) G_m(e_m, sigma3), G_m = A sigma_r e_m^-alpha (mu_sigma sigma3 / sigma_r)^n
(Eqs. 10-12), xi = (phi_tilde / (phi_tilde - phi_a))^eta (Eq. 16, corrected), with e_m and phi_a
from e and psi_a by Eqs. (2)-(3).

e: overall void ratio; sigma3: effective confining stress, Pa; psi_a: coarse mass fraction
(default 0); mu_sigma: sigma3_m / sigma3 (Eq. 12; 1 for lab data). Numbers or numpy arrays,
broadcast together; float32 states give float32 G (psi_a is read as float64, as the library's
Mixture holds it). The constants come from `preset` (a Preset or its key; default
'dem-spherical', as gapstiff-evaluate) or `parameters`; the densities from the preset or rho_f,
rho_a (kg/m^3); e_max_a (Eq. 14a) is checked if given; or give mixture=Mixture(...) instead of
psi_a, rho_f, rho_a, e_max_a. `out`: an array of the result's shape and dtype to write into.

Raises InvalidState (a ValueError) with the library's message for an invalid input, naming an
array element by its position in the flattened broadcast result.)",
           [](const Arguments& a) {
             const StateCall c = state_call(a);
             return shear_modulus_py(c.constants, c.mixture, c.state, a.get(10));
           });

  static const std::string state_text = std::string(state_signature) + ")";
  def_fast(m, Signature{"shear_modulus_gradient", state_parameters, 4, 2, state_text.c_str()},
           R"(G (Eq. 12 + 17) and its derivatives with respect to the state at a fixed mixture
(psi_a, hence e_m / e, fixed): d ln G / d e = -alpha / e - eta phi_a / ((1 + e)(phi_tilde -
phi_a)), d ln G / d sigma3 = n / sigma3. Arguments as for shear_modulus; returns a
ShearModulusGradient (G, dG_de, dG_dsigma3, dlnG_de, dlnG_dsigma3), each a float or an array.)",
           [](const Arguments& a) {
             const StateCall c = state_call(a);
             return py::cast(gradient_py(c.constants, c.mixture, c.state));
           });

  def_fast(m, Signature{"evaluate", state_parameters, 4, 2, state_text.c_str()},
           R"(The whole picture of one state, as gapstiff-evaluate prints it: e, e_m (Eq. 3),
phi_a (Eq. 2), G_m (Eqs. 10-12), xi (Eq. 16), G (Eq. 17), phi_hat (Eq. 14a, when e_max_a is
given) and the regime. Arguments as for shear_modulus, numbers only. Raises InvalidState also
when G is representable but G_m or xi is not.)",
           [](const Arguments& a) {
             const StateCall c = state_call(a);
             return py::cast(evaluate_py(c.constants, c.mixture, c.state));
           });

  def_fast(m,
           Signature{"matrix_shear_modulus",
                     {"e_m", "sigma3", "mu_sigma", "preset", "parameters", "out"},
                     3,
                     2,
                     "(e_m, sigma3, mu_sigma=1.0, *, preset=None, parameters=None, out=None)"},
           R"(The matrix modulus G_m (Pa), Hardin's relation in the paper's form, Eqs. (10)-(12):
G_m = A sigma_r e_m^-alpha (mu_sigma sigma3 / sigma_r)^n. e_m: matrix void ratio; sigma3: Pa.
Constants from `preset` (default 'dem-spherical') or `parameters`.)",
           [](const Arguments& a) {
             return matrix_shear_modulus_py(a.get(0), a.get(1), a.get(2, py::float_(1.0)), a.get(3),
                                            a.get(4), a.get(5));
           });

  def_fast(m,
           Signature{"structure_variable",
                     {"phi_a", "eta", "phi_tilde", "preset", "parameters", "out"},
                     3,
                     1,
                     "(phi_a, eta=None, phi_tilde=None, *, preset=None, parameters=None, "
                     "out=None)"},
           R"(The structure variable xi = G / G_m, Eq. (16) corrected:
xi = (phi_tilde / (phi_tilde - phi_a))^eta, for 0 <= phi_a < phi_tilde (the printed Eq. (16)
has phi_hat in the denominator; only phi_tilde - phi_a meets Eq. (15) and Table 2). eta and
phi_tilde given together, or taken from `preset` (default 'dem-spherical') or `parameters`.)",
           [](const Arguments& a) {
             return structure_variable_py(a.get(0), a.optional_number(1), a.optional_number(2),
                                          a.get(3), a.get(4), a.get(5));
           });

  const char* densities = "rho_f=2650.0, rho_a=2650.0, *, out=None)";
  static const std::string e_psi = std::string("(e, psi_a, ") + densities;
  static const std::string psi = std::string("(psi_a, ") + densities;
  static const std::string phi_e = std::string("(phi_a, e, ") + densities;
  def_relation<2, true>(m, "matrix_void_ratio", {"e", "psi_a"}, e_psi.c_str(),
                        R"(Eq. (3): the matrix void ratio e_m = (1 + r) e,
r = psi_a rho_f / ((1 - psi_a) rho_a), from the overall void ratio e and the coarse mass fraction
psi_a (densities in any one unit; quartz by default).)",
                        GAPSTIFF_FORWARD(matrix_void_ratio));
  def_relation<2, true>(m, "coarse_volume_fraction", {"e", "psi_a"}, e_psi.c_str(),
                        R"(Eqs. (2)-(3): the coarse volume fraction phi_a from e and psi_a,
as phi_a = s / (1 + e), s = psi_a rho_f / (psi_a rho_f + (1 - psi_a) rho_a) (the aggregates'
share of the solids): Eq. (2) without its cancellation at small psi_a.)",
                        GAPSTIFF_FORWARD(coarse_volume_fraction));
  def_relation<1, true>(m, "aggregate_solid_share", {"psi_a"}, psi.c_str(),
                        R"(The aggregates' share of the solid volume (Eqs. 2-3),
s = psi_a rho_f / (psi_a rho_f + (1 - psi_a) rho_a).)",
                        GAPSTIFF_FORWARD(aggregate_solid_share));
  def_relation<1, true>(m, "solid_volume_ratio", {"psi_a"}, psi.c_str(),
                        R"(The solid-volume ratio of Eq. (3), r = V_a / V_f =
psi_a rho_f / ((1 - psi_a) rho_a).)",
                        GAPSTIFF_FORWARD(solid_volume_ratio));
  def_relation<2, true>(m, "coarse_mass_fraction", {"phi_a", "e"}, phi_e.c_str(),
                        R"(Inverse of Eqs. (2)-(3) for psi_a: with s = phi_a (1 + e),
psi_a = s rho_a / (s rho_a + (1 - s) rho_f).)",
                        GAPSTIFF_FORWARD(coarse_mass_fraction));
  def_relation<3, false>(m, "coarse_volume_fraction_from_volumes", {"V_a", "V_f", "V_v"},
                         "(V_a, V_f, V_v, *, out=None)",
                         R"(Eq. (1): phi_a = V_a / (V_v + V_f + V_a) from the partial volumes of
the aggregates, the fines and the voids.)",
                         GAPSTIFF_FORWARD(coarse_volume_fraction_from_volumes));
  def_relation<2, false>(m, "coarse_volume_fraction_from_void_ratios", {"e", "e_m"},
                         "(e, e_m, *, out=None)",
                         R"(Eq. (2) as printed: phi_a = (e_m - e) / (e_m (1 + e)), from the
overall and the matrix void ratio (0 < e <= e_m).)",
                         GAPSTIFF_FORWARD(coarse_volume_fraction_from_void_ratios));
  def_relation<2, false>(m, "void_ratio_from_matrix", {"e_m", "phi_a"}, "(e_m, phi_a, *, out=None)",
                         R"(Inverse of Eq. (2) for e ("ideal mixing": the matrix keeps its void
ratio): e = e_m (1 - phi_a) / (1 + e_m phi_a).)",
                         GAPSTIFF_FORWARD(void_ratio_from_matrix));
  def_relation<2, false>(m, "matrix_void_ratio_from_fraction", {"e", "phi_a"},
                         "(e, phi_a, *, out=None)",
                         R"(Inverse of Eq. (2) for e_m: e_m = e / (1 - phi_a (1 + e)).)",
                         GAPSTIFF_FORWARD(matrix_void_ratio_from_fraction));
  def_relation<2, false>(m, "void_ratio_after_volumetric_strain", {"e0", "eps_v"},
                         "(e0, eps_v, *, out=None)",
                         R"(Eq. (4): the void ratio after a volumetric strain eps_v (logarithmic,
compression positive), e = (1 + e0) exp(-eps_v) - 1, computed as e0 + (1 + e0) expm1(-eps_v).)",
                         GAPSTIFF_FORWARD(void_ratio_after_volumetric_strain));
  def_relation<1, false>(m, "packing_fraction", {"e_a"}, "(e_a, *, out=None)",
                         R"(Eq. (14): the volume fraction 1 / (1 + e_a) of a packing of
aggregates at void ratio e_a.)",
                         GAPSTIFF_FORWARD(packing_fraction));
  def_relation<1, false>(m, "matrix_sustained_limit", {"e_max_a"}, "(e_max_a, *, out=None)",
                         R"(Eq. (14a): phi_hat = 1 / (1 + e_max^a), where the matrix-sustained
structure ends.)",
                         GAPSTIFF_FORWARD(matrix_sustained_limit));
  def_relation<1, false>(m, "densest_packing_fraction", {"e_min_a"}, "(e_min_a, *, out=None)",
                         R"(Eq. (14b): phi_tilde = 1 / (1 + e_min^a), the densest packing of the
aggregates (the pole of xi).)",
                         GAPSTIFF_FORWARD(densest_packing_fraction));

  m.def(
      "_last_kernel_interval",
      [] {
        const KernelInterval& k = last_kernel_interval();
        return std::make_pair(k.start, k.end);
      },
      "(start, end) in time.monotonic_ns() of this thread's last array evaluation with the GIL "
      "released (for the tests).");
}

}  // namespace gapstiff::python
