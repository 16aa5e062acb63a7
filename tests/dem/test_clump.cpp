// Clump mass properties against exact cases and an independent, finer voxel integration.
#include <catch2/catch.hpp>
#include <cmath>

#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/rotation.hpp"
#include "gapstiff/dem/simulation.hpp"

using namespace gapstiff::dem;

namespace {
const double PI = 3.14159265358979323846;
// independent reference: brute-force voxel test of every sphere at each cell (n^3), offset grid
MassProperties brute_voxels(const ClumpShape& s, int n) {
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  const std::vector<double>* c[3] = {&s.x, &s.y, &s.z};
  for (std::size_t k = 0; k < s.r.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], (*c[a])[k] - s.r[k]);
      hi[a] = std::max(hi[a], (*c[a])[k] + s.r[k]);
    }
  const double h = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / n;
  MassProperties m;
  Eigen::Matrix3d S2 = Eigen::Matrix3d::Zero();
  Eigen::Vector3d S1 = Eigen::Vector3d::Zero();
  for (double x = lo[0] + 0.5 * h; x < hi[0]; x += h)
    for (double y = lo[1] + 0.5 * h; y < hi[1]; y += h)
      for (double z = lo[2] + 0.5 * h; z < hi[2]; z += h) {
        bool in = false;
        for (std::size_t k = 0; k < s.r.size() && !in; ++k) {
          const double dx = x - s.x[k], dy = y - s.y[k], dz = z - s.z[k];
          in = dx * dx + dy * dy + dz * dz < s.r[k] * s.r[k];
        }
        if (!in) continue;
        const Eigen::Vector3d p(x, y, z);
        m.volume += h * h * h;
        S1 += h * h * h * p;
        S2 += h * h * h * p * p.transpose();
      }
  m.centre = S1 / m.volume;
  const Eigen::Matrix3d C = S2 - m.volume * m.centre * m.centre.transpose();
  m.inertia = Eigen::Matrix3d::Identity() * C.trace() - C;
  return m;
}
/// One clump at the centre of a 0.1 m cell, no damping, dt = 1e-5 s: free rigid-body motion.
Simulation free_clump(const ClumpShape& shape, double rho) {
  Simulation sim;
  sim.cell.length = {0.1, 0.1, 0.1};
  enable_clumps(sim.bodies, sim.spheres);
  add_clump(sim.bodies, sim.spheres, Phase::coarse, shape, 0.05, 0.05, 0.05, rho);
  sim.local_damping = 0.0;
  sim.dt = 1e-5;
  return sim;
}
}  // namespace

TEST_CASE("Clump of one sphere and of two disjoint spheres: exact volume and centre and inertia") {
  const double r = 1e-3;
  auto one = make_clump_shape({0.3e-3}, {0}, {-0.2e-3}, {r}, 128);
  CHECK(one.volume == Approx(4.0 / 3.0 * PI * r * r * r).epsilon(2e-3));
  for (int a = 0; a < 3; ++a)
    CHECK(one.inertia_per_density[a] == Approx(0.4 * one.volume * r * r).epsilon(4e-3));
  CHECK(std::abs(one.x[0]) + std::abs(one.y[0]) + std::abs(one.z[0]) < 1e-3 * r);
  // two spheres of radii r and r/2, centres 3r apart: parallel-axis theorem
  auto two = make_clump_shape({0, 3 * r}, {0, 0}, {0, 0}, {r, 0.5 * r}, 160);
  const double V1 = 4.0 / 3.0 * PI * r * r * r, V2 = V1 / 8.0, V = V1 + V2;
  const double xc = V2 * 3 * r / V;
  const double Iaxis = 0.4 * V1 * r * r + 0.4 * V2 * 0.25 * r * r;
  const double Iperp = Iaxis + V1 * xc * xc + V2 * (3 * r - xc) * (3 * r - xc);
  CHECK(two.volume == Approx(V).epsilon(3e-3));
  std::vector<double> I(two.inertia_per_density, two.inertia_per_density + 3);
  std::sort(I.begin(), I.end());
  CHECK(I[0] == Approx(Iaxis).epsilon(5e-3));
  CHECK(I[1] == Approx(Iperp).epsilon(5e-3));
  CHECK(I[2] == Approx(Iperp).epsilon(5e-3));
}

