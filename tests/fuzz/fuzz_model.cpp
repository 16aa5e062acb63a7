// libFuzzer target: the model's entry points on arbitrary doubles (NaN, inf, denormals,
// negatives). For valid input the result is finite and positive; otherwise the documented
// refusal. Throwing and non-throwing entry points must agree. Anything else aborts.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <gapstiff/gapstiff.hpp>

namespace {
[[noreturn]] void fail(const char* what, double value) {
  std::fprintf(stderr, "fuzz_model: %s (value %.17g)\n", what, value);
  std::abort();
}

template <class F>
bool throws_invalid_state(F&& f) {
  try {
    f();
    return false;
  } catch (const gapstiff::invalid_state&) {
    return true;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t count = 13;
  double v[count] = {140e3, 3.9, 0.37, 2.8, 0.74, 100e3, 0.3, 2650, 2650, 0.5, 100e3, 1.0, -1.0};
  std::memcpy(v, data, size < sizeof v ? size : sizeof v);
  using namespace gapstiff;
  const Parameters<double> p{v[0], v[1], v[2], v[3], v[4], v[5]};
  Mixture m{v[6], v[7], v[8]};
  if (v[12] >= 0.0 || std::isnan(v[12])) m.e_max_a = v[12];
  const State<double> s{v[9], v[10], v[11]};

  const Outcome<double> g = try_shear_modulus(p, m, s);
  const Outcome<double> lg = try_log_shear_modulus(p, m, s);
  const bool threw = throws_invalid_state([&] { (void)shear_modulus(p, m, s); });
  if (g.ok()) {
    if (!std::isfinite(g.value) || !(g.value > 0.0))
      fail("accepted G not finite and positive", g.value);
    if (threw) fail("shear_modulus threw where try_shear_modulus succeeded", g.value);
    if (shear_modulus(p, m, s) != g.value) fail("throwing and non-throwing G differ", g.value);
    // evaluate() may refuse, but only because a factor (G_m or xi) of the representable G is
    // itself not representable; then its status says so.
    try {
      const Evaluation ev = evaluate(p, m, s);
      if (!(ev.xi >= 1.0) || !std::isfinite(ev.xi) || !(ev.G_m > 0.0) || !std::isfinite(ev.G_m) ||
          !(ev.phi_a >= 0.0) || !(ev.phi_a < p.phi_tilde)) {
        fail("evaluation out of its ranges", ev.xi);
      }
    } catch (const invalid_state& refusal) {
      if (refusal.diagnostic().status != Status::overflow) {
        fail("evaluate refused a state that shear_modulus accepted", g.value);
      }
    }
  } else {
    if (!threw) fail("try_shear_modulus refused but shear_modulus did not throw", 0.0);
    if (g.diagnostic.message().find("gapstiff: ") != 0) fail("refusal without a message", 0.0);
  }
  if (lg.ok() && !std::isfinite(lg.value)) fail("accepted ln G not finite", lg.value);
  if (g.ok() && !lg.ok() && lg.diagnostic.status != Status::overflow) {
    fail("G accepted but ln G refused", g.value);
  }
  // The low-level functions: a finite result or invalid_state, never a NaN.
  auto finite_or_refused = [](auto f) {
    try {
      const double x = f();
      if (!std::isfinite(x)) fail("low-level function returned a non-finite value", x);
    } catch (const invalid_state&) {
    }
  };
  finite_or_refused([&] { return matrix_void_ratio(v[9], v[6], v[7], v[8]); });
  finite_or_refused([&] { return coarse_volume_fraction(v[9], v[6], v[7], v[8]); });
  finite_or_refused([&] { return coarse_volume_fraction_from_void_ratios(v[9], v[10]); });
  finite_or_refused([&] { return void_ratio_from_matrix(v[9], v[6]); });
  finite_or_refused([&] { return coarse_mass_fraction(v[6], v[9], v[7], v[8]); });
  finite_or_refused([&] { return void_ratio_after_volumetric_strain(v[9], v[11]); });
  finite_or_refused([&] { return structure_variable(v[6], v[3], v[4]); });
  finite_or_refused([&] { return matrix_shear_modulus(p, v[9], v[10], v[11]); });
  finite_or_refused([&] { return shear_modulus_gradient(p, m, s).dG_de; });
  return 0;
}
