/// @file
/// A way to stop a long computation from outside it: a callable in the settings of the long
/// calls, polled once per DEM step (dem::equilibrate_isotropic, dem::dynamic_probe through
/// dem::ProtocolSettings; dem::probe_packing through its settings) and once per iteration of the
/// static probe's PCG (dem::StaticProbeSettings, dem::linalg::PcgSettings). When it returns true
/// the call throws gapstiff::cancelled (errors.hpp) and returns nothing. An empty one costs a
/// test per poll.
#pragma once

#include <functional>

#include "gapstiff/errors.hpp"

namespace gapstiff {

/// Returns true to stop the call that polls it. It runs on the calling thread, outside any
/// parallel region, between two steps; it is polled often (thousands of times a second), so what
/// is slow (taking a lock, running signal handlers) belongs behind a clock test in it.
using Cancel = std::function<bool()>;

/// Throws cancelled naming `call` when `cancel` is set and asks to stop.
inline void poll_cancel(const Cancel& cancel, const char* call) {
  if (cancel && cancel()) throw cancelled(call);
}

}  // namespace gapstiff
