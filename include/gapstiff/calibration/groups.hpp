/// @file
/// A dataset of several groups (materials, test series: Measurement::group) and the fit of each
/// group on its own: the groups in the order they first appear, each a Dataset of its rows (same
/// source, columns, density note and file warnings), and per group the FitResult or the reason
/// its data cannot support a fit (too few rows, a constant with no value to hold it at, a fit
/// that did not converge), so that one group's defect does not hide the others' results; and the
/// model comparison (compare.hpp) of each group.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "gapstiff/calibration/compare.hpp"
#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::calibration {

/// One group: its name and its rows as a Dataset.
struct Group {
  std::string name;
  Dataset data;
};

/// The groups of `data` in the order they first appear (rows keep their order within a group).
inline std::vector<Group> split_groups(const Dataset& data) {
  std::vector<Group> groups;
  std::unordered_map<std::string, std::size_t> index;
  for (const Measurement& m : data.rows) {
    const auto [it, added] = index.emplace(m.group, groups.size());
    if (added) {
      Group g{m.group, data};
      g.data.rows.clear();
      groups.push_back(std::move(g));
    }
    groups[it->second].data.rows.push_back(m);
  }
  return groups;
}

/// A group's fit, or why there is none.
struct GroupFit {
  std::string name;
  Dataset data;
  std::optional<FitResult> result{};  ///< converged fits only
  std::string failure{};              ///< when there is no result: the one-line reason
};

/// Fits every group of `data` on its own with the same options (see the file comment).
inline std::vector<GroupFit> calibrate_groups(const Dataset& data, const FitOptions& options = {}) {
  std::vector<GroupFit> fits;
  for (Group& g : split_groups(data)) {
    GroupFit f{std::move(g.name), std::move(g.data)};
    try {
      FitResult r = calibrate(f.data, options);
      if (r.converged) {
        f.result = std::move(r);
      } else {
        f.failure = r.failure;
      }
    } catch (const input_error& e) {
      f.failure = e.reason();
    }
    fits.push_back(std::move(f));
  }
  return fits;
}

/// A group's model comparison: every model's score (compare_models).
struct GroupComparison {
  std::string name;
  Dataset data;
  std::vector<ModelScore> scores;
};

/// Compares the models on every group of `data` on its own.
inline std::vector<GroupComparison> compare_groups(const Dataset& data,
                                                   const CompareOptions& options) {
  std::vector<GroupComparison> out;
  for (Group& g : split_groups(data)) {
    std::vector<ModelScore> scores = compare_models(g.data, options);
    out.push_back({std::move(g.name), std::move(g.data), std::move(scores)});
  }
  return out;
}

}  // namespace gapstiff::calibration
