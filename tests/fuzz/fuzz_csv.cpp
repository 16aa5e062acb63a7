// libFuzzer target: the CSV reader on arbitrary bytes. It returns a table or throws
// gapstiff::input_error with a message naming the file; nothing else.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <gapstiff/io/csv.hpp>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gapstiff::io::CsvTable t = gapstiff::io::parse_csv(text, "fuzz.csv");
    for (const auto& row : t.rows) {
      if (row.fields.size() != t.header.size()) std::abort();
      for (long c = 0; c < static_cast<long>(row.fields.size()); ++c) {
        try {
          const double v = gapstiff::io::parse_number(t, row, c);
          if (!(v == v) || v - v != 0.0) std::abort();  // parse_number never returns NaN or inf
        } catch (const gapstiff::input_error& e) {
          if (std::string(e.what()).rfind("fuzz.csv:", 0) != 0) std::abort();
        }
      }
    }
  } catch (const gapstiff::input_error& e) {
    if (std::string(e.what()).rfind("fuzz.csv", 0) != 0) std::abort();
  }
  return 0;
}
