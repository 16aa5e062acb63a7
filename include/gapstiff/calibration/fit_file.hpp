/// @file
/// The fit file: the JSON document `gapstiff-calibrate --json` writes (report.hpp, json_report),
/// read back by the programs that use a fit (gapstiff-evaluate --fit, gapstiff-umat-driver --fit,
/// the Python module). Its schema is named and versioned ("schema": "gapstiff-fit", "version")
/// and documented in examples/programs/calibrate/README.md. Needs no Ceres: nlohmann-json, Eigen
/// and the core, so that programs without the calibration component read it.
///
/// What the reader refuses, each by the file's name (input_error):
/// - a file that is not complete JSON (truncated: the position where it ends), empty, or not an
///   object; another schema, a file without one (an older gapstiff-calibrate), another version;
/// - a fit that did not converge; a missing field or one of the wrong type (named by its path);
/// - an edited file: the "checksum" (FNV-1a, 64 bits, over every number and status the readers
///   use: the constants with their standard errors, intervals and degrees of freedom, the
///   covariance, the residual variance, the reference stress, the particle densities) differs
///   from the one computed on reading. It detects edits and damage, not a forgery;
/// - a file whose numbers contradict each other (the checks a reader can make without the
///   checksum): constants outside their physical ranges, a covariance that is not symmetric
///   positive semi-definite or has a variance where no interval is reported (or none where one
///   is), a standard error or an interval that does not follow from the value, the covariance and
///   the interval's degrees of freedom.
/// What it marks (FitFile::notes): constants that were not estimated from the data (held as
/// unidentifiable, at a bound, fixed, given): the intervals do not include their uncertainty.
/// Where a missing constant matters (eta and phi_tilde of a fit without mixture rows, at a state
/// with coarse fraction) the reader's user refuses (FitFile::require_structure).
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/prediction.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/read_file.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// The fit file's schema name and the version this library writes and reads.
inline constexpr std::string_view fit_schema_name = "gapstiff-fit";
inline constexpr int fit_schema_version = 1;

/// The names of theta's entries as the fit file's covariance lists them.
inline constexpr std::array<const char*, parameter_count> theta_names{"ln_A", "alpha", "n", "eta",
                                                                      "phi_tilde"};

