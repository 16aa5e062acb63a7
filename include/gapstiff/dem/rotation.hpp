/// @file
/// Rigid-body rotation of the clumps: a unit quaternion q = (w, x, y, z) maps the body (principal)
/// frame to the world frame through its rotation matrix R(q); vectors go to the world as R v and
/// back to the body as R^T v; the orientation advances with the world angular velocity omega by
/// one explicit step q <- q + h/2 (0, omega) q, renormalised.
#pragma once

#include <array>
#include <cmath>

#include "gapstiff/dem/tensor.hpp"

namespace gapstiff::dem {

/// A unit quaternion (w, x, y, z), body -> world.
using Quaternion = std::array<double, 4>;

/// R(q), row-major: R v takes a body-frame vector to the world frame.
[[nodiscard]] inline Tensor3 rotation_matrix(const Quaternion& q) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

/// R v (body frame -> world frame).
[[nodiscard]] inline std::array<double, 3> to_world(const Tensor3& R, double v0, double v1,
                                                    double v2) noexcept {
  return {R[0] * v0 + R[1] * v1 + R[2] * v2, R[3] * v0 + R[4] * v1 + R[5] * v2,
          R[6] * v0 + R[7] * v1 + R[8] * v2};
}

/// R^T v (world frame -> body frame).
[[nodiscard]] inline std::array<double, 3> to_body(const Tensor3& R, double v0, double v1,
                                                   double v2) noexcept {
  return {R[0] * v0 + R[3] * v1 + R[6] * v2, R[1] * v0 + R[4] * v1 + R[7] * v2,
          R[2] * v0 + R[5] * v1 + R[8] * v2};
}

/// One explicit step of dq/dt = 1/2 (0, omega) q with the world angular velocity omega, then
/// renormalised to a unit quaternion.
[[nodiscard]] inline Quaternion advance_orientation(const Quaternion& q, double ox, double oy,
                                                    double oz, double h) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double nw = w + 0.5 * h * (-ox * x - oy * y - oz * z);
  const double nx = x + 0.5 * h * (ox * w + oy * z - oz * y);
  const double ny = y + 0.5 * h * (oy * w + oz * x - ox * z);
  const double nz = z + 0.5 * h * (oz * w + ox * y - oy * x);
  const double s = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
  return {nw * s, nx * s, ny * s, nz * s};
}

}  // namespace gapstiff::dem
