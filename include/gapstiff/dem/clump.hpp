/// @file
/// Natural aggregates as rigid clumps of spheres (paper §3.1, Fig. 1: 123 spheres, the solid volume
/// of the 6 mm sphere, aspect ratio 0.828, sphericity 0.869). The shape is generated reproducibly
/// from a seed: a random smooth star-shaped body (an ellipsoid of aspect ratio ~0.83 with
/// low-order random surface harmonics) filled with n spheres whose centres are spread inside it and
/// whose radii are their distance to the surface; the clump is then scaled to the target volume.
/// Mass properties are integrated on a voxel grid (the union of overlapping spheres has no closed
/// form); the test compares them with an independent finer integration and with exact cases.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "gapstiff/dem/constants.hpp"
#include "gapstiff/dem/particles.hpp"

namespace gapstiff::dem {

/// Volume, centre of mass and inertia tensor (per unit density) of a union of spheres, by
/// midpoint voxel integration on an n^3 grid over the bounding box.
struct MassProperties {
  double volume = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre, per unit density
};

inline MassProperties union_mass_properties(const std::vector<double>& x,
                                            const std::vector<double>& y,
                                            const std::vector<double>& z,
                                            const std::vector<double>& r, int n) {
  if (x.empty()) throw std::invalid_argument("dem::union_mass_properties: no spheres");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Eigen::Vector3d c(x[k], y[k], z[k]);
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(r[k]));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(r[k]));
  }
  const Eigen::Vector3d h = (hi - lo) / n;
  const double dv = h.prod();
  double V = 0;
  Eigen::Vector3d S1 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d S2 = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double px = lo.x() + (i + 0.5) * h.x();
    for (int j = 0; j < n; ++j) {
      const double py = lo.y() + (j + 0.5) * h.y();
      // spheres cut by this (x, y) column: z intervals, merged
      std::vector<std::pair<double, double>> iv;
      for (std::size_t k = 0; k < r.size(); ++k) {
        const double dx = px - x[k], dy = py - y[k];
        const double q = r[k] * r[k] - dx * dx - dy * dy;
        if (q > 0) {
          const double s = std::sqrt(q);
          iv.emplace_back(z[k] - s, z[k] + s);
        }
      }
      if (iv.empty()) continue;
      for (int l = 0; l < n; ++l) {
        const double pz = lo.z() + (l + 0.5) * h.z();
        bool in = false;
        for (const auto& v : iv)
          if (pz >= v.first && pz <= v.second) {
            in = true;
            break;
          }
        if (!in) continue;
        V += dv;
        const Eigen::Vector3d p(px, py, pz);
        S1 += dv * p;
        S2 += dv * p * p.transpose();
      }
    }
  }
  MassProperties m;
  m.volume = V;
  m.centre = S1 / V;
  const Eigen::Matrix3d C = S2 - V * m.centre * m.centre.transpose();  // second moment about centre
  m.inertia = Eigen::Matrix3d::Identity() * C.trace() - C;
  return m;
}

/// Shape descriptors reported with a generated clump.
struct ClumpDescriptors {
  double aspect_ratio = 0.0;  ///< smallest / largest principal extent (extent = max - min)
  double sphericity = 0.0;    ///< Wadell: area of the equal-volume sphere / exposed surface area
};

/// Exposed surface area of a union of spheres (Fibonacci points on each sphere, the fraction
/// outside every other sphere), for the sphericity.
inline double union_surface_area(const ClumpShape& s, int points = 2000) {
  const double golden = pi * (3.0 - std::sqrt(5.0));
  double A = 0;
  for (std::size_t k = 0; k < s.r.size(); ++k) {
    int out = 0;
    for (int p = 0; p < points; ++p) {
      const double zz = 1.0 - 2.0 * (p + 0.5) / points, rr = std::sqrt(1 - zz * zz),
                   ph = golden * p;
      const double qx = s.x[k] + s.r[k] * rr * std::cos(ph),
                   qy = s.y[k] + s.r[k] * rr * std::sin(ph), qz = s.z[k] + s.r[k] * zz;
      bool covered = false;
      for (std::size_t m = 0; m < s.r.size() && !covered; ++m) {
        if (m == k) continue;
        const double dx = qx - s.x[m], dy = qy - s.y[m], dz = qz - s.z[m];
        covered = dx * dx + dy * dy + dz * dz < s.r[m] * s.r[m];
      }
      if (!covered) ++out;
    }
    A += 4.0 * pi * s.r[k] * s.r[k] * out / points;
  }
  return A;
}

inline ClumpDescriptors clump_descriptors(const ClumpShape& s) {
  ClumpDescriptors d;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  const std::vector<const std::vector<double>*> c = {&s.x, &s.y, &s.z};
  for (std::size_t k = 0; k < s.r.size(); ++k)
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], (*c[a])[k] - s.r[k]);
      hi[a] = std::max(hi[a], (*c[a])[k] + s.r[k]);
    }
  double emin = 1e300, emax = 0;
  for (int a = 0; a < 3; ++a) {
    emin = std::min(emin, hi[a] - lo[a]);
    emax = std::max(emax, hi[a] - lo[a]);
  }
  d.aspect_ratio = emin / emax;
  const double req = std::cbrt(3.0 * s.volume / (4.0 * pi));
  d.sphericity = 4.0 * pi * req * req / union_surface_area(s);
  return d;
}

