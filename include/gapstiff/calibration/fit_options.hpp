/// @file
/// What a fit is asked to do (FitOptions: stage, loss, fixed constants, the reference to hold
/// unidentifiable constants at), and where a phi_tilde that is given rather than fitted comes
/// from: --fix, then the data (e_min_a), then the reference.
#pragma once

#include <optional>
#include <string>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

enum class Stage { two_stage, joint };
enum class LossKind { none, huber, cauchy };

inline const char* to_string(Stage s) { return s == Stage::joint ? "joint" : "two-stage"; }
inline const char* to_string(LossKind l) {
  return l == LossKind::huber ? "huber" : l == LossKind::cauchy ? "cauchy" : "none";
}

struct FitOptions {
  Stage stage = Stage::two_stage;
  LossKind loss = LossKind::none;
  double loss_scale = 0.1;       ///< residual (ln G) where the robust loss starts down-weighting
  Values fixed{};                ///< held at these values (--fix name=value)
  Values reference{};            ///< fallback for unidentifiable constants (a preset), else none
  std::string reference_name{};  ///< e.g. "preset dem-spherical"
  bool fit_phi_tilde = false;    ///< estimate phi_tilde (only if identifiable)
  int max_iterations = 200;
  double confidence = 0.95;
  double sigma_r = units::reference_stress;

  /// What the reference is called in notes: reference_name, or "reference".
  [[nodiscard]] std::string reference_label() const {
    return reference_name.empty() ? std::string("reference") : reference_name;
  }
};

/// Where a phi_tilde that is not fitted comes from.
enum class PhiTildeSource { fixed, data, reference };

struct GivenPhiTilde {
  double value;
  PhiTildeSource source;
  std::string note;  ///< for the report: "fixed by --fix", "1/(1 + e_min_a), ...", "from ..."
};

/// The phi_tilde the fits and the comparison hold, in order of precedence: fixed by the options,
/// 1/(1 + e_min_a) from the data, the reference's; nothing when none of them gives it.
inline std::optional<GivenPhiTilde> given_phi_tilde(const Dataset& data, const FitOptions& o) {
  if (o.fixed[phi_tilde_index]) {
    return GivenPhiTilde{*o.fixed[phi_tilde_index], PhiTildeSource::fixed, "fixed by --fix"};
  }
  if (data.e_min_a) {
    return GivenPhiTilde{1.0 / (1.0 + *data.e_min_a), PhiTildeSource::data,
                         "1/(1 + e_min_a), e_min_a = " + io::format_significant(*data.e_min_a, 4) +
                             " from the data"};
  }
  if (o.reference[phi_tilde_index]) {
    return GivenPhiTilde{*o.reference[phi_tilde_index], PhiTildeSource::reference,
                         "from " + o.reference_label()};
  }
  return std::nullopt;
}

}  // namespace gapstiff::calibration
