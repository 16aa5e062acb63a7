// The number formats, against strings written out by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/io/format.hpp>
#include <limits>

using namespace gapstiff::io;

TEST_CASE("significant digits, dashes, decimals and exponents", "[io][format]") {
  CHECK(format_significant(0.12345, 3) == "0.123");
  CHECK(format_significant(123456.0, 4) == "1.235e+05");
  CHECK(format_significant(2.5) == "2.5");
  CHECK(format_significant(140.0, 4) == "140");
  CHECK(format_significant(0.5, 3, 6) == "   0.5");
  CHECK(format_or_dash(std::nan(""), 4) == "-");
  CHECK(format_or_dash(std::numeric_limits<double>::infinity()) == "-");
  CHECK(format_or_dash(0.0274, 3) == "0.0274");
  CHECK(format_fixed(3.14159, 2) == "3.14");
  CHECK(format_fixed(-0.5, 3, 8) == "  -0.500");
  CHECK(format_exponent(1234.5, 2) == "1.23e+03");
  CHECK(format_exponent(1e-5, 3, 11) == "  1.000e-05");
  // Longer than any stack buffer: 1e200 (the double just below it) with its 200 integer digits.
  const std::string big = format_fixed(1e200, 2);
  CHECK(big.size() == 203);
  CHECK(big.compare(0, 22, "9999999999999999697331") == 0);
  CHECK(big.compare(200, 3, ".00") == 0);
}

TEST_CASE("durations get the unit that fits", "[io][format]") {
  CHECK(format_duration(1.5e-8) == "15.00 ns");
  CHECK(format_duration(4.2e-6) == "4.20 us");
  CHECK(format_duration(0.0015) == "1.50 ms");
  CHECK(format_duration(2.0) == "2.00 s");
  CHECK(format_duration(125.0) == "125.00 s");
}