/// Moves a set of spheres to its principal frame (centre at origin, inertia diagonal) and fills
/// the shape's mass properties from a voxel integration at resolution n.
inline ClumpShape make_clump_shape(std::vector<double> x, std::vector<double> y,
                                   std::vector<double> z, std::vector<double> r, int n = 96) {
  const MassProperties m = union_mass_properties(x, y, z, r, n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.inertia);
  const Eigen::Matrix3d& Q = es.eigenvectors();  // columns: principal axes
  ClumpShape s;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const Eigen::Vector3d p = Q.transpose() * (Eigen::Vector3d(x[k], y[k], z[k]) - m.centre);
    s.x.push_back(p.x());
    s.y.push_back(p.y());
    s.z.push_back(p.z());
    s.r.push_back(r[k]);
  }
  s.volume = m.volume;
  for (int a = 0; a < 3; ++a) s.inertia_per_density[a] = es.eigenvalues()[a];
  return s;
}

namespace detail {
inline ClumpShape natural_aggregate_attempt(std::uint64_t seed, double d, int n_spheres,
                                            double aspect) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  // star-shaped surface rho(u) = ellipsoid(u) * (1 + sum of small random harmonics)
  const double a = 1.0, b = std::sqrt(aspect), c = aspect;  // semi-axes (unit scale)
  double h[9];
  for (double& v : h) v = 0.06 * N(rng);
  auto radius_along = [&](double ux, double uy, double uz) {
    const double e = 1.0 / std::sqrt(ux * ux / (a * a) + uy * uy / (b * b) + uz * uz / (c * c));
    const double pert = h[0] * ux * uy + h[1] * uy * uz + h[2] * ux * uz +
                        h[3] * (ux * ux - uy * uy) + h[4] * (3 * uz * uz - 1) +
                        h[5] * ux * ux * ux + h[6] * uy * uy * uy + h[7] * uz * uz * uz +
                        h[8] * ux * uy * uz;
    return e * (1.0 + pert);
  };
  auto inside_distance = [&](double px, double py, double pz) {
    // approximate distance to the surface along the ray from the centre
    const double rr = std::sqrt(px * px + py * py + pz * pz);
    if (rr < 1e-12) return radius_along(1, 0, 0) * c / a;
    const double R = radius_along(px / rr, py / rr, pz / rr);
    return (R - rr) * c / a;  // scaled: conservative towards the thin axis
  };
  std::vector<double> x, y, z, r;
  int tries = 0;
  while (static_cast<int>(r.size()) < n_spheres && tries < 1000000) {
    ++tries;
    const double px = U(rng), py = U(rng) * b, pz = U(rng) * c;
    const double dist = inside_distance(px, py, pz);
    if (dist < 0.12) continue;  // sphere radius floor (relative to the long semi-axis)
    // spread: reject centres too close to an existing one
    bool close = false;
    for (std::size_t k = 0; k < r.size() && !close; ++k) {
      const double dx = px - x[k], dy = py - y[k], dz = pz - z[k];
      close = dx * dx + dy * dy + dz * dz < 0.12 * 0.12;
    }
    if (close) continue;
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    r.push_back(std::min(dist, 0.45));
  }
  if (static_cast<int>(r.size()) < n_spheres)
    throw std::runtime_error("dem::natural_aggregate: could not place the spheres");
  ClumpShape s = make_clump_shape(x, y, z, r, 64);
  const double target = pi * d * d * d / 6.0;
  const double k = std::cbrt(target / s.volume);
  for (std::size_t i = 0; i < s.r.size(); ++i) {
    s.x[i] *= k;
    s.y[i] *= k;
    s.z[i] *= k;
    s.r[i] *= k;
  }
  s = make_clump_shape(s.x, s.y, s.z, s.r, 96);
  return s;
}
}  // namespace detail

/// The natural aggregate: n_spheres spheres, union volume equal to a sphere of diameter d, aspect
/// ratio within 0.03 of `aspect` (the random surface harmonics spread it, so candidates drawn from
/// the seed's sub-stream are tried in turn: deterministic for a seed).
inline ClumpShape natural_aggregate(std::uint64_t seed, double d = 6.0e-3, int n_spheres = 123,
                                    double aspect = 0.83) {
  for (std::uint64_t k = 0; k < 64; ++k) {
    ClumpShape s = detail::natural_aggregate_attempt(seed * 1000003ULL + k, d, n_spheres, aspect);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < s.r.size(); ++i) {
      const double c[3] = {s.x[i], s.y[i], s.z[i]};
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a] - s.r[i]);
        hi[a] = std::max(hi[a], c[a] + s.r[i]);
      }
    }
    const double e0 = hi[0] - lo[0], e1 = hi[1] - lo[1], e2 = hi[2] - lo[2];
    const double ar = std::min({e0, e1, e2}) / std::max({e0, e1, e2});
    if (std::abs(ar - aspect) < 0.03) return s;
  }
  throw std::runtime_error("dem::natural_aggregate: no candidate with the requested aspect ratio");
}

}  // namespace gapstiff::dem
