/// @file
/// The paper's simplified Hertz-Mindlin contact (Eq. 6) for identical materials of particle shear
/// modulus M and Poisson ratio nu, with R* = r1 r2 / (r1 + r2) and overlap delta:
///   kn = 2 M sqrt(R* delta) / (1 - nu)        (tangent normal stiffness, dFn/ddelta)
///   Fn = 4 M sqrt(R*) delta^1.5 / (3 (1 - nu)) (Hertz; E* = M / (1 - nu))
///   kt = 4 M sqrt(R* delta) / (2 - nu)        (Mindlin, no micro-slip)
/// The tangential force is incremental (dFt = kt du_t), rotated with the contact frame and capped
/// by Coulomb's |Ft| <= mu Fn (the Eq. 6 model of PFC, "hertz" with a Coulomb slider).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace gapstiff::dem {

/// Material of all particles (the paper's §3.2 values by default).
struct Material {
  double shear_modulus = 10.0e9;  ///< M, Pa
  double poisson = 0.15;          ///< nu
  double density = 2650.0;        ///< kg/m^3 (quartz); scaled by density_scale in the protocol
  double friction = 0.30;         ///< Coulomb mu between particles

  void validate() const {
    if (!(shear_modulus > 0.0))
      throw std::invalid_argument("dem::Material: shear modulus M must be > 0, got " +
                                  std::to_string(shear_modulus));
    if (!(poisson > -1.0 && poisson < 0.5))
      throw std::invalid_argument("dem::Material: Poisson ratio must be in (-1, 0.5), got " +
                                  std::to_string(poisson));
    if (!(density > 0.0))
      throw std::invalid_argument("dem::Material: density must be > 0, got " +
                                  std::to_string(density));
    if (!(friction >= 0.0))
      throw std::invalid_argument("dem::Material: friction must be >= 0, got " +
                                  std::to_string(friction));
  }
};

/// Eq. (6): closed-form Hertz-Mindlin quantities for one contact.
struct HertzMindlin {
  double M = 10.0e9;
  double nu = 0.15;

  explicit HertzMindlin(const Material& m) : M(m.shear_modulus), nu(m.poisson) {}
  HertzMindlin(double shear_modulus, double poisson) : M(shear_modulus), nu(poisson) {}

  [[nodiscard]] static double effective_radius(double r1, double r2) noexcept {
    return r1 * r2 / (r1 + r2);
  }
  /// Contact modulus E* of two identical spheres, E/(2(1-nu^2)) = M/(1-nu).
  [[nodiscard]] double contact_modulus() const noexcept { return M / (1.0 - nu); }
  [[nodiscard]] double normal_force(double Rstar, double delta) const noexcept {
    return 4.0 * M * std::sqrt(Rstar) * delta * std::sqrt(delta) / (3.0 * (1.0 - nu));
  }
  [[nodiscard]] double normal_stiffness(double Rstar, double delta) const noexcept {
    return 2.0 * M * std::sqrt(Rstar * delta) / (1.0 - nu);
  }
  [[nodiscard]] double tangential_stiffness(double Rstar, double delta) const noexcept {
    return 4.0 * M * std::sqrt(Rstar * delta) / (2.0 - nu);
  }
  /// Elastic energy stored by the normal spring, the integral of Fn: 8 M sqrt(R*) d^2.5/(15(1-nu)).
  [[nodiscard]] double normal_energy(double Rstar, double delta) const noexcept {
    return 8.0 * M * std::sqrt(Rstar) * delta * delta * std::sqrt(delta) / (15.0 * (1.0 - nu));
  }
  /// Overlap that carries a normal force Fn (inverse of normal_force).
  [[nodiscard]] double overlap_for_force(double Rstar, double Fn) const noexcept {
    return std::cbrt(std::pow(3.0 * (1.0 - nu) * Fn / (4.0 * M * std::sqrt(Rstar)), 2.0));
  }
  /// Hertz theory: duration of a head-on elastic impact at relative speed v of bodies of reduced
  /// mass m*: t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5).
  [[nodiscard]] double impact_duration(double mstar, double Rstar, double v) const noexcept {
    const double E = contact_modulus();
    return 2.87 * std::pow(mstar * mstar / (Rstar * E * E * v), 0.2);
  }
};

}  // namespace gapstiff::dem
