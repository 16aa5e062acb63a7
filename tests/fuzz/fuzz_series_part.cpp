// libFuzzer target: the series part-file reader (what --merge reads) on arbitrary bytes. It
// returns rows as wide as the series table's header, or throws gapstiff::input_error with a
// one-line message naming the file; nothing else.
#include <cstdint>
#include <cstdlib>
#include <gapstiff/dem/series_table.hpp>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gapstiff::dem::SeriesTable t = gapstiff::dem::read_series_csv(text, "fuzz.csv");
    for (const auto& row : t.rows) {
      if (row.size() != gapstiff::dem::series_columns().size()) std::abort();
    }
  } catch (const gapstiff::input_error& e) {
    const std::string w = e.what();
    if (w.rfind("fuzz.csv", 0) != 0 || w.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
