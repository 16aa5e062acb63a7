/// @file
/// The contact law of the DEM kernel, in one place: the paper's simplified Hertz-Mindlin contact
/// (Eq. 6) for identical materials of particle shear modulus M and Poisson ratio nu, with
/// R* = r1 r2 / (r1 + r2) and overlap delta:
///   kn = 2 M sqrt(R* delta) / (1 - nu)        (tangent normal stiffness, dFn/ddelta)
///   Fn = 4 M sqrt(R*) delta^1.5 / (3 (1 - nu)) = 2/3 kn delta (Hertz; E* = M / (1 - nu))
///   kt = 4 M sqrt(R* delta) / (2 - nu)        (Mindlin, no micro-slip)
/// The tangential force is incremental (dFt = kt du_t), rotated with the contact frame and capped
/// by Coulomb's |Ft| <= mu Fn (the Eq. 6 model of PFC, "hertz" with a Coulomb slider).
///
/// `HertzMindlin` gives the closed forms of one contact (time steps, energies, the static probe's
/// tangents, tests); `ContactLaw` is the same law in the form the step evaluates per contact, its
/// coefficients 2M / (1 - nu) and 4M / (2 - nu) taken once (the two forms round differently in the
/// last bit; a test holds them within 1e-14): `update_contact`
/// (the step's force update of one sphere pair: normal, overlap, forces, stiffnesses, sliding),
/// `contact_action` (the force and arm a touching contact gives one of its bodies: the gather and
/// the stress measurements) and `contact_branch` / `contact_arm` (the geometry the static probe's
/// contact element is built from). Nothing else in the kernel derives Eq. (6) or the cap again.
/// The per-contact functions are always inlined: they are the body of the step's loops.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "gapstiff/dem/neighbors.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// Material of all particles (the paper's §3.2 values by default).
struct Material {
  double shear_modulus = 10.0e9;  ///< M, Pa
  double poisson = 0.15;          ///< nu
  double density = 2650.0;        ///< kg/m^3 (quartz); scaled by density_scale in the protocol
  double friction = 0.30;         ///< Coulomb mu between particles

  /// Throws gapstiff::input_error naming the first property out of range, its value and the range.
  void validate() const {
    auto refuse = [](const std::string& reason) { throw input_error("dem::Material", reason); };
    if (!(shear_modulus > 0.0))
      refuse("shear modulus M must be > 0, got " + std::to_string(shear_modulus));
    if (!(poisson > -1.0 && poisson < 0.5))
      refuse("Poisson ratio must be in (-1, 0.5), got " + std::to_string(poisson));
    if (!(density > 0.0)) refuse("density must be > 0, got " + std::to_string(density));
    if (!(friction >= 0.0)) refuse("friction must be >= 0, got " + std::to_string(friction));
  }
};

