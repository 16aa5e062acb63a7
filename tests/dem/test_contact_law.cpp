// The per-contact form of Eq. (6) (ContactLaw::update_contact, contact_action, contact_arm,
// contact_branch) against the closed forms of Hertz and Mindlin written here from E and G of the
// particles, and the Coulomb cap, on one sphere pair at a time (no simulation).
#include <array>
#include <catch2/catch.hpp>
#include <cmath>

#include "gapstiff/dem/contact_law.hpp"

using namespace gapstiff::dem;

namespace {

constexpr double M = 10e9, nu = 0.15, mu = 0.3;
constexpr double ra = 0.75e-3, rb = 3e-3, delta = 2e-6;

/// Hertz-Mindlin for two identical materials, from Young's modulus E = 2 M (1 + nu) and the
/// shear modulus G = M: E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)),
/// Fn = 4/3 E* sqrt(R*) d^1.5, kn = dFn/dd = 2 E* sqrt(R* d), kt = 8 G* sqrt(R* d).
struct ClosedForm {
  double Rs, Fn, kn, kt;
  explicit ClosedForm(double d) {
    const double E = 2.0 * M * (1.0 + nu), Estar = E / (2.0 * (1.0 - nu * nu));
    const double Gstar = M / (2.0 * (2.0 - nu));
    Rs = ra * rb / (ra + rb);
    Fn = 4.0 / 3.0 * Estar * std::sqrt(Rs) * std::pow(d, 1.5);
    kn = 2.0 * Estar * std::sqrt(Rs * d);
    kt = 8.0 * Gstar * std::sqrt(Rs * d);
  }
};

Material material() {
  Material m;
  m.shear_modulus = M;
  m.poisson = nu;
  m.friction = mu;
  return m;
}

/// A unit normal off every axis.
const Vector3 n_hat{1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0};
/// A unit vector perpendicular to n_hat.
const Vector3 t_hat{2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0};

/// Two spheres at rest with their centres dist apart along n_hat.
PairKinematics pair_at(double dist) {
  PairKinematics k;
  for (std::size_t q = 0; q < 3; ++q) k.branch[q] = dist * n_hat[q];
  k.radius_a = ra;
  k.radius_b = rb;
  return k;
}

double norm(const Vector3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
double norm(const double* v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
double dot(const double* a, const Vector3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

TEST_CASE("update_contact: overlap, normal, Hertz force and the stiffnesses of Eq. (6)") {
  const ContactLaw law(material());
  const ClosedForm cf(delta);
  Contact c;
  const PairForce f = law.update_contact(pair_at(ra + rb - delta), 1e-8, c);
  REQUIRE(f.touching);
  CHECK(c.delta == Approx(delta).epsilon(1e-9));
  CHECK(f.delta == c.delta);
  for (std::size_t q = 0; q < 3; ++q) CHECK(c.n[q] == Approx(n_hat[q]).epsilon(1e-15));
  CHECK(c.fn == Approx(cf.Fn).epsilon(1e-9));
  CHECK(f.stiffness.kn == Approx(cf.kn).epsilon(1e-9));
  CHECK(f.stiffness.kt == Approx(cf.kt).epsilon(1e-9));
  // at rest: no tangential force, and the force on a pushes it away from b
  CHECK(c.sliding == 0);
  CHECK(norm(c.ft) == 0.0);
  for (std::size_t q = 0; q < 3; ++q) CHECK(f.on_a[q] == Approx(-cf.Fn * n_hat[q]).epsilon(1e-9));
  // the closed forms of HertzMindlin agree with the per-contact form at the overlap it found
  const HertzMindlin hm(material());
  CHECK(hm.normal_force(cf.Rs, c.delta) == Approx(c.fn).epsilon(1e-14));
  CHECK(hm.normal_stiffness(cf.Rs, c.delta) == Approx(f.stiffness.kn).epsilon(1e-14));
  CHECK(hm.tangential_stiffness(cf.Rs, c.delta) == Approx(f.stiffness.kt).epsilon(1e-14));
  const ContactStiffness k = law.stiffness(cf.Rs, c.delta);
  CHECK(k.kn == f.stiffness.kn);
  CHECK(k.kt == f.stiffness.kt);
  const ContactStiffness closed = hm.stiffness(cf.Rs, c.delta);
  CHECK(closed.kn == Approx(k.kn).epsilon(1e-14));
  CHECK(closed.kt == Approx(k.kt).epsilon(1e-14));
}

TEST_CASE("update_contact: a pair apart has a negative overlap and loses its history") {
  const ContactLaw law(material());
  Contact c;
  c.ft[0] = 1.0;
  c.sliding = 1;
  const PairForce f = law.update_contact(pair_at(ra + rb + 1e-5), 1e-8, c);
  CHECK_FALSE(f.touching);
  CHECK(c.delta == Approx(-1e-5).epsilon(1e-9));
  CHECK(c.fn == 0.0);
  CHECK(c.sliding == 0);
  CHECK(norm(c.ft) == 0.0);
}

TEST_CASE("update_contact: the tangential spring is kt times the tangential displacement") {
  const ContactLaw law(material());
  const ClosedForm cf(delta);
  const double h = 1e-8, v = 1e-3;  // kt v h ~ 1e-5 N, far below mu Fn ~ 0.3 N
  SECTION("b slides past a") {
    PairKinematics k = pair_at(ra + rb - delta);
    // a normal component too: only the tangential part loads the spring
    for (std::size_t q = 0; q < 3; ++q) k.velocity_b[q] = v * t_hat[q] + 0.5 * v * n_hat[q];
    Contact c;
    const PairForce f = law.update_contact(k, h, c);
    for (std::size_t q = 0; q < 3; ++q) {
      CHECK(c.ft[q] == Approx(cf.kt * v * h * t_hat[q]).epsilon(1e-9).margin(1e-20));
      CHECK(f.on_a[q] == Approx(-cf.Fn * n_hat[q] + c.ft[q]).epsilon(1e-12));
    }
    CHECK(c.sliding == 0);
    // a second step adds as much again
    law.update_contact(k, h, c);
    CHECK(norm(c.ft) == Approx(2.0 * cf.kt * v * h).epsilon(1e-9));
  }
  SECTION("a spins: its contact point moves with w x (r_a - delta / 2) n") {
    PairKinematics k = pair_at(ra + rb - delta);
    const double w = 2.0;
    k.spin_a = {w * t_hat[0], w * t_hat[1], w * t_hat[2]};
    Contact c;
    law.update_contact(k, h, c);
    // w x n with w along t_hat: t_hat x n_hat
    const Vector3 txn{t_hat[1] * n_hat[2] - t_hat[2] * n_hat[1],
                      t_hat[2] * n_hat[0] - t_hat[0] * n_hat[2],
                      t_hat[0] * n_hat[1] - t_hat[1] * n_hat[0]};
    const double la = ra - 0.5 * delta;
    for (std::size_t q = 0; q < 3; ++q)
      CHECK(c.ft[q] == Approx(-cf.kt * w * la * txn[q] * h).epsilon(1e-9).margin(1e-20));
  }
  SECTION("the affine field of the cell: strain_rate (.) D is a relative velocity") {
    PairKinematics k = pair_at(ra + rb - delta);
    k.strain_rate = {1.0, -2.0, 0.5};
    Contact c;
    law.update_contact(k, h, c);
    Vector3 vr{}, vt{};
    for (std::size_t q = 0; q < 3; ++q) vr[q] = k.strain_rate[q] * k.branch[q];
    const double vn = vr[0] * n_hat[0] + vr[1] * n_hat[1] + vr[2] * n_hat[2];
    for (std::size_t q = 0; q < 3; ++q) vt[q] = vr[q] - vn * n_hat[q];
    for (std::size_t q = 0; q < 3; ++q)
      CHECK(c.ft[q] == Approx(cf.kt * vt[q] * h).epsilon(1e-9).margin(1e-20));
  }
}

TEST_CASE("update_contact: the Coulomb cap holds |Ft| at mu Fn along the slip and flags sliding") {
  const ContactLaw law(material());
  const ClosedForm cf(delta);
  PairKinematics k = pair_at(ra + rb - delta);
  const double h = 1e-8, v = 1000.0;  // kt v h ~ 7 N, far above mu Fn ~ 0.3 N
  for (std::size_t q = 0; q < 3; ++q) k.velocity_b[q] = v * t_hat[q];
  Contact c;
  const PairForce f = law.update_contact(k, h, c);
  CHECK(c.sliding == 1);
  CHECK(norm(c.ft) == Approx(mu * cf.Fn).epsilon(1e-9));
  for (std::size_t q = 0; q < 3; ++q)
    CHECK(c.ft[q] == Approx(mu * cf.Fn * t_hat[q]).epsilon(1e-9).margin(1e-20));
  CHECK(norm(f.on_a) == Approx(cf.Fn * std::sqrt(1.0 + mu * mu)).epsilon(1e-9));
  // just below the cap it sticks
  for (std::size_t q = 0; q < 3; ++q) k.velocity_b[q] = 0.99 * mu * cf.Fn / (cf.kt * h) * t_hat[q];
  Contact d;
  law.update_contact(k, h, d);
  CHECK(d.sliding == 0);
  CHECK(norm(d.ft) == Approx(0.99 * mu * cf.Fn).epsilon(1e-9));
}

TEST_CASE("update_contact: a turned contact keeps |Ft| and turns it into the new tangent plane") {
  const ContactLaw law(material());
  Contact c;
  for (std::size_t q = 0; q < 3; ++q) c.ft[q] = 1e-3 * t_hat[q];
  // the pair turned by 0.2 rad about the axis n_hat x t_hat
  const double th = 0.2;
  PairKinematics k = pair_at(ra + rb - delta);
  for (std::size_t q = 0; q < 3; ++q)
    k.branch[q] = (ra + rb - delta) * (std::cos(th) * n_hat[q] + std::sin(th) * t_hat[q]);
  law.update_contact(k, 1e-8, c);
  CHECK(norm(c.ft) == Approx(1e-3).epsilon(1e-12));
  CHECK(std::abs(c.ft[0] * c.n[0] + c.ft[1] * c.n[1] + c.ft[2] * c.n[2]) < 1e-15);
}

TEST_CASE("update_contact with clump offsets: the spheres' centres set the normal and overlap") {
  const ContactLaw law(material());
  const ClosedForm cf(delta);
  // bodies 1 cm apart along x; the spheres sit off their centres so that they touch along n_hat
  const double oa[3] = {2e-3, -1e-3, 0.5e-3};
  PairKinematics k;
  k.branch = {1e-2, 0.0, 0.0};
  double ob[3];
  for (std::size_t q = 0; q < 3; ++q)
    ob[q] = oa[q] + (ra + rb - delta) * n_hat[q] - k.branch[q];  // d = D + ob - oa
  k.offset_a = oa;
  k.offset_b = ob;
  k.radius_a = ra;
  k.radius_b = rb;
  Contact c;
  const PairForce f = law.update_contact(k, 1e-8, c);
  REQUIRE(f.touching);
  CHECK(c.delta == Approx(delta).epsilon(1e-6));
  for (std::size_t q = 0; q < 3; ++q) CHECK(c.n[q] == Approx(n_hat[q]).epsilon(1e-9));
  CHECK(c.fn == Approx(cf.Fn).epsilon(1e-6));
}

TEST_CASE("contact_action and contact_arm: opposite forces at one contact point") {
  const ContactLaw law(material());
  PairKinematics k = pair_at(ra + rb - delta);
  for (std::size_t q = 0; q < 3; ++q) k.velocity_b[q] = 1e-3 * t_hat[q];
  Contact c;
  const PairForce f = law.update_contact(k, 1e-8, c);
  const ContactAction a = contact_action(c, false, ra, nullptr);
  const ContactAction b = contact_action(c, true, rb, nullptr);
  for (std::size_t q = 0; q < 3; ++q) {
    CHECK(a.force[q] == f.on_a[q]);
    CHECK(b.force[q] == -f.on_a[q]);
    CHECK(a.arm[q] == Approx((ra - 0.5 * delta) * n_hat[q]).epsilon(1e-12));
    CHECK(b.arm[q] == Approx(-(rb - 0.5 * delta) * n_hat[q]).epsilon(1e-12));
    // the same point seen from both centres: X_a + arm_a = X_b + arm_b
    CHECK(a.arm[q] - b.arm[q] == Approx(k.branch[q]).epsilon(1e-12));
  }
  // offsets add to the arm
  const double o[3] = {1e-3, 2e-3, 3e-3};
  const Vector3 arm = contact_arm(0.5, n_hat.data(), o);
  for (std::size_t q = 0; q < 3; ++q) CHECK(arm[q] == o[q] + 0.5 * n_hat[q]);
  // the branch takes the image of b that the pair's shift names
  Contact s;
  s.shift[0] = -1;
  s.shift[2] = 1;
  const Vector3 D =
      contact_branch(s, {0.001, 0.002, 0.003}, {0.009, 0.004, 0.0005}, {0.01, 0.01, 0.01});
  CHECK(D[0] == Approx(-0.002).epsilon(1e-12));
  CHECK(D[1] == Approx(0.002).epsilon(1e-12));
  CHECK(D[2] == Approx(0.0075).epsilon(1e-12));
  CHECK(dot(c.n, t_hat) == Approx(0.0).margin(1e-15));
}
