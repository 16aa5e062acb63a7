// libFuzzer target: the CSV reader on arbitrary bytes. It returns a table whose rows are as wide
// as its header, or throws gapstiff::input_error with a one-line message naming the file, a line
// and a column; nothing else.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <gapstiff/io/csv.hpp>
#include <string>

namespace {
void check(const gapstiff::input_error& e) {
  const std::string w = e.what();
  if (w.rfind("fuzz.csv:", 0) != 0 || w.find('\n') != std::string::npos || e.line() < 1 ||
      e.column() < 1) {
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gapstiff::io::CsvTable t = gapstiff::io::parse_csv(text, "fuzz.csv");
    for (const auto& row : t.rows) {
      if (row.cells.size() != t.header.cells.size()) std::abort();
      for (const auto& cell : row.cells) {
        try {
          const double v = gapstiff::io::parse_number(cell, t.source, "c");
          if (!(v == v) || v - v != 0.0) std::abort();  // never NaN or inf
        } catch (const gapstiff::input_error& e) {
          check(e);
        }
      }
    }
  } catch (const gapstiff::input_error& e) {
    check(e);
  }
  return 0;
}