TEST_CASE(
    "Natural aggregate of 123 spheres with the 6 mm sphere volume and aspect about 0.83 matches "
    "fine voxels") {
  const ClumpShape s = natural_aggregate(2024);
  REQUIRE(s.r.size() == 123);
  const double V6 = PI * 6e-3 * 6e-3 * 6e-3 / 6.0;
  CHECK(s.volume == Approx(V6).epsilon(5e-3));
  const auto d = clump_descriptors(s);
  CHECK(d.aspect_ratio == Approx(0.83).margin(0.03));
  CHECK(d.sphericity > 0.8);
  CHECK(d.sphericity < 1.0);
  const MassProperties ref = brute_voxels(s, 150);  // independent integration, centre in the frame
  CHECK(ref.volume == Approx(s.volume).epsilon(3e-3));
  CHECK(ref.centre.norm() < 2e-3 * 6e-3);  // the shape is stored about its centre of mass
  for (int a = 0; a < 3; ++a) {
    CHECK(ref.inertia(a, a) == Approx(s.inertia_per_density[a]).epsilon(5e-3));  // principal frame
    for (int b = a + 1; b < 3; ++b) CHECK(std::abs(ref.inertia(a, b)) < 5e-3 * ref.inertia.trace());
  }
  // reproducible from the seed, different for another seed
  const ClumpShape s2 = natural_aggregate(2024), s3 = natural_aggregate(7);
  CHECK(s2.x == s.x);
  CHECK(s3.x != s.x);
}

TEST_CASE(
    "A clump under a constant torque about a principal axis spins up as T/I and turns its "
    "spheres by the integrated angle") {
  // Torque T about the clump's second principal axis (body y = world y at the start), no damping,
  // no contacts: w = (T / I_y) t exactly (w stays along a principal axis, so the gyroscopic term
  // w x I w vanishes), the leapfrog angle after N steps is alpha h^2 N (N + 1) / 2, and every
  // sphere's world offset is its body offset turned by that angle about y (closed form below).
  const double r = 1e-3, rho = 2650.0;
  const ClumpShape shape = make_clump_shape({0, 3 * r}, {0, 0}, {0, 0}, {r, 0.5 * r}, 128);
  Simulation sim = free_clump(shape, rho);
  const double Iy = rho * shape.inertia_per_density[1];
  CHECK(sim.bodies.inv_inertia_principal[1] == Approx(1.0 / Iy).epsilon(1e-14));
  const double T = 1e-9, alpha = T / Iy, h = sim.dt;
  const int N = static_cast<int>(std::sqrt(2.0 * 1.0 / alpha) / h);  // about one radian
  for (int n = 0; n < N; ++n) {
    sim.bodies.fx[0] = sim.bodies.fy[0] = sim.bodies.fz[0] = 0.0;
    sim.bodies.tx[0] = sim.bodies.tz[0] = 0.0;
    sim.bodies.ty[0] = T;
    sim.integrate();
  }
  const auto& B = sim.bodies;
  CHECK(B.wy[0] == Approx(alpha * N * h).epsilon(1e-12));
  CHECK(std::abs(B.wx[0]) + std::abs(B.wz[0]) < 1e-12 * B.wy[0]);
  const double theta = alpha * h * h * N * (N + 1.0) / 2.0;
  REQUIRE(theta > 0.5);
  const double qv = std::sqrt(B.qx[0] * B.qx[0] + B.qy[0] * B.qy[0] + B.qz[0] * B.qz[0]);
  CHECK(2.0 * std::atan2(qv, B.qw[0]) == Approx(theta).epsilon(1e-6));
  CHECK(std::abs(B.qx[0]) + std::abs(B.qz[0]) < 1e-12);
  // rotation about y by theta: (x, y, z) -> (x cos + z sin, y, -x sin + z cos)
  const double c = std::cos(theta), s = std::sin(theta);
  const auto& S = sim.spheres;
  for (std::size_t k = 0; k < S.size(); ++k) {
    CHECK(S.ox[k] == Approx(S.lx[k] * c + S.lz[k] * s).margin(1e-6 * r));
    CHECK(S.oy[k] == Approx(S.ly[k]).margin(1e-6 * r));
    CHECK(S.oz[k] == Approx(-S.lx[k] * s + S.lz[k] * c).margin(1e-6 * r));
  }
  // the centre of mass does not move
  CHECK(B.x[0] == 0.05);
  CHECK(B.z[0] == 0.05);
}

