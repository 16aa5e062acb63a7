// libFuzzer target: the programs' numeric option parsing (io/option_number.hpp) on arbitrary
// text, against ranges chosen by the first byte. An accepted real is finite, inside its range and
// what strtod reads from the same text; an accepted count is inside its range and all digits; a
// refusal is one line that quotes the text and says what is allowed.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <gapstiff/io/option_number.hpp>
#include <string>

namespace {
void check_problem(const std::string& p) {
  if (p.empty() || p[0] != '\'' || p.find("(allowed: ") == std::string::npos) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  namespace io = gapstiff::io;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const io::RealRange reals[] = {io::RealRange::any(), io::RealRange::positive(),
                                 io::RealRange::above_up_to(0.0, 1e-2),
                                 io::RealRange::closed(1e-8, 1e-3)};
  const io::CountRange counts[] = {{}, {1, 100000000}, {50, 10000000}};
  const io::RealRange& r = reals[data[0] % 4];
  double v = 0.0;
  const std::string rp = io::real_option_problem(text, r, v);
  if (rp.empty()) {
    if (!std::isfinite(v) || !r.contains(v)) std::abort();
    if (std::memchr(text.data(), '\0', text.size()) == nullptr) {
      char* end = nullptr;
      const double ref = std::strtod(text.c_str(), &end);
      if (ref != v || *end != '\0') std::abort();
    }
  } else {
    check_problem(rp);
    // a plain decimal number that strtod reads in full, finite and in range, must be accepted
    const bool plain = !text.empty() &&
                       text.find_first_not_of("+-.0123456789eE") == std::string::npos &&
                       text[0] != 'e' && text[0] != 'E';
    if (plain) {
      char* end = nullptr;
      const double ref = std::strtod(text.c_str(), &end);
      if (*end == '\0' && std::isfinite(ref) && r.contains(ref) && ref != 0.0) std::abort();
    }
  }
  const io::CountRange& c = counts[(data[0] >> 2) % 3];
  std::uint64_t n = 0;
  const std::string cp = io::count_option_problem(text, c, n);
  if (cp.empty()) {
    if (!c.contains(n) || text.find_first_not_of("+0123456789") != std::string::npos) std::abort();
  } else {
    check_problem(cp);
  }
  return 0;
}
