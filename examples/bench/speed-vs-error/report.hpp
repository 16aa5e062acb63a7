// Rows of the speed-against-error report and their printing (Markdown and CSV).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <gapstiff/io/atomic_file.hpp>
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

inline std::string format_time(double s) {
  char buf[64];
  if (s < 1e-6)
    std::snprintf(buf, sizeof buf, "%.2f ns", s * 1e9);
  else if (s < 1e-3)
    std::snprintf(buf, sizeof buf, "%.2f us", s * 1e6);
  else if (s < 1.0)
    std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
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
    std::printf("| %s | %s | %s / %s | %.3g | %s |\n", markdown_cell(r.method).c_str(),
                markdown_cell(r.setting).c_str(), format_time(r.seconds).c_str(), r.per.c_str(),
                r.error, markdown_cell(r.error_kind).c_str());
  }
  std::fflush(stdout);
}

inline void write_csv(const std::vector<Row>& rows, const std::string& path) {
  gapstiff::io::AtomicOutput out(path);
  out.stream() << "section,method,setting,seconds,per,error,error_kind\n";
  for (const Row& r : rows) {
    out.stream() << r.section << ",\"" << r.method << "\",\"" << r.setting << "\"," << r.seconds
                 << ',' << r.per << ',' << r.error << ",\"" << r.error_kind << "\"\n";
  }
  out.commit();
}

}  // namespace speed_vs_error
