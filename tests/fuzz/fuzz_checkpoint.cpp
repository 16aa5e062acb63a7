// libFuzzer target: the checkpoint loader on arbitrary bytes. It returns a scene whose every
// index is in range (a sphere's body, a body's spheres, a contact's spheres), or throws
// gapstiff::input_error with a one-line message naming the file; nothing else. Inputs are
// sealed with their checksum first half the time (by their first byte), so the checks behind the
// checksum are reached too.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <gapstiff/dem/checkpoint.hpp>
#include <string>

namespace {
void check(const gapstiff::input_error& e) {
  const std::string w = e.what();
  if (w.rfind("fuzz.ckpt: error: ", 0) != 0 || w.find('\n') != std::string::npos) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (bytes.size() > 16 && (bytes[8] & 1) == 0) {
    const std::uint64_t h = gapstiff::dem::detail::fnv1a(bytes.data(), bytes.size() - 8);
    std::memcpy(&bytes[bytes.size() - 8], &h, 8);
  }
  try {
    const gapstiff::dem::Simulation sim = gapstiff::dem::read_checkpoint(bytes, "fuzz.ckpt");
    const auto& B = sim.bodies;
    const auto& S = sim.spheres;
    for (std::size_t j = 0; j < S.size(); ++j) {
      if (S.body[j] >= B.size()) std::abort();
    }
    for (std::size_t i = 0; i < B.size(); ++i) {
      if (std::uint64_t{B.sphere_begin[i]} + B.sphere_count[i] > S.size()) std::abort();
    }
    for (const auto& c : sim.neighbors.pairs) {
      if (c.a >= S.size() || c.b >= S.size()) std::abort();
    }
  } catch (const gapstiff::input_error& e) {
    check(e);
  }
  return 0;
}
