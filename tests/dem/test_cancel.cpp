// The cancellation hook (gapstiff/cancel.hpp) on a packing written by LAMMPS: polled once per DEM
// step of the settling and of the dynamic probe and once per PCG iteration of the static probe,
// and a `true` stops the call with gapstiff::cancelled naming it.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/packing_probe.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/errors.hpp"

using namespace gapstiff::dem;

namespace {

/// The 160-body packing LAMMPS wrote (the probe's own test packing), prepared for a probe.
Simulation lammps_packing(double& p_loaded, const PackingProbeSettings& settings) {
  Simulation sim =
      load_scene(std::string(GAPSTIFF_LAMMPS_TEST_DATA) + "/lammps-written-160.data.gz", Material{})
          .sim;
  p_loaded = prepare_packing(sim, settings);
  return sim;
}

/// A cancel that counts its polls and asks to stop at poll `stop_at` (0: never).
struct CountingCancel {
  std::uint64_t* polls;
  std::uint64_t stop_at;
  bool operator()() const { return ++*polls == stop_at; }
};

}  // namespace

TEST_CASE("Cancel: polled once per step of the settling and the dynamic probe") {
  PackingProbeSettings settings;
  settings.probe = ProbeKind::dynamic_only;
  settings.settle_max = 300;
  settings.probe_steps = 400;
  std::uint64_t polls = 0;
  settings.cancel = CountingCancel{&polls, 0};
  double p = 0.0;
  Simulation sim = lammps_packing(p, settings);
  const std::uint64_t steps_before = sim.step_count;
  const PackingProbe out = probe_packing(sim, p, settings);
  REQUIRE(out.settle_steps > 0);
  CHECK(sim.step_count - steps_before == out.settle_steps);  // the probe ran on a copy
  CHECK(polls == out.settle_steps + 400);
}

TEST_CASE("Cancel: a true stops the dynamic probe at that step with gapstiff::cancelled") {
  PackingProbeSettings settings;
  settings.probe = ProbeKind::dynamic_only;
  settings.settle = false;
  settings.probe_steps = 1000000;
  std::uint64_t polls = 0;
  settings.cancel = CountingCancel{&polls, 250};
  double p = 0.0;
  Simulation sim = lammps_packing(p, settings);
  CHECK_THROWS_MATCHES(probe_packing(sim, p, settings), gapstiff::cancelled,
                       Catch::Matchers::Message("dem::dynamic_probe: cancelled"));
  CHECK(polls == 250);
  // cancelled is a run_error: a caller that handles run errors handles it
  settings.cancel = CountingCancel{&polls, polls + 1};
  CHECK_THROWS_AS(probe_packing(sim, p, settings), gapstiff::run_error);
}

TEST_CASE("Cancel: polled once per PCG iteration of the static probe, and a true is no fallback") {
  PackingProbeSettings settings;
  settings.settle = false;
  std::uint64_t polls = 0;
  settings.cancel = CountingCancel{&polls, 0};
  double p = 0.0;
  Simulation sim = lammps_packing(p, settings);
  const PackingProbe out = probe_packing(sim, p, settings);
  REQUIRE(out.state.static_result);
  REQUIRE(out.state.static_result->solver == "pcg");
  REQUIRE(out.state.static_result->solver_iterations > 2);
  CHECK(polls == static_cast<std::uint64_t>(out.state.static_result->solver_iterations));

  polls = 0;
  settings.cancel = CountingCancel{&polls, 2};
  CHECK_THROWS_MATCHES(probe_packing(sim, p, settings), gapstiff::cancelled,
                       Catch::Matchers::Message("dem::linalg::solve_schur_ssor_pcg: cancelled"));
  CHECK(polls == 2);
}