TEST_CASE(
    "A torque-free asymmetric clump keeps its angular momentum and kinetic energy (Euler's "
    "equations with the gyroscopic term)") {
  // Three unequal spheres: three distinct principal moments. Spun about an axis 10 % off the
  // major one, with no torque and no damping the world angular momentum L = R I R^T w and the
  // energy w . I w / 2 are invariants while w itself precesses (a world-frame update without the
  // gyroscopic term keeps w fixed instead, and L then turns with the body).
  const double r = 1e-3, rho = 2650.0;
  const ClumpShape shape =
      make_clump_shape({0, 3 * r, 0}, {0, 0, 2 * r}, {0, 0, 0}, {r, 0.5 * r, 0.7 * r}, 128);
  Simulation sim = free_clump(shape, rho);
  const double I[3] = {rho * shape.inertia_per_density[0], rho * shape.inertia_per_density[1],
                       rho * shape.inertia_per_density[2]};
  REQUIRE(I[1] > 1.05 * I[0]);
  REQUIRE(I[2] > 1.05 * I[1]);
  const double w0 = 100.0;  // rad/s: 1e-3 rad per step
  auto& B = sim.bodies;
  B.wx[0] = 0.1 * w0;
  B.wy[0] = 0.1 * w0;
  B.wz[0] = w0;
  auto invariants = [&](double L[3]) {
    const double w = B.qw[0], x = B.qx[0], y = B.qy[0], z = B.qz[0];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    const double ww[3] = {B.wx[0], B.wy[0], B.wz[0]};
    double wb[3], E = 0;
    for (int k = 0; k < 3; ++k) {
      wb[k] = R[k] * ww[0] + R[3 + k] * ww[1] + R[6 + k] * ww[2];
      E += 0.5 * I[k] * wb[k] * wb[k];
    }
    for (int a = 0; a < 3; ++a)
      L[a] = R[3 * a] * I[0] * wb[0] + R[3 * a + 1] * I[1] * wb[1] + R[3 * a + 2] * I[2] * wb[2];
    return E;
  };
  double L0[3], L[3];
  const double E0 = invariants(L0);
  const double Lnorm = std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
  double worst_L = 0, worst_E = 0, w_turn = 0;
  for (int n = 0; n < 20000; ++n) {  // 200 ms: about 3 turns
    B.fx[0] = B.fy[0] = B.fz[0] = B.tx[0] = B.ty[0] = B.tz[0] = 0.0;
    sim.integrate();
    const double E = invariants(L);
    worst_E = std::max(worst_E, std::abs(E / E0 - 1.0));
    const double dL = std::sqrt((L[0] - L0[0]) * (L[0] - L0[0]) + (L[1] - L0[1]) * (L[1] - L0[1]) +
                                (L[2] - L0[2]) * (L[2] - L0[2]));
    worst_L = std::max(worst_L, dL / Lnorm);
    w_turn = std::max(w_turn, std::abs(B.wx[0] - 0.1 * w0) / w0);
  }
  INFO("max |L - L0| / |L0| = " << worst_L << ", max |E / E0 - 1| = " << worst_E
                                << ", max change of w_x / |w| = " << w_turn);
  CHECK(worst_L < 2e-3);
  CHECK(worst_E < 2e-3);
  CHECK(w_turn > 0.02);  // w precesses (it is not an invariant)
}

TEST_CASE("Rotation of a clump: the matrix of a quaternion, its inverse and the orientation step") {
  // a quarter turn about z: q = (cos 45, 0, 0, sin 45) maps x to y and y to -x
  const double c = std::sqrt(0.5);
  const Tensor3 R = rotation_matrix({c, 0.0, 0.0, c});
  const auto y = to_world(R, 1.0, 0.0, 0.0);
  CHECK(y[0] == Approx(0.0).margin(1e-15));
  CHECK(y[1] == Approx(1.0).epsilon(1e-15));
  const auto mx = to_world(R, 0.0, 1.0, 0.0);
  CHECK(mx[0] == Approx(-1.0).epsilon(1e-15));
  // R^T undoes R
  const auto back = to_body(R, 0.3, -0.7, 0.2);
  const auto again = to_world(R, back[0], back[1], back[2]);
  CHECK(again[0] == Approx(0.3).epsilon(1e-15));
  CHECK(again[1] == Approx(-0.7).epsilon(1e-15));
  CHECK(again[2] == Approx(0.2).epsilon(1e-15));
  // spinning at w about z for a time T by small steps turns the body by w T about z
  Quaternion q{1.0, 0.0, 0.0, 0.0};
  const double w = 2.0, T = 0.5, h = 1e-5;
  for (int k = 0; k < 50000; ++k) q = advance_orientation(q, 0.0, 0.0, w, h);
  CHECK(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] == Approx(1.0).epsilon(1e-14));
  CHECK(2.0 * std::atan2(q[3], q[0]) == Approx(w * T).epsilon(1e-4));
}