/// The status of a constant from its name in a fit file (to_string's inverse), if it is one.
inline std::optional<EstimateStatus> estimate_status_of(std::string_view name) {
  for (const EstimateStatus s :
       {EstimateStatus::estimated, EstimateStatus::at_bound, EstimateStatus::fixed_by_user,
        EstimateStatus::fixed_given, EstimateStatus::fixed_unidentifiable,
        EstimateStatus::not_applicable}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

namespace detail {

/// FNV-1a over bytes, 64 bits.
class Fnv1a64 {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ULL;
    }
  }
  /// A number as the 8 bytes of its IEEE 754 pattern, least significant first (the same on every
  /// platform); every NaN (a JSON null) as the one quiet NaN.
  void number(double x) {
    std::uint64_t bits = 0x7ff8000000000000ULL;
    if (!std::isnan(x)) std::memcpy(&bits, &x, sizeof bits);
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(bits >> (8 * i));
    bytes(b, sizeof b);
  }
  void text(std::string_view s) {
    number(static_cast<double>(s.size()));
    bytes(s.data(), s.size());
  }
  [[nodiscard]] std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

/// A JSON value as a number for the checksum: numbers as doubles, null (and anything else) NaN.
inline double checksum_number(const nlohmann::json* v) {
  return v != nullptr && v->is_number() ? v->get<double>()
                                        : std::numeric_limits<double>::quiet_NaN();
}

/// The member `key` of an object, or null.
inline const nlohmann::json* member(const nlohmann::json& j, std::string_view key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(std::string(key));
  return it == j.end() ? nullptr : &*it;
}

}  // namespace detail

/// The checksum of a fit document (see the file comment): "fnv1a64:" and 16 hex digits, over
/// the values the readers use, whatever else the document holds. Missing values count as NaN,
/// so a document with a field removed has another checksum.
inline std::string fit_checksum(const nlohmann::json& fit) {
  using detail::checksum_number;
  using detail::member;
  detail::Fnv1a64 h;
  h.text(fit_schema_name);
  h.number(checksum_number(member(fit, "version")));
  for (const char* key : {"sigma_r_Pa", "confidence"}) h.number(checksum_number(member(fit, key)));
  const nlohmann::json* converged = member(fit, "converged");
  h.number(converged != nullptr && converged->is_boolean() && converged->get<bool>() ? 1.0 : 0.0);
  const nlohmann::json* params = member(fit, "parameters");
  for (const char* name : parameter_names) {
    h.text(name);
    const nlohmann::json* p = params != nullptr ? member(*params, name) : nullptr;
    const nlohmann::json* status = p != nullptr ? member(*p, "status") : nullptr;
    h.text(status != nullptr && status->is_string() ? status->get<std::string>() : "");
    for (const char* key : {"value", "std_error", "interval_dof"}) {
      h.number(checksum_number(p != nullptr ? member(*p, key) : nullptr));
    }
    const nlohmann::json* interval = p != nullptr ? member(*p, "interval") : nullptr;
    for (std::size_t i = 0; i < 2; ++i) {
      const bool has = interval != nullptr && interval->is_array() && interval->size() == 2;
      h.number(checksum_number(has ? &(*interval)[i] : nullptr));
    }
  }
  const nlohmann::json* cov = member(fit, "covariance");
  const nlohmann::json* matrix = cov != nullptr ? member(*cov, "matrix") : nullptr;
  for (std::size_t i = 0; i < parameter_count; ++i) {
    for (std::size_t k = 0; k < parameter_count; ++k) {
      const bool has = matrix != nullptr && matrix->is_array() && matrix->size() > i &&
                       (*matrix)[i].is_array() && (*matrix)[i].size() > k;
      h.number(checksum_number(has ? &(*matrix)[i][k] : nullptr));
    }
  }
  const nlohmann::json* prediction = member(fit, "prediction");
  for (const char* key : {"residual_variance", "dof"}) {
    h.number(checksum_number(prediction != nullptr ? member(*prediction, key) : nullptr));
  }
  const nlohmann::json* densities = member(fit, "densities");
  for (const char* key : {"rho_f", "rho_a"}) {
    h.number(checksum_number(densities != nullptr ? member(*densities, key) : nullptr));
  }
  static const char* hex = "0123456789abcdef";
  std::string out = "fnv1a64:";
  for (int i = 15; i >= 0; --i) out += hex[(h.value() >> (4 * i)) & 15];
  return out;
}

/// A fit as a fit file holds it: what the programs that use a fit need.
struct FitFile {
  std::string source;  ///< the file, for messages
  std::string input;   ///< the data the fit was made on
  std::string stage;   ///< "two-stage" or "joint"
  std::size_t rows = 0;
  double sigma_r = units::reference_stress;
  double confidence = 0.95;
  std::array<Estimate, parameter_count> parameters{};
  ThetaMatrix covariance = ThetaMatrix::Zero();
  double residual_variance = std::numeric_limits<double>::quiet_NaN();
  int residual_dof = 0;
  std::optional<double> rho_f{}, rho_a{};  ///< the particle densities of every row, if one each
  std::vector<std::string> warnings;       ///< the fit's own

  /// The constants as the core's Parameters (eta = 0, phi_tilde = 0.999 where not applicable:
  /// xi = 1, the matrix alone).
  [[nodiscard]] Parameters<double> model() const {
    const std::array<double, parameter_count> fallback{1.0, 0.0, 0.0, 0.0, 0.999};
    std::array<double, parameter_count> v{};
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = std::isfinite(parameters[k].value) ? parameters[k].value : fallback[k];
    }
    return parameters_of_values(v, sigma_r);
  }

  /// What the intervals need (prediction.hpp).
  [[nodiscard]] FitUncertainty uncertainty() const {
    return FitUncertainty{model(), covariance, residual_variance, static_cast<double>(residual_dof),
                          confidence};
  }

  /// Whether the fit has eta and phi_tilde (it had mixture rows).
  [[nodiscard]] bool has_structure() const {
    return parameters[eta_index].status != EstimateStatus::not_applicable &&
           parameters[phi_tilde_index].status != EstimateStatus::not_applicable;
  }

  /// Refuses a state with coarse fraction (`what`, e.g. "--psi-a 0.3") when the fit has no eta
  /// or phi_tilde: it was made on the matrix alone and cannot say how aggregates stiffen it.
  void require_structure(const std::string& what, double psi_a) const {
    if (psi_a > 0.0 && !has_structure()) {
      throw input_error(source, "the fit has no eta and phi_tilde (its data had no mixture rows: " +
                                    parameters[eta_index].note + "), so it cannot give G at " +
                                    what + " with psi_a = " + io::format_significant(psi_a, 4) +
                                    " > 0; give states of the matrix alone (psi_a = 0)");
    }
  }

  /// One line per constant the fit did not estimate with an interval, and why: their
  /// uncertainty is not in the intervals.
  [[nodiscard]] std::vector<std::string> notes() const {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < parameter_count; ++k) {
      const Estimate& e = parameters[k];
      if (e.status == EstimateStatus::estimated || e.status == EstimateStatus::not_applicable) {
        continue;
      }
      std::string s = std::string(parameter_names[k]) + " = " + io::format_or_dash(e.value, 6) +
                      " was not estimated with an interval (" + to_string(e.status) +
                      (e.note.empty() ? std::string() : ": " + e.note) +
                      "): its uncertainty is not in the intervals";
      if (e.status == EstimateStatus::fixed_unidentifiable ||
          e.status == EstimateStatus::at_bound) {
        s.insert(0, "WARNING: ");
      }
      out.push_back(std::move(s));
    }
    return out;
  }
};

