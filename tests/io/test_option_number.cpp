// The programs' option numbers (io/option_number.hpp): the whole text of a finite number in the
// option's range, read as strtod reads it; anything else refused with the text and what is
// allowed.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "gapstiff/io/option_number.hpp"

using gapstiff::io::CountRange;
using gapstiff::io::read_count_option;
using gapstiff::io::read_real_option;
using gapstiff::io::RealRange;

TEST_CASE("option numbers: what strtod reads in full, finite and in range",
          "[io][options][reliability]") {
  for (const char* text : {"-100", "+3", "1e-5", "-2.5E3", "0", ".5"}) {
    CAPTURE(text);
    CHECK(read_real_option(text, "--x") == std::strtod(text, nullptr));
  }
  CHECK(read_count_option("+4000", "--n") == 4000);
  CHECK(read_count_option("18446744073709551615", "--n") == UINT64_MAX);
}

TEST_CASE("option numbers: NaN, signs, trailing characters, ranges refused by name",
          "[io][options][reliability]") {
  using Catch::Contains;
  const auto real_refusal = [](const char* text, const RealRange& r) {
    try {
      (void)read_real_option(text, "--x", r);
    } catch (const gapstiff::input_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(real_refusal("nan", RealRange::positive()) ==
        "--x: error: 'nan' is not a finite number (allowed: a number > 0)");
  CHECK_THAT(real_refusal("+-4", RealRange::any()), Contains("'+-4' is not a number"));
  CHECK_THAT(real_refusal("2650x", RealRange::any()), Contains("'2650x' is not a number"));
  CHECK_THAT(real_refusal("0x10", RealRange::any()), Contains("'0x10' is not a number"));
  CHECK_THAT(real_refusal("1e309", RealRange::any()), Contains("is out of the range of a double"));
  CHECK_THAT(real_refusal(" 1", RealRange::any()), Contains("is not a number"));
  CHECK_THAT(real_refusal("0", RealRange::above_up_to(0.0, 1e-2)),
             Contains("'0' is out of range (allowed: a number in (0, 0.01])"));
  CHECK_THROWS_WITH(
      read_count_option("-1", "--n", CountRange{1, 10}),
      "--n: error: '-1' is not a whole number (allowed: a whole number from 1 to 10)");
  CHECK_THROWS_WITH(read_count_option("1e3", "--n"), Contains("'1e3' is not a whole number"));
  CHECK_THROWS_WITH(read_count_option("18446744073709551616", "--n"), Contains("is out of range"));
  CHECK_THROWS_WITH(read_count_option("0", "--n", CountRange{1, 10}), Contains("is out of range"));
}
