/// @file
/// FIRE, the fast inertial relaxation engine (Bitzek et al. 2006; the semi-implicit Euler
/// variant of FIRE 2.0, Guénolé et al. 2020), as the relaxation of the equilibration stages in
/// place of local damping. Each step, from the power P = sum F.v + T.w of the undamped forces:
///  - P > 0 for more than `delay` steps: the step grows by dt_grow (to at most dt_max times the
///    stage's step) and the mixing alpha shrinks by alpha_shrink;
///  - P < 0: the motion is stopped (positions taken back half a step, velocities zeroed), the
///    step shrinks by dt_shrink (to at least dt_min times the stage's) and alpha restarts;
///  - P = 0 (no contact does work, a gas): nothing changes.
/// The velocities are then advanced undamped and mixed towards the accelerations,
/// v <- (1 - alpha) v + alpha |v| a / |a| (global norms; a = F / m, so light and heavy bodies
/// descend alike). The contact law and the servo are unchanged; the time step the kernel checks
/// against the critical one is the current FIRE step.
#pragma once

#include <algorithm>
#include <cstdint>

namespace gapstiff::dem {

struct FireSettings {
  std::uint32_t delay = 20;    ///< N_delay: steps of positive power before the step grows
  double dt_grow = 1.1;        ///< f_inc
  double dt_shrink = 0.5;      ///< f_dec
  double alpha_start = 0.25;   ///< alpha_0
  double alpha_shrink = 0.99;  ///< f_alpha
  double dt_max = 2.0;         ///< largest step / the stage's step
  double dt_min = 0.02;        ///< smallest step / the stage's step
};

/// The FIRE controller's state over one equilibration stage.
struct FireState {
  bool on = false;
  double dt_stage = 0.0;  ///< the stage's step, s (restored when the stage ends)
  double scale = 1.0;     ///< current step / dt_stage
  double alpha = 0.25;
  std::uint32_t positive = 0;  ///< steps since the power was last negative
  std::uint64_t restarts = 0;  ///< steps at which the power was negative

  void start(double dt, const FireSettings& f) {
    on = true;
    dt_stage = dt;
    scale = 1.0;
    alpha = f.alpha_start;
    positive = 0;
    restarts = 0;
  }

  /// Updates the step scale and alpha from the power P; returns whether to stop the motion.
  bool control(double P, const FireSettings& f) {
    if (P > 0.0) {
      if (++positive > f.delay) {
        scale = std::min(scale * f.dt_grow, f.dt_max);
        alpha *= f.alpha_shrink;
      }
      return false;
    }
    if (P < 0.0) {
      positive = 0;
      scale = std::max(scale * f.dt_shrink, f.dt_min);
      alpha = f.alpha_start;
      ++restarts;
      return true;
    }
    return false;
  }
};

}  // namespace gapstiff::dem