/// The tangent stiffnesses of Eq. (6) at one overlap, N/m.
struct ContactStiffness {
  double kn = 0.0, kt = 0.0;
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
  /// kn and kt together (the static probe's tangents).
  [[nodiscard]] ContactStiffness stiffness(double Rstar, double delta) const noexcept {
    return {normal_stiffness(Rstar, delta), tangential_stiffness(Rstar, delta)};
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

using Vector3 = std::array<double, 3>;

/// Where the two spheres of a pair are and how their bodies move, for one force update.
struct PairKinematics {
  Vector3 branch{};                  ///< D = X_b (image) - X_a between the body centres, m
  const double* offset_a = nullptr;  ///< sphere a's centre - its body centre (clumps), or null
  const double* offset_b = nullptr;  ///< the same for sphere b
  double radius_a = 0.0, radius_b = 0.0;
  Vector3 velocity_a{}, spin_a{};  ///< body a: fluctuating velocity (m/s), angular velocity (1/s)
  Vector3 velocity_b{}, spin_b{};
  Vector3 strain_rate{};  ///< of the cell: the affine field adds strain_rate (.) D to b - a
};

/// What one force update gives the step (the contact's own state goes to the Contact).
struct PairForce {
  bool touching = false;
  Vector3 on_a{};  ///< the contact force on sphere a, N (on b: the opposite)
  ContactStiffness stiffness;
  double delta = 0.0;  ///< overlap, m
};

/// The force and the arm a touching contact gives one of its two bodies.
struct ContactAction {
  Vector3 force{};  ///< on the body, N
  Vector3 arm{};    ///< from the body centre to the contact point, m
};

/// The branch D = X_b + shift L - X_a between the two body centres of a pair (the image of b that
/// the pair's shift names), from the body centres xa, xb and the cell edges L.
[[nodiscard, gnu::always_inline]] inline Vector3 contact_branch(
    const Contact& c, const Vector3& xa, const Vector3& xb,
    const std::array<double, 3>& L) noexcept {
  return {xb[0] + c.shift[0] * L[0] - xa[0], xb[1] + c.shift[1] * L[1] - xa[1],
          xb[2] + c.shift[2] * L[2] - xa[2]};
}

/// The arm from a body centre to the contact point, offset + length n, where `length` is the
/// signed distance from the sphere centre along the normal n (a to b): +(r_a - delta/2) for
/// sphere a, -(r_b - delta/2) for sphere b; `offset` is the sphere's offset in its body (clumps)
/// or null (a sphere at its body centre).
[[nodiscard, gnu::always_inline]] inline Vector3 contact_arm(double length, const double* n,
                                                             const double* offset) noexcept {
  if (!offset) return {length * n[0], length * n[1], length * n[2]};
  return {offset[0] + length * n[0], offset[1] + length * n[1], offset[2] + length * n[2]};
}

/// Eq. (6) per contact, with the material's coefficients taken once: kn = (2M / (1 - nu))
/// sqrt(R* delta), kt = (4M / (2 - nu)) sqrt(R* delta), Fn = 2/3 kn delta, cap mu Fn.
class ContactLaw {
 public:
  explicit ContactLaw(const Material& m)
      : kn_per_root_(2.0 * m.shear_modulus / (1.0 - m.poisson)),
        kt_per_root_(4.0 * m.shear_modulus / (2.0 - m.poisson)),
        friction_(m.friction) {}

  /// kn and kt at the overlap delta of spheres of effective radius R*.
  [[nodiscard, gnu::always_inline]] ContactStiffness stiffness(double Rstar,
                                                               double delta) const noexcept {
    const double sq = std::sqrt(Rstar * delta);
    return {kn_per_root_ * sq, kt_per_root_ * sq};
  }
  /// Fn = 2/3 kn delta (the Hertz force of Eq. 6).
  [[nodiscard, gnu::always_inline]] static double normal_force(double kn, double delta) noexcept {
    return kn * delta * (2.0 / 3.0);
  }
  [[nodiscard]] double friction() const noexcept { return friction_; }
  /// The coefficients 2M / (1 - nu) and 4M / (2 - nu) of sqrt(R* delta) in kn and kt.
  [[nodiscard]] double normal_per_root() const noexcept { return kn_per_root_; }
  [[nodiscard]] double tangential_per_root() const noexcept { return kt_per_root_; }

  /// A pair's sphere centres: d between them (a to b), their summed radii rs and d2 = |d|^2. The
  /// pair is apart where d2 >= rs^2: update_contact's first test.
  struct Separation {
    Vector3 d;
    double rs, d2;
  };
  [[nodiscard, gnu::always_inline]] static Separation separation(const PairKinematics& k) noexcept {
    const Vector3& D = k.branch;
    Separation s{D, k.radius_a + k.radius_b, 0.0};
    if (k.offset_a) {
      for (std::size_t q = 0; q < 3; ++q) s.d[q] = D[q] + k.offset_b[q] - k.offset_a[q];
    }
    s.d2 = s.d[0] * s.d[0] + s.d[1] * s.d[1] + s.d[2] * s.d[2];
    return s;
  }

  /// What a pair apart keeps besides its overlap delta < 0: no force, no tangential history.
  [[gnu::always_inline]] static void clear_force(Contact& c) noexcept {
    c.fn = 0.0;
    c.sliding = 0;
    c.ft[0] = c.ft[1] = c.ft[2] = 0.0;
  }
  /// Whether clear_force would change c (a normal force, a tangential force or the sliding flag).
  /// Taken on the bits (x != 0.0 exactly where the bits without the sign are not all zero):
  /// the same answer as comparing each value with 0.0, without a branch.
  [[nodiscard, gnu::always_inline]] static bool holds_force(const Contact& c) noexcept {
    auto bits = [](double x) {
      std::uint64_t u;
      std::memcpy(&u, &x, sizeof u);
      return u;
    };
    const std::uint64_t any = bits(c.fn) | bits(c.ft[0]) | bits(c.ft[1]) | bits(c.ft[2]);
    return ((any << 1) != 0) | (c.sliding != 0);
  }

  /// The force update of one sphere pair over a step h: the normal and overlap from the
  /// positions, Fn and the stiffnesses (Eq. 6), the tangential force rotated into the new tangent
  /// plane (its magnitude kept), incremented by kt du_t from the relative velocity of the contact
  /// point (affine part included) and capped at mu Fn. Writes the contact state (delta, fn, n,
  /// ft, sliding) into c; a pair apart gets delta < 0 and no force or history.
  [[gnu::always_inline]] PairForce update_contact(const PairKinematics& k, double h,
                                                  Contact& c) const noexcept {
    PairForce out;
    const Vector3& D = k.branch;
    const Separation sep = separation(k);
    const Vector3& d = sep.d;
    const double rs = sep.rs, d2 = sep.d2;
    if (d2 >= rs * rs) {
      c.delta = rs - std::sqrt(d2);
      clear_force(c);
      return out;
    }
    const double dist = std::sqrt(d2);
    const double inv = 1.0 / dist;
    const double n[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
    const double delta = rs - dist;
    const double Rs = k.radius_a * k.radius_b / rs;
    const ContactStiffness st = stiffness(Rs, delta);
    const double fn = normal_force(st.kn, delta);
    const Vector3 arm_a = contact_arm(k.radius_a - 0.5 * delta, n, k.offset_a);
    const Vector3 arm_b = contact_arm(-(k.radius_b - 0.5 * delta), n, k.offset_b);
    const Vector3 pa = point_velocity(k.velocity_a, k.spin_a, arm_a);
    const Vector3 pb = point_velocity(k.velocity_b, k.spin_b, arm_b);
    Vector3 vr;
    for (std::size_t q = 0; q < 3; ++q) vr[q] = pb[q] - pa[q] + k.strain_rate[q] * D[q];
    const double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    Vector3 t{c.ft[0], c.ft[1], c.ft[2]};
    rotate_into_tangent_plane(t, n);
    for (std::size_t q = 0; q < 3; ++q) t[q] += st.kt * (vr[q] - vn * n[q]) * h;
    const bool sliding = coulomb_cap(t, friction_ * fn);
    c.delta = delta;
    c.fn = fn;
    c.sliding = static_cast<std::uint8_t>(sliding);
    for (std::size_t q = 0; q < 3; ++q) {
      c.n[q] = n[q];
      c.ft[q] = t[q];
    }
    out.touching = true;
    for (std::size_t q = 0; q < 3; ++q) out.on_a[q] = -fn * n[q] + t[q];
    out.stiffness = st;
    out.delta = delta;
    return out;
  }

 private:
  /// v + w x a: the velocity of the point at arm a of a body moving with v, w.
  [[gnu::always_inline]] static Vector3 point_velocity(const Vector3& v, const Vector3& w,
                                                       const Vector3& a) noexcept {
    return {v[0] + w[1] * a[2] - w[2] * a[1], v[1] + w[2] * a[0] - w[0] * a[2],
            v[2] + w[0] * a[1] - w[1] * a[0]};
  }
  /// Removes the normal part of t and restores its magnitude (the contact frame has turned).
  [[gnu::always_inline]] static void rotate_into_tangent_plane(Vector3& t,
                                                               const double* n) noexcept {
    const double t2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    if (!(t2 > 0.0)) return;
    const double tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
    for (std::size_t q = 0; q < 3; ++q) t[q] -= tn * n[q];
    const double u2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    if (u2 > 0.0) {
      const double s = std::sqrt(t2 / u2);
      for (double& x : t) x *= s;
    }
  }
  /// Coulomb: scales t back to |t| = cap when it exceeds it; true when it did (sliding).
  [[gnu::always_inline]] static bool coulomb_cap(Vector3& t, double cap) noexcept {
    const double f2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    if (!(f2 > cap * cap)) return false;
    const double s = f2 > 0.0 ? cap / std::sqrt(f2) : 0.0;
    for (double& x : t) x *= s;
    return true;
  }

  double kn_per_root_, kt_per_root_, friction_;
};

/// The force and arm of a touching contact on the body of sphere a (side_b false) or of sphere b
/// (side_b true): force +-(-Fn n + Ft), arm +-(r - delta/2) n (+ the sphere's offset in its body).
/// `radius` and `offset` are those of that side's sphere (offset null: at its body centre).
[[nodiscard, gnu::always_inline]] inline ContactAction contact_action(
    const Contact& c, bool side_b, double radius, const double* offset) noexcept {
  const double sg = side_b ? -1.0 : 1.0;
  ContactAction a;
  for (std::size_t q = 0; q < 3; ++q) a.force[q] = sg * (-c.fn * c.n[q] + c.ft[q]);
  a.arm = contact_arm(sg * (radius - 0.5 * c.delta), c.n, offset);
  return a;
}

}  // namespace gapstiff::dem
