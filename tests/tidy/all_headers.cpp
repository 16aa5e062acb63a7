// One translation unit that includes every public header and instantiates the templates for
// the scalar types the library supports, so that clang-tidy (see .clang-tidy) and -Wconversion
// see all of the header code. Built as part of the test suite.
#include <Eigen/Core>
#include <cmath>
#include <gapstiff/cancel.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/abaqus_card.hpp>
#include <gapstiff/io/atomic_file.hpp>
#include <gapstiff/io/columns.hpp>
#include <gapstiff/io/csv.hpp>
#include <gapstiff/io/file_lock.hpp>
#include <gapstiff/io/format.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/header.hpp>
#include <gapstiff/io/named_preset.hpp>
#include <gapstiff/io/option_number.hpp>
#include <gapstiff/io/output_set.hpp>
#include <gapstiff/io/process.hpp>
#include <gapstiff/io/read_file.hpp>
#include <gapstiff/io/same_file.hpp>
#include <gapstiff/io/signal_cleanup.hpp>
#include <gapstiff/io/state_table.hpp>
#include <gapstiff/umat_props.hpp>

namespace {
template <class T, class S>
T instantiate(const gapstiff::Parameters<S>& p, const gapstiff::State<T>& s) {
  const gapstiff::Mixture m{0.2};
  T g = gapstiff::shear_modulus(p, m, s) + gapstiff::log_shear_modulus(p, m, s);
  g = g + gapstiff::shear_modulus_gradient(p, m, s).dG_de;
  g = g + gapstiff::try_shear_modulus(p, m, s).value;
  g = g + gapstiff::matrix_shear_modulus(p, s.e, s.sigma3, s.mu_sigma);
  g = g + gapstiff::structure_variable(T(s.e * 0.1), p.eta, p.phi_tilde);
  g = g + gapstiff::coarse_volume_fraction(s.e, 0.2, 2650.0, 2650.0);
  g = g + gapstiff::void_ratio_after_volumetric_strain(s.e, T(s.e * 0.0));
  g = g + gapstiff::matrix_shear_modulus(gapstiff::VoidRatioFunction::hardin_1978, p, s.e, s.sigma3,
                                         s.mu_sigma);
  g = g + gapstiff::equivalent_void_ratio(s.e, 0.2, 0.5);
  return g;
}
}  // namespace

int main() try {
  const auto& p = gapstiff::presets::dem_spherical.parameters;
  double sum = instantiate(p, gapstiff::State<double>{0.5, 1e5});
  sum += static_cast<double>(instantiate(p.cast<float>(), gapstiff::State<float>{0.5F, 1e5F}));
  sum += static_cast<double>(
      instantiate(p.cast<long double>(), gapstiff::State<long double>{0.5L, 1e5L}));
  const Eigen::ArrayXd e = Eigen::ArrayXd::Constant(4, 0.5);
  const Eigen::ArrayXd s3 = Eigen::ArrayXd::Constant(4, 1e5);
  sum += instantiate(p, gapstiff::State<Eigen::ArrayXd>{e, s3}).sum();
  // states read in place, G written in place (double and float)
  Eigen::ArrayXd g(4);
  const gapstiff::StateView<double> view{gapstiff::ConstArrayView<double>(e.data(), 4),
                                         gapstiff::ConstArrayView<double>(s3.data(), 4),
                                         gapstiff::ConstArrayView<double>(e.data(), 4)};
  gapstiff::shear_modulus(p, gapstiff::Mixture{0.2}, view,
                          gapstiff::ArrayView<double>(g.data(), 4));
  sum += g.sum();
  const Eigen::ArrayXf ef = e.cast<float>();
  Eigen::ArrayXf gf(4);
  const gapstiff::StateView<float> view_f{gapstiff::ConstArrayView<float>(ef.data(), 4),
                                          gapstiff::ConstArrayView<float>(ef.data(), 4),
                                          gapstiff::ConstArrayView<float>(ef.data(), 4)};
  sum += static_cast<double>(gapstiff::try_shear_modulus(p.cast<float>(), gapstiff::Mixture{0.2},
                                                         view_f,
                                                         gapstiff::ArrayView<float>(gf.data(), 4))
                                 .ok());
  sum += gapstiff::mixture_law_ratio(gapstiff::MixtureLaw::self_consistent, 0.2, 0.25);
  sum += gapstiff::isotropic_tangent(1e8, 2e8)(3, 3);
  return std::isfinite(sum) ? 0 : 1;
} catch (...) {
  return 2;
}
