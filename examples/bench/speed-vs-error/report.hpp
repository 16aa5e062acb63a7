// Rows of the speed-against-error report and their printing (Markdown and CSV).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <gapstiff/io/csv.hpp>
#include <gapstiff/io/format.hpp>
#include <string>
#include <vector>

namespace speed_vs_error {

struct Row {
  std::string section;  ///< "model", "calibration", "dem"
  std::string method;
  std::string setting;
  double seconds;   ///< median over repeats, per unit of `per`
  std::string per;  ///< "state", "fit", "probe", ...
  double error;     ///< the section's error measure
  std::string error_kind;
};

/// Median wall time in seconds of `repeats` runs of f(), after one untimed warm-up run unless
/// the caller has warmed f up itself: the first runs of an array row page-fault their freshly
/// allocated result (measured: the first of the vectorised rows took 37 ns per state cold, 12 ns
/// warm).
template <class F>
double median_seconds(int repeats, F&& f, bool warm_up = true) {
  if (warm_up) f();
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// A Markdown table cell: '|' escaped so it does not end the cell.
inline std::string markdown_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

inline void print_markdown(const std::vector<Row>& rows, const std::string& section,
                           const std::string& title) {
  std::printf(
      "\n### %s\n\n| method | setting | time | error | error measure |\n|---|---|---|---|---|\n",
      title.c_str());
  for (const Row& r : rows) {
    if (r.section != section) continue;
    std::printf("| %s | %s | %s / %s | %s | %s |\n", markdown_cell(r.method).c_str(),
                markdown_cell(r.setting).c_str(), gapstiff::io::format_duration(r.seconds).c_str(),
                r.per.c_str(), gapstiff::io::format_significant(r.error, 3).c_str(),
                markdown_cell(r.error_kind).c_str());
  }
  std::fflush(stdout);
}

/// The rows as CSV (section,method,setting,seconds,per,error,error_kind; the texts quoted).
inline std::string rows_csv(const std::vector<Row>& rows) {
  using gapstiff::io::csv_quoted;
  using gapstiff::io::format_significant;
  std::string out = "section,method,setting,seconds,per,error,error_kind\n";
  for (const Row& r : rows) {
    out += r.section + ',' + csv_quoted(r.method) + ',' + csv_quoted(r.setting) + ',' +
           format_significant(r.seconds) + ',' + r.per + ',' + format_significant(r.error) + ',' +
           csv_quoted(r.error_kind) + '\n';
  }
  return out;
}

}  // namespace speed_vs_error