namespace detail {

/// Reads the fields of one fit document, naming the file and the field's path in refusals.
class FitReader {
 public:
  FitReader(const nlohmann::json& doc, std::string source)
      : doc_(doc), source_(std::move(source)) {}

  [[noreturn]] void refuse(const std::string& reason) const { throw input_error(source_, reason); }

  [[nodiscard]] const nlohmann::json& at(const nlohmann::json& j, const std::string& path,
                                         std::string_view key) const {
    const nlohmann::json* v = member(j, key);
    if (v == nullptr) refuse("field '" + path + "' is missing");
    return *v;
  }
  [[nodiscard]] double number(const nlohmann::json& j, const std::string& path,
                              std::string_view key, bool null_allowed = false) const {
    const nlohmann::json& v = at(j, path, key);
    if (v.is_null() && null_allowed) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) refuse("field '" + path + "': expected a number, found " + v.type_name());
    return v.get<double>();
  }
  [[nodiscard]] std::string text(const nlohmann::json& j, const std::string& path,
                                 std::string_view key) const {
    const nlohmann::json& v = at(j, path, key);
    if (!v.is_string()) refuse("field '" + path + "': expected a string, found " + v.type_name());
    return v.get<std::string>();
  }
  [[nodiscard]] const nlohmann::json& object(const nlohmann::json& j, const std::string& path,
                                             std::string_view key) const {
    const nlohmann::json& v = at(j, path, key);
    if (!v.is_object()) refuse("field '" + path + "': expected an object, found " + v.type_name());
    return v;
  }

  [[nodiscard]] const nlohmann::json& doc() const { return doc_; }
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  const nlohmann::json& doc_;
  std::string source_;
};

