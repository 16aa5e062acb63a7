/// @file
/// A minimal single-Gauss-point "FE code" around the UMAT: it owns the committed state (STRESS,
/// STRAN, STATEV, SSE), calls umat_ exactly as Abaqus/Standard does (every Newton iteration
/// restarts from the committed state with the total increment DSTRAN, DDSDDE column-major), and
/// drives mixed stress/strain paths the way an element-test driver does (Niemunis'
/// incrementalDriver): prescribed strain components are imposed, prescribed stress components are
/// reached by Newton iterations on DDSDDE. Used by gapstiff-umat-driver and by
/// tests/adapters/abaqus.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "gapstiff_umat.h"

namespace gapstiff_umat {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// The outputs of one umat_ call.
struct Trial {
  Vec6 stress = Vec6::Zero();
  Mat6 ddsdde = Mat6::Zero();
  std::vector<double> statev;
  double sse = 0.0;
  double pnewdt = 1.0;
  [[nodiscard]] bool accepted() const { return pnewdt >= 1.0; }
};

/// One material point with NTENS = 6 (or 4) and the UMAT's PROPS.
class MaterialPoint {
 public:
  MaterialPoint(std::vector<double> props, const Vec6& initial_stress, int nstatv = 5,
                int ntens = 6)
      : props_(std::move(props)), stress_(initial_stress), statev_(nstatv, 0.0), ntens_(ntens) {}

  /// Sets the state variables, as Abaqus' *INITIAL CONDITIONS, TYPE=SOLUTION does (the UMAT
  /// itself never reads them: e follows from PROPS(10) and STRAN).
  void initialize_statev(const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size() && i < statev_.size(); ++i) statev_[i] = v[i];
  }

  /// Calls umat_ from the committed state with the increment dstran (not committed).
  [[nodiscard]] Trial trial(const Vec6& dstran) const {
    Trial t;
    t.statev = statev_;
    t.sse = sse_;
    t.pnewdt = 1.0e36;  // Abaqus passes a large value; the UMAT lowers it to ask for a cut
    double stress[6], strain[6], dstrain[6], ddsdde[36] = {0}, ddsddt[6] = {0}, drplde[6] = {0};
    for (int i = 0; i < 6; ++i) {
      stress[i] = stress_(i);
      strain[i] = stran_(i);
      dstrain[i] = dstran(i);
    }
    double spd = 0, scd = 0, rpl = 0, drpldt = 0;
    const double time[2] = {time_, time_};
    const double dtime = 1.0, temp = 293.0, dtemp = 0.0, predef[1] = {0}, dpred[1] = {0};
    const char cmname[80] = "GAPSTIFF";
    const int ndi = 3, nshr = ntens_ - 3, ntens = ntens_, nstatv = static_cast<int>(statev_.size());
    const int nprops = static_cast<int>(props_.size());
    const double coords[3] = {0, 0, 0}, drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, celent = 1.0;
    const double dfgrd[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const int noel = 1, npt = 1, layer = 1, kspt = 1, jstep[4] = {1, 1, 0, 0}, kinc = kinc_;
    umat_(stress, t.statev.data(), ddsdde, &t.sse, &spd, &scd, &rpl, ddsddt, drplde, &drpldt,
          strain, dstrain, time, &dtime, &temp, &dtemp, predef, dpred, cmname, &ndi, &nshr, &ntens,
          &nstatv, props_.data(), &nprops, coords, drot, &t.pnewdt, &celent, dfgrd, dfgrd, &noel,
          &npt, &layer, &kspt, jstep, &kinc, sizeof cmname);
    for (int i = 0; i < ntens_; ++i) {
      t.stress(i) = stress[i];
      for (int j = 0; j < ntens_; ++j) t.ddsdde(i, j) = ddsdde[i + j * ntens_];
    }
    return t;
  }

  /// Commits a trial of increment dstran.
  void commit(const Trial& t, const Vec6& dstran) {
    stress_ = t.stress;
    stran_ += dstran;
    statev_ = t.statev;
    sse_ = t.sse;
    ++kinc_;
    time_ += 1.0;
  }

  /// One increment with components i where stress_controlled[i] reaching target_stress[i] and
  /// the others taking the strain increment dstran[i]. Newton on DDSDDE; returns false (nothing
  /// committed) when the UMAT refuses or Newton does not converge to tol (relative to |stress|).
  bool mixed_increment(const std::array<bool, 6>& stress_controlled, const Vec6& target_stress,
                       Vec6 dstran, Trial* out = nullptr, double tol = 1e-12) {
    std::vector<int> s_idx;
    for (int i = 0; i < ntens_; ++i)
      if (stress_controlled[i]) s_idx.push_back(i);
    const int ns = static_cast<int>(s_idx.size());
    for (int it = 0; it < 60; ++it) {
      Trial t = trial(dstran);
      if (!t.accepted()) return false;
      Eigen::VectorXd r(ns);
      Eigen::MatrixXd J(ns, ns);
      for (int a = 0; a < ns; ++a) {
        r(a) = t.stress(s_idx[a]) - target_stress(s_idx[a]);
        for (int b = 0; b < ns; ++b) J(a, b) = t.ddsdde(s_idx[a], s_idx[b]);
      }
      const double scale = std::max(1.0, t.stress.head(ntens_).cwiseAbs().maxCoeff());
      if (ns == 0 || r.cwiseAbs().maxCoeff() <= tol * scale) {
        commit(t, dstran);
        if (out != nullptr) *out = t;
        last_iterations_ = it;
        return true;
      }
      const Eigen::VectorXd dx = J.fullPivLu().solve(-r);
      for (int a = 0; a < ns; ++a) dstran(s_idx[a]) += dx(a);
    }
    return false;
  }

  [[nodiscard]] const Vec6& stress() const { return stress_; }
  [[nodiscard]] const Vec6& strain() const { return stran_; }
  [[nodiscard]] const std::vector<double>& statev() const { return statev_; }
  [[nodiscard]] double sse() const { return sse_; }
  [[nodiscard]] int last_iterations() const { return last_iterations_; }
  [[nodiscard]] double mean_stress() const { return -(stress_(0) + stress_(1) + stress_(2)) / 3; }

 private:
  std::vector<double> props_;
  Vec6 stress_;
  Vec6 stran_ = Vec6::Zero();
  std::vector<double> statev_;
  double sse_ = 0.0;
  double time_ = 0.0;
  int kinc_ = 1;
  int ntens_;
  int last_iterations_ = 0;
};

/// The isotropic stress state -p I in Voigt form.
inline Vec6 isotropic_stress(double p) {
  Vec6 s = Vec6::Zero();
  s.head<3>().setConstant(-p);
  return s;
}

/// Compresses (or unloads) isotropically from the current state to p_target in `steps`
/// stress-controlled increments, calling visit(point) after each. Returns false on refusal.
template <class Visit>
bool isotropic_path(MaterialPoint& mp, double p_target, int steps, Visit&& visit) {
  const double p_start = mp.mean_stress();
  for (int k = 1; k <= steps; ++k) {
    // geometric spacing: equal steps in ln p'
    const double p = p_start * std::pow(p_target / p_start, double(k) / steps);
    std::array<bool, 6> sc{true, true, true, true, true, true};
    Vec6 target = isotropic_stress(p);
    if (!mp.mixed_increment(sc, target, Vec6::Zero())) return false;
    visit(mp);
  }
  return true;
}

}  // namespace gapstiff_umat
