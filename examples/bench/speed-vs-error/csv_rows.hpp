// The rows of the report read back from its CSV (rows_csv in report.hpp), so that the pictures
// of a long run can be drawn again without running it.
#pragma once

#include <cmath>
#include <gapstiff/errors.hpp>
#include <gapstiff/io/csv.hpp>
#include <iterator>
#include <string>
#include <vector>

#include "report.hpp"

namespace speed_vs_error {

/// The rows of a CSV this program wrote (rows_csv): the same columns in the same order; an
/// error of `nan` (a fit that did not converge) is read as NaN. Throws input_error naming the
/// file, line and column of a defect.
inline std::vector<Row> rows_from_csv(const std::string& path) {
  const gapstiff::io::CsvTable t = gapstiff::io::read_csv(path);
  const char* names[] = {"section", "method", "setting", "seconds", "per", "error", "error_kind"};
  if (t.header.cells.size() != std::size(names)) {
    throw gapstiff::input_error(path, 1, 1,
                                "expected the columns section,method,setting,seconds,per,error,"
                                "error_kind (a gapstiff-speed-vs-error CSV)");
  }
  for (std::size_t c = 0; c < std::size(names); ++c) {
    if (t.header.cells[c].text != names[c]) {
      throw gapstiff::input_error(path, 1, t.header.cells[c].column,
                                  "column " + std::to_string(c + 1) + " is '" +
                                      t.header.cells[c].text + "', expected '" + names[c] +
                                      "' (a gapstiff-speed-vs-error CSV)");
    }
  }
  std::vector<Row> rows;
  for (const gapstiff::io::CsvRecord& r : t.rows) {
    const auto& c = r.cells;
    const double error = c[5].text == "nan" ? NAN : gapstiff::io::parse_number(c[5], path, "error");
    rows.push_back(Row{c[0].text, c[1].text, c[2].text,
                       gapstiff::io::parse_number(c[3], path, "seconds"), c[4].text, error,
                       c[6].text});
  }
  return rows;
}

}  // namespace speed_vs_error
