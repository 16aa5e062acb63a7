// Tests of libgapstiff_umat through its extern "C" entry, called as an FE code calls it.
#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <gapstiff/gapstiff.hpp>
#include <string>
#include <thread>
#include <vector>

#include "umat_caller.hpp"

using gapstiff_umat::Mat6;
using gapstiff_umat::MaterialPoint;
using gapstiff_umat::Vec6;

namespace {

const gapstiff::Parameters<double> kPar = gapstiff::presets::dem_spherical.parameters;
constexpr double kPsi = 0.2, kRho = 2650.0, kNu = 0.2, kE0 = 0.55;

std::vector<double> props(int rule = 1, double psi_a = kPsi, double e0 = kE0) {
  return {kPar.A, kPar.alpha, kPar.n, kPar.eta, kPar.phi_tilde, psi_a,
          kRho,   kRho,       kNu,    e0,       kPar.sigma_r,   double(rule)};
}
gapstiff::Mixture mixture(double psi_a = kPsi) {
  gapstiff::Mixture m;
  m.psi_a = psi_a;
  m.rho_f = kRho;
  m.rho_a = kRho;
  return m;
}

// Captures the UMAT's log channel for one scope.
struct LogCapture {
  std::vector<std::string> lines;
  LogCapture() { gapstiff_umat_set_log_handler(&LogCapture::handler, this); }
  ~LogCapture() { gapstiff_umat_set_log_handler(nullptr, nullptr); }
  static void handler(const char* msg, void* user) {
    static_cast<LogCapture*>(user)->lines.emplace_back(msg);
  }
};

// A raw call with arbitrary NTENS/NDI/NSHR/NSTATV/PROPS, as a misconfigured input deck would.
struct RawCall {
  double stress[6], statev[8] = {0}, ddsdde[36], sse = 0, spd = 0, scd = 0, rpl = 0, ddsddt[6],
                    drplde[6], drpldt = 0;
  double stran[6] = {0}, dstran[6] = {-1e-5, -1e-5, -1e-5, 0, 0, 0};
  double pnewdt = 1e36;
  int ndi = 3, nshr = 3, ntens = 6, nstatv = 5;
  std::vector<double> pr = props();
  explicit RawCall(double p = 50e3) {
    for (int i = 0; i < 6; ++i) stress[i] = i < 3 ? -p : 0.0;
    for (double& d : ddsdde) d = std::nan("");
  }
  void call() {
    const double time[2] = {0, 0}, dtime = 1, temp = 0, dtemp = 0, predef[1] = {0}, dpred[1] = {0},
                 coords[3] = {0, 0, 0}, drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, celent = 1,
                 dfgrd[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const char cmname[80] = "GAPSTIFF";
    const int nprops = static_cast<int>(pr.size()), noel = 7, npt = 3, layer = 1, kspt = 1,
              jstep[4] = {1, 1, 0, 0}, kinc = 2;
    umat_(stress, statev, ddsdde, &sse, &spd, &scd, &rpl, ddsddt, drplde, &drpldt, stran, dstran,
          time, &dtime, &temp, &dtemp, predef, dpred, cmname, &ndi, &nshr, &ntens, &nstatv,
          pr.data(), &nprops, coords, drot, &pnewdt, &celent, dfgrd, dfgrd, &noel, &npt, &layer,
          &kspt, jstep, &kinc, sizeof cmname);
  }
};

}  // namespace

TEST_CASE("umat: isotropic path - G is shear_modulus, e is Eq. (4), psi_a is kept", "[umat]") {
  for (int rule : {0, 1, 2}) {
    MaterialPoint mp(props(rule), gapstiff_umat::isotropic_stress(10e3));
    const bool ok = gapstiff_umat::isotropic_path(mp, 400e3, 25, [&](const MaterialPoint& m) {
      const auto& sv = m.statev();
      const Vec6 st = m.strain();
      const double eps_v = -(st(0) + st(1) + st(2));
      // e: Eq. (4) from e0 and the total strain, exactly (same formula, same inputs)
      CHECK(sv[0] == gapstiff::void_ratio_after_volumetric_strain(kE0, eps_v));
      CHECK(sv[0] == Approx((1 + kE0) * std::exp(-eps_v) - 1).epsilon(1e-14));
      CHECK(sv[2] == eps_v);
      // phi_a: Eq. (2) as printed, with Eq. (3)
      const double e = sv[0];
      const double e_m = (1 + kPsi / (1 - kPsi)) * e;
      CHECK(sv[1] == Approx((e_m - e) / (e_m * (1 + e))).epsilon(1e-14));
      CHECK(gapstiff::coarse_mass_fraction(sv[1], e, kRho, kRho) == Approx(kPsi).epsilon(1e-14));
      // G: the tangent of a zero increment (what Abaqus asks at the start of an increment) and
      // STATEV(4), against the closed form at the same e and sigma3 = p'
      const double p = m.mean_stress();
      const double G = gapstiff::shear_modulus(kPar, mixture(), gapstiff::State<double>(e, p));
      const auto t = m.trial(Vec6::Zero());
      REQUIRE(t.accepted());
      CHECK(std::abs(t.ddsdde(3, 3) - G) <= 1e-12 * G);
      CHECK(std::abs(t.ddsdde(5, 5) - G) <= 1e-12 * G);
      CHECK(std::abs(sv[3] - G) <= 1e-12 * G);
      CHECK(sv[4] == Approx(p).epsilon(1e-15));
    });
    REQUIRE(ok);
    CHECK(mp.mean_stress() == Approx(400e3).epsilon(1e-12));
  }
}

TEST_CASE("umat: DDSDDE equals central differences of the UMAT's stress", "[umat]") {
  for (int ntens : {6, 4}) {
    for (int rule : {0, 1, 2}) {
      Vec6 s0;
      s0 << -120e3, -80e3, -95e3, 12e3, -7e3, 4e3;
      if (ntens == 4) s0(4) = s0(5) = 0;
      MaterialPoint mp(props(rule), s0, 5, ntens);
      Vec6 de;
      de << -3e-4, 1e-4, -0.5e-4, 2e-4, -1e-4, 0.7e-4;
      if (ntens == 4) de(4) = de(5) = 0;
      const auto t = mp.trial(de);
      REQUIRE(t.accepted());
      Mat6 fd = Mat6::Zero();
      const double h = 1e-8;
      for (int j = 0; j < ntens; ++j) {
        Vec6 a = de, b = de;
        a(j) += h;
        b(j) -= h;
        fd.col(j) = (mp.trial(a).stress - mp.trial(b).stress) / (2 * h);
      }
      const double err = (t.ddsdde - fd).cwiseAbs().maxCoeff() / fd.cwiseAbs().maxCoeff();
      INFO("NTENS " << ntens << " rule " << rule << " relative error " << err);
      std::printf(
          "fe: umat_ DDSDDE vs central differences of umat_ STRESS, NTENS %d, rule %d: "
          "relative difference %.2e\n",
          ntens, rule, err);
      CHECK(err < 1e-6);
      if (rule == 0) CHECK((t.ddsdde - t.ddsdde.transpose()).cwiseAbs().maxCoeff() == 0.0);
    }
  }
}

TEST_CASE("umat: plane strain (NTENS 4) is the 3D answer restricted", "[umat]") {
  Vec6 s0;
  s0 << -120e3, -80e3, -95e3, 12e3, 0, 0;
  Vec6 de;
  de << -3e-4, 1e-4, 0.0, 2e-4, 0, 0;
  const auto t6 = MaterialPoint(props(), s0, 5, 6).trial(de);
  const auto t4 = MaterialPoint(props(), s0, 5, 4).trial(de);
  REQUIRE(t6.accepted());
  REQUIRE(t4.accepted());
  CHECK((t4.stress.head<4>() - t6.stress.head<4>()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((t4.ddsdde.topLeftCorner<4, 4>() - t6.ddsdde.topLeftCorner<4, 4>()).cwiseAbs().maxCoeff() ==
        0.0);
}

TEST_CASE("umat: bad states set PNEWDT and log, never crash or throw", "[umat][invalid]") {
  struct Case {
    const char* what;
    const char* expect;  // a phrase the log line must contain
    void (*setup)(RawCall&);
  };
  const Case cases[] = {
      {"tension", "p' at the start",
       [](RawCall& c) {
         for (int i = 0; i < 3; ++i) c.stress[i] = 5e3;
       }},
      {"zero stress", "p' at the start",
       [](RawCall& c) {
         for (int i = 0; i < 3; ++i) c.stress[i] = 0.0;
       }},
      {"phi_a beyond phi_tilde", "phi_a",
       [](RawCall& c) {
         c.pr = props(1, 0.9, 0.2);  // phi_a = 0.9 / 1.2 = 0.75 > 0.74
       }},
      {"compressed into the aggregate-sustained regime", "phi_a",
       [](RawCall& c) {
         c.pr = props(0, 0.9, 0.22);  // phi_a = 0.738; -0.33% volume pushes it past 0.74
         for (int i = 0; i < 3; ++i) c.dstran[i] = -1.1e-3;
         for (int i = 0; i < 3; ++i) c.stress[i] = -100e3;
       }},
      {"PROPS too short", "NPROPS = 9", [](RawCall& c) { c.pr.resize(9); }},
      {"PROPS too long", "NPROPS = 13", [](RawCall& c) { c.pr.push_back(1.0); }},
      {"plane stress", "NTENS = 3",
       [](RawCall& c) {
         c.ntens = 3;
         c.ndi = 2;
         c.nshr = 1;
       }},
      {"NDI/NSHR inconsistent", "NTENS = 6", [](RawCall& c) { c.nshr = 2; }},
      {"NSTATV too small", "NSTATV = 1", [](RawCall& c) { c.nstatv = 1; }},
      {"nu = 0.5", "nu", [](RawCall& c) { c.pr[8] = 0.5; }},
      {"negative A", "A", [](RawCall& c) { c.pr[0] = -1.0; }},
      {"unknown rule", "PROPS(12)", [](RawCall& c) { c.pr[11] = 3.0; }},
      {"NaN strain increment", "not finite", [](RawCall& c) { c.dstran[1] = std::nan(""); }},
      {"huge extension", "p' at the end",
       [](RawCall& c) {
         for (int i = 0; i < 3; ++i) c.dstran[i] = 1e-2;
       }},
  };
  for (const Case& k : cases) {
    LogCapture log;
    RawCall c;
    k.setup(c);
    double before[6];
    for (int i = 0; i < 6; ++i) before[i] = c.stress[i];
    REQUIRE_NOTHROW(c.call());
    INFO(k.what << ": " << (log.lines.empty() ? std::string("(no log)") : log.lines.front()));
    CHECK(c.pnewdt < 1.0);
    REQUIRE(log.lines.size() == 1);
    CHECK_THAT(log.lines.front(), Catch::Contains(k.expect));
    CHECK_THAT(log.lines.front(), Catch::Contains("element 7 point 3 increment 2"));
    CHECK_THAT(log.lines.front(), Catch::Contains("PNEWDT"));
    for (int i = 0; i < 6; ++i) CHECK((c.stress[i] == before[i] || std::isnan(before[i])));
    const int nt = (c.ntens > 0 && c.ntens <= 6) ? c.ntens : 0;
    for (int i = 0; i < nt * nt; ++i) CHECK(std::isfinite(c.ddsdde[i]));
  }
  {  // a good call logs nothing and leaves PNEWDT alone
    LogCapture log;
    RawCall c;
    c.call();
    CHECK(c.pnewdt == 1e36);
    CHECK(log.lines.empty());
  }
}

TEST_CASE("umat: the shared library loads with dlopen and exports umat_", "[umat]") {
  void* h = dlopen(GAPSTIFF_UMAT_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  REQUIRE(h != nullptr);
  CHECK(dlsym(h, "umat_") != nullptr);
  CHECK(dlsym(h, "gapstiff_umat_set_log_handler") != nullptr);
  dlclose(h);
}

TEST_CASE("umat: energy drift over a closed stress cycle (hypoelasticity)", "[umat][energy]") {
  // p' 100 -> 120 kPa, q 0 -> 20 kPa, p' -> 100 kPa, q -> 0, stress-controlled; the work
  // integral sigma : d eps over the closed cycle, against the work of the first leg.
  // Independent figure: the volumetric legs retrace the same p'-eps_v curve (K depends on p' and
  // e only, and the shear legs do not change eps_v), so they cancel; the shear legs are linear
  // at constant p' and e, so the work over the cycle is exactly
  //     W = q^2 / 6 (1 / G(e_hi, 120 kPa) - 1 / G(e_lo, 100 kPa)),
  // with e_lo = e0 and e_hi the void ratio at 120 kPa. Not zero: the law is not hyperelastic.
  struct Cycle {
    double work, leg_work, e_hi;
  };
  auto cycle = [](const std::vector<double>& pr, int per_leg) {
    MaterialPoint mp(pr, gapstiff_umat::isotropic_stress(100e3));
    const std::array<bool, 6> sc{true, true, true, true, true, true};
    const double legs[5][2] = {{100e3, 0}, {120e3, 0}, {120e3, 20e3}, {100e3, 20e3}, {100e3, 0}};
    Cycle c{0, 0, 0};
    for (int leg = 0; leg < 4; ++leg) {
      for (int k = 1; k <= per_leg; ++k) {
        const double f = double(k) / per_leg;
        const double p = legs[leg][0] + f * (legs[leg + 1][0] - legs[leg][0]);
        const double q = legs[leg][1] + f * (legs[leg + 1][1] - legs[leg][1]);
        Vec6 target = Vec6::Zero();
        target(0) = -(p + 2 * q / 3);
        target(1) = target(2) = -(p - q / 3);
        REQUIRE(mp.mixed_increment(sc, target, Vec6::Zero()));
      }
      if (leg == 0) {
        c.leg_work = mp.sse();
        c.e_hi = mp.statev()[0];
      }
    }
    c.work = mp.sse();
    return c;
  };
  const auto m = mixture();
  for (int rule : {0, 1, 2}) {
    double err[2] = {0, 0};
    int idx = 0;
    for (int per_leg : {5, 40}) {
      const Cycle c = cycle(props(rule), per_leg);
      const double G_lo = gapstiff::shear_modulus(kPar, m, gapstiff::State<double>(kE0, 100e3));
      const double G_hi = gapstiff::shear_modulus(kPar, m, gapstiff::State<double>(c.e_hi, 120e3));
      const double expected = 20e3 * 20e3 / 6 * (1 / G_hi - 1 / G_lo);
      std::printf(
          "fe: hypoelastic energy drift over the closed stress cycle p' 100-120 kPa, q "
          "0-20 kPa (rule %d, %2d increments per leg): W = %.9e J/m^3 (closed form "
          "%.9e) = %.4f %% of the first leg's work %.4f J/m^3\n",
          rule, per_leg, c.work, expected, 100 * c.work / c.leg_work, c.leg_work);
      CHECK(std::abs(expected) > 1e-3 * c.leg_work);  // not zero: not hyperelastic
      err[idx++] = std::abs(c.work - expected);
      // The midpoint rule is time-reversible: its volumetric legs cancel to rounding and it
      // reproduces the closed form at any step size.
      if (rule == 1) CHECK(c.work == Approx(expected).epsilon(1e-6));
    }
    // The first-order rules add an O(d eps) integration error to the drift (their volumetric
    // legs do not cancel): 8x more increments, about 8x less error.
    if (rule != 1) CHECK(err[1] < err[0] / 5);
  }
  // With a constant G (n = alpha = eta = 0) the law is linear elasticity: no drift
  std::vector<double> lin = props();
  lin[1] = 0.0;
  lin[2] = 0.0;
  lin[3] = 0.0;
  const Cycle c_lin = cycle(lin, 10);
  CHECK(std::abs(c_lin.work) < 1e-9 * c_lin.leg_work);
}

TEST_CASE("umat: concurrent calls from several threads (Abaqus runs UMATs in threads)",
          "[umat][threads]") {
  RawCall ref;
  ref.call();
  REQUIRE(ref.pnewdt == 1e36);
  LogCapture log;  // the handler is called under the UMAT's lock
  constexpr int kThreads = 4, kCalls = 500;
  std::vector<int> mismatches(kThreads, 0), cuts(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t) {
    pool.emplace_back([&, t] {
      for (int i = 0; i < kCalls; ++i) {
        RawCall c(i % 2 ? 50e3 : -5e3);  // every other call in tension: refused and logged
        c.call();
        if (i % 2) {
          for (int k = 0; k < 6; ++k) mismatches[t] += c.stress[k] != ref.stress[k];
          for (int k = 0; k < 36; ++k) mismatches[t] += c.ddsdde[k] != ref.ddsdde[k];
        } else {
          cuts[t] += c.pnewdt < 1.0;
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < kThreads; ++t) {
    CHECK(mismatches[t] == 0);
    CHECK(cuts[t] == kCalls / 2);
  }
  CHECK(log.lines.size() == std::size_t(kThreads * kCalls / 2));
}