/// Refuses a document of another schema or version.
inline void check_schema(const FitReader& r) {
  const nlohmann::json& d = r.doc();
  if (!d.is_object())
    r.refuse(std::string("not a gapstiff fit file (a JSON ") + d.type_name() + ", not an object)");
  const nlohmann::json* schema = member(d, "schema");
  if (schema == nullptr) {
    if (member(d, "parameters") != nullptr && member(d, "covariance") != nullptr) {
      r.refuse(
          "a fit written by an older gapstiff-calibrate (no \"schema\" and \"version\"): "
          "run gapstiff-calibrate --json again to write one of version " +
          std::to_string(fit_schema_version));
    }
    std::string why = R"(not a gapstiff fit file (no "schema": ")";
    why += fit_schema_name;
    why += R"("; gapstiff-calibrate --json writes one))";
    r.refuse(why);
  }
  if (!schema->is_string() || schema->get<std::string>() != fit_schema_name) {
    r.refuse("not a gapstiff fit file (schema " + schema->dump() + ", expected \"" +
             std::string(fit_schema_name) + "\")");
  }
  const nlohmann::json* version = member(d, "version");
  if (version == nullptr || !version->is_number_integer()) {
    r.refuse("field 'version' is missing or not an integer");
  }
  const auto v = version->get<long long>();
  if (v != fit_schema_version) {
    r.refuse("fit file of schema version " + std::to_string(v) + "; this gapstiff reads version " +
             std::to_string(fit_schema_version) +
             (v < fit_schema_version ? " (an older file: run gapstiff-calibrate --json again)"
                                     : " (a newer file: use the gapstiff that wrote it)"));
  }
}

/// The estimates of the document's "parameters".
inline std::array<Estimate, parameter_count> read_estimates(const FitReader& r) {
  const nlohmann::json& params = r.object(r.doc(), "parameters", "parameters");
  std::array<Estimate, parameter_count> out{};
  for (std::size_t k = 0; k < parameter_count; ++k) {
    const std::string name = parameter_names[k];
    const std::string path = "parameters." + name;
    const nlohmann::json& p = r.object(params, path, name);
    Estimate& e = out[k];
    const std::string status = r.text(p, path + ".status", "status");
    const std::optional<EstimateStatus> s = estimate_status_of(status);
    if (!s) {
      std::string why = "field '";
      why += path;
      why += ".status': unknown status \"";
      why += status;
      why += '"';
      r.refuse(why);
    }
    e.status = *s;
    e.note = r.text(p, path + ".note", "note");
    e.value = r.number(p, path + ".value", "value", true);
    e.se = r.number(p, path + ".std_error", "std_error", true);
    e.dof = r.number(p, path + ".interval_dof", "interval_dof", true);
    const nlohmann::json& iv = r.at(p, path + ".interval", "interval");
    if (!iv.is_array() || iv.size() != 2 || !(iv[0].is_number() || iv[0].is_null()) ||
        !(iv[1].is_number() || iv[1].is_null())) {
      r.refuse("field '" + path + ".interval': expected [lower, upper]");
    }
    e.lower = iv[0].is_null() ? std::numeric_limits<double>::quiet_NaN() : iv[0].get<double>();
    e.upper = iv[1].is_null() ? std::numeric_limits<double>::quiet_NaN() : iv[1].get<double>();
    if (e.status != EstimateStatus::not_applicable && !std::isfinite(e.value)) {
      std::string why = "field '";
      why += path;
      why += ".value': a ";
      why += status;
      why += " constant needs a finite value";
      r.refuse(why);
    }
  }
  return out;
}

