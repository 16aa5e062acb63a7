/// @file
/// The rows a fit flags as outliers: those whose internally studentized residual
/// (residual_statistics.hpp) exceeds 3 in magnitude, the rule a reader of real data checks first
/// for a transcription error (a decimal slip, a unit, a swapped column). Listed by their line in
/// the source file; the robust losses (FitOptions::loss) remain the way to fit through them.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::calibration {

/// The magnitude of the studentized residual above which a row is flagged.
inline constexpr double outlier_threshold = 3.0;

/// The indices (into FitResult::rows) of the rows whose |studentized residual| exceeds
/// `threshold`, in row order.
inline std::vector<std::size_t> outlier_rows(const FitResult& r,
                                             double threshold = outlier_threshold) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    if (std::abs(r.rows[i].studentized) > threshold) out.push_back(i);
  }
  return out;
}

/// The flagged rows' lines as text: "17, 23", or "-" for none.
inline std::string outlier_lines(const FitResult& r, double threshold = outlier_threshold) {
  std::string s;
  for (const std::size_t i : outlier_rows(r, threshold)) {
    s += (s.empty() ? "" : ", ") + std::to_string(r.rows[i].line);
  }
  return s.empty() ? std::string("-") : s;
}

}  // namespace gapstiff::calibration