/// The covariance of theta, its names checked.
inline ThetaMatrix read_covariance(const FitReader& r) {
  const nlohmann::json& cov = r.object(r.doc(), "covariance", "covariance");
  const nlohmann::json& names = r.at(cov, "covariance.names", "names");
  bool names_ok = names.is_array() && names.size() == parameter_count;
  for (std::size_t k = 0; names_ok && k < parameter_count; ++k) {
    names_ok = names[k].is_string() && names[k].get<std::string>() == theta_names[k];
  }
  if (!names_ok) {
    r.refuse(R"(field 'covariance.names': expected ["ln_A", "alpha", "n", "eta", "phi_tilde"])");
  }
  const nlohmann::json& m = r.at(cov, "covariance.matrix", "matrix");
  ThetaMatrix V;
  bool ok = m.is_array() && m.size() == parameter_count;
  for (std::size_t i = 0; ok && i < parameter_count; ++i) {
    ok = m[i].is_array() && m[i].size() == parameter_count;
    for (std::size_t k = 0; ok && k < parameter_count; ++k) {
      ok = m[i][k].is_number() && std::isfinite(m[i][k].get<double>());
      if (ok) V(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = m[i][k].get<double>();
    }
  }
  if (!ok) r.refuse("field 'covariance.matrix': expected 5 rows of 5 finite numbers");
  return V;
}

/// Whether b is a within a relative tolerance (and both finite).
inline bool close(double a, double b, double rel = 1e-9) {
  return std::isfinite(a) && std::isfinite(b) &&
         std::abs(a - b) <= rel * std::max({std::abs(a), std::abs(b), 1e-300});
}

/// The checks a reader makes without the checksum (see the file comment).
inline void check_consistency(const FitReader& r, const FitFile& f) {
  const Diagnostic d = check_parameters(f.model());
  if (!d.ok()) r.refuse("the constants are outside their physical ranges: " + d.message());
  const ThetaMatrix& V = f.covariance;
  const double scale = std::max(V.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  for (int i = 0; i < parameter_count; ++i) {
    for (int k = 0; k < i; ++k) {
      if (std::abs(V(i, k) - V(k, i)) > 1e-12 * scale) {
        r.refuse("the covariance is not symmetric (entries [" + std::to_string(i) + "][" +
                 std::to_string(k) + "] and [" + std::to_string(k) + "][" + std::to_string(i) +
                 "] differ)");
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<ThetaMatrix> eig(0.5 * (V + V.transpose()),
                                                       Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-10 * scale) {
    r.refuse("the covariance is not positive semi-definite (eigenvalue " +
             io::format_significant(eig.eigenvalues().minCoeff(), 4) + ")");
  }
  for (std::size_t k = 0; k < parameter_count; ++k) {
    const Estimate& e = f.parameters[k];
    const std::string path = "parameters." + std::string(parameter_names[k]);
    const auto ik = static_cast<Eigen::Index>(k);
    const double var = V(ik, ik);
    if (!e.has_interval()) {
      if (V.row(ik).cwiseAbs().maxCoeff() != 0.0) {
        r.refuse("the covariance has a variance for " + std::string(parameter_names[k]) +
                 ", which has no interval");
      }
      continue;
    }
    if (!(var > 0.0)) {
      r.refuse("the covariance has no variance for " + std::string(parameter_names[k]) +
               ", which has an interval");
    }
    if (!(e.dof > 0.0)) r.refuse("field '" + path + ".interval_dof' must be > 0 with an interval");
    const double sd = std::sqrt(var);
    const double theta = to_theta(static_cast<int>(k), e.value);
    const double t = student_t_quantile(0.5 + 0.5 * f.confidence, e.dof);
    const double lo = theta - t * sd;
    const double hi = theta + t * sd;
    bool ok = false;
    if (k == ln_A) {
      ok =
          close(e.se, e.value * sd) && close(e.lower, std::exp(lo)) && close(e.upper, std::exp(hi));
    } else {
      // Each end is the Wald interval's, or inside it where clipped to the physical range.
      const double tol = 1e-9 * std::max(std::abs(theta), sd);
      ok = close(e.se, sd) && (close(e.lower, lo) || (e.lower > lo && e.lower <= e.value + tol)) &&
           (close(e.upper, hi) || (e.upper < hi && e.upper >= e.value - tol));
    }
    if (!ok) {
      r.refuse("field '" + path + "': its std_error " + io::format_significant(e.se, 6) +
               " and interval [" + io::format_significant(e.lower, 6) + ", " +
               io::format_significant(e.upper, 6) + "] do not follow from its value " +
               io::format_significant(e.value, 6) + ", the covariance and " +
               io::format_significant(e.dof, 4) + " degrees of freedom");
    }
  }
  if (f.residual_dof > 0 && !(f.residual_variance >= 0.0)) {
    r.refuse("field 'prediction.residual_variance' must be >= 0 with " +
             std::to_string(f.residual_dof) + " degrees of freedom");
  }
}

/// Reads one fit document (schema checked by the caller).
inline FitFile read_fit_document(const FitReader& r) {
  const nlohmann::json& d = r.doc();
  const nlohmann::json* converged = member(d, "converged");
  if (converged == nullptr || !converged->is_boolean()) {
    r.refuse("field 'converged' is missing or not true/false");
  }
  if (!converged->get<bool>()) r.refuse("the fit did not converge: it has no constants to use");
  const nlohmann::json* checksum = member(d, "checksum");
  if (checksum == nullptr || !checksum->is_string()) r.refuse("field 'checksum' is missing");
  const std::string computed = fit_checksum(d);
  if (checksum->get<std::string>() != computed) {
    r.refuse("checksum " + checksum->get<std::string>() + " does not match its contents (" +
             computed +
             "): the constants, covariance or densities were edited or damaged after "
             "gapstiff-calibrate wrote the file");
  }
  FitFile f;
  f.source = r.source();
  f.input = r.text(d, "input", "input");
  f.stage = r.text(d, "stage", "stage");
  const double rows = r.number(d, "rows", "rows");
  f.rows = rows > 0 ? static_cast<std::size_t>(rows) : 0;
  f.sigma_r = r.number(d, "sigma_r_Pa", "sigma_r_Pa");
  if (!(f.sigma_r > 0.0) || !std::isfinite(f.sigma_r)) {
    r.refuse("field 'sigma_r_Pa' must be a finite stress > 0");
  }
  f.confidence = r.number(d, "confidence", "confidence");
  if (!(f.confidence > 0.0 && f.confidence < 1.0)) {
    r.refuse("field 'confidence' must be in (0, 1)");
  }
  f.parameters = read_estimates(r);
  f.covariance = read_covariance(r);
  const nlohmann::json& pred = r.object(d, "prediction", "prediction");
  f.residual_variance = r.number(pred, "prediction.residual_variance", "residual_variance", true);
  const double dof = r.number(pred, "prediction.dof", "dof");
  if (dof != std::floor(dof) || dof < -1e9 || dof > 1e9) {
    r.refuse("field 'prediction.dof' must be an integer");
  }
  f.residual_dof = static_cast<int>(dof);
  const nlohmann::json& dens = r.object(d, "densities", "densities");
  for (const char* key : {"rho_f", "rho_a"}) {
    const double v = r.number(dens, std::string("densities.") + key, key, true);
    if (std::isnan(v)) continue;
    if (!(v > 0.0) || !std::isfinite(v)) {
      r.refuse(std::string("field 'densities.") + key + "' must be > 0 (kg/m^3)");
    }
    (std::string(key) == "rho_f" ? f.rho_f : f.rho_a) = v;
  }
  const nlohmann::json* warnings = member(d, "warnings");
  if (warnings != nullptr && warnings->is_array()) {
    for (const auto& w : *warnings) {
      if (w.is_string()) f.warnings.push_back(w.get<std::string>());
    }
  }
  check_consistency(r, f);
  return f;
}

/// The 1-based line and column of a byte offset in `text`.
inline std::pair<std::size_t, std::size_t> line_and_column(std::string_view text,
                                                           std::size_t offset) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace detail

/// The JSON document of a fit file's text (`source` names it in messages): refuses an empty
/// file and text that is not complete JSON, naming the line and column where it stops.
inline nlohmann::json parse_fit_json(std::string_view text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw input_error(source, "empty file (expected a gapstiff fit file: JSON)");
  }
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte: the 1-based position of the character where parsing stopped.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, column] = detail::line_and_column(text, at);
    const bool truncated =
        at + 1 >= text.size() || std::string(e.what()).find("end of input") != std::string::npos;
    std::string what = e.what();
    const auto colon = what.find(": ", what.find("parse error"));
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw input_error(source, line, column,
                      std::string(truncated ? "truncated: the JSON ends before the document does"
                                            : "not valid JSON") +
                          " (" + what + ")");
  }
}

/// The fit of a fit file's text (see the file comment); `source` names it in messages.
inline FitFile parse_fit_file(std::string_view text, const std::string& source) {
  const nlohmann::json doc = parse_fit_json(text, source);
  const detail::FitReader r(doc, source);
  detail::check_schema(r);
  return detail::read_fit_document(r);
}

/// Reads a fit file (see parse_fit_file); a missing or unreadable file is an input_error too.
inline FitFile read_fit_file(const std::string& path) {
  return parse_fit_file(io::read_file(path), path);
}

}  // namespace gapstiff::calibration
