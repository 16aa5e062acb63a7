/// @file
/// How gapstiff refuses invalid input: a `Diagnostic` (what is wrong, which quantity, its value,
/// what is allowed) returned by the non-throwing entry points, and the `invalid_state` exception
/// (a std::domain_error) thrown by the checked ones. The checks read the scalar part of Jets and
/// every element of Eigen arrays.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gapstiff/detail/scalar.hpp"

namespace gapstiff {

/// Why an evaluation was refused.
enum class Status {
  ok = 0,
  not_finite,           ///< NaN or infinity in an input
  out_of_range,         ///< a finite input outside its valid range
  aggregate_sustained,  ///< phi_a >= phi_tilde: Eq. (16) no longer applies
  overflow              ///< valid inputs whose result is not representable in the scalar type
};

/// A short name for a status, for messages and logs.
inline const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::not_finite:
      return "not finite";
    case Status::out_of_range:
      return "out of range";
    case Status::aggregate_sustained:
      return "aggregate-sustained";
    case Status::overflow:
      return "overflow";
  }
  return "unknown";
}

/// The outcome of a validity check. Trivially copyable and noexcept to build, so that FE codes can
/// carry it through C interfaces; `message()` formats it (and may allocate).
struct Diagnostic {
  Status status = Status::ok;
  const char* quantity = "";         ///< the offending quantity, e.g. "phi_a"
  double value = 0.0;                ///< its value
  const char* allowed = "";          ///< the valid range, e.g. "> 0"
  const char* bound_name = nullptr;  ///< a named bound in `allowed`, e.g. "phi_tilde"
  double bound = 0.0;                ///< the value of that bound
  long index = -1;                   ///< element of an array argument, -1 for a scalar

  [[nodiscard]] bool ok() const noexcept { return status == Status::ok; }

  /// One line, e.g. "gapstiff: phi_a = 0.75 is out of range; allowed: [0, phi_tilde) with
  /// phi_tilde = 0.74 (aggregate-sustained beyond it)".
  [[nodiscard]] std::string message() const {
    if (ok()) return "gapstiff: ok";
    std::string m = "gapstiff: ";
    m += quantity;
    if (index >= 0) m += "[" + std::to_string(index) + "]";
    m += " = ";
    m += format_number(value);
    m += " is ";
    m += status == Status::overflow ? "not representable" : to_string(status);
    m += "; allowed: ";
    m += allowed;
    if (bound_name != nullptr) {
      m += " with ";
      m += bound_name;
      m += " = ";
      m += format_number(bound);
    }
    return m;
  }

  /// Shortest text that reads back to the same double: plain digits for everyday magnitudes
  /// ("0.1", "-100000"), exponent form for the others ("1e-300"), "nan", "-inf".
  static std::string format_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[400];
    const double a = std::fabs(v);
    const bool plain = a == 0.0 || (a >= 1e-5 && a < 1e16);
    const auto r = std::to_chars(buf, buf + sizeof buf, v,
                                 plain ? std::chars_format::fixed : std::chars_format::scientific);
    return {buf, r.ptr};
  }
};

/// Thrown by the checked entry points for an invalid state, parameter set or mixture.
class invalid_state : public std::domain_error {
 public:
  explicit invalid_state(const Diagnostic& d) : std::domain_error(d.message()), diagnostic_(d) {}
  [[nodiscard]] const Diagnostic& diagnostic() const noexcept { return diagnostic_; }

 private:
  Diagnostic diagnostic_;
};

/// Throws invalid_state unless d is ok.
inline void throw_if_invalid(const Diagnostic& d) {
  if (!d.ok()) throw invalid_state(d);
}

/// A value with the diagnostic of the evaluation that produced it (the noexcept entry points).
/// When `diagnostic` is not ok, `value` is unspecified and must not be used.
template <class T>
struct Outcome {
  T value;
  Diagnostic diagnostic;
  [[nodiscard]] bool ok() const noexcept { return diagnostic.ok(); }
};

/// The checks the library's entry points make, for callers that validate their own inputs the
/// same way (an FE adapter's material constants, say), with the same messages.
///
/// Checks every element of x (a scalar or an Eigen array): finite, and within [lo, hi] with open
/// or closed ends. `allowed` describes the range for the message; bound_name/bound name a
/// data-dependent end.
template <class T>
Diagnostic check_range(const char* quantity, const T& x, long double lo, bool lo_closed,
                       long double hi, bool hi_closed, const char* allowed,
                       Status out_of_range_status = Status::out_of_range,
                       const char* bound_name = nullptr, double bound = 0.0) noexcept {
  using W = detail::mixture_real_t<detail::element_t<T>>;
  const W lo_w = static_cast<W>(lo);
  const W hi_w = static_cast<W>(hi);
  Diagnostic d;
  detail::all_elements(x, [&](long i, W v) {
    Status s = Status::ok;
    if (!std::isfinite(v)) {
      s = Status::not_finite;
    } else if ((lo_closed ? v < lo_w : v <= lo_w) || (hi_closed ? v > hi_w : v >= hi_w)) {
      s = out_of_range_status;
    }
    if (s == Status::ok) return true;
    d = Diagnostic{s, quantity, static_cast<double>(v), allowed, bound_name, bound, i};
    return false;
  });
  return d;
}

namespace detail {
inline constexpr long double inf = std::numeric_limits<long double>::infinity();
}  // namespace detail

/// x finite and > 0.
template <class T>
Diagnostic check_positive(const char* quantity, const T& x) noexcept {
  return check_range(quantity, x, 0.0L, false, detail::inf, false, "finite and > 0");
}

/// x finite and >= 0.
template <class T>
Diagnostic check_non_negative(const char* quantity, const T& x) noexcept {
  return check_range(quantity, x, 0.0L, true, detail::inf, false, "finite and >= 0");
}

/// x finite.
template <class T>
Diagnostic check_finite(const char* quantity, const T& x) noexcept {
  return check_range(quantity, x, -detail::inf, false, detail::inf, false, "finite");
}

/// The first failing diagnostic of a list, or ok.
template <class... D>
Diagnostic first_failure(const D&... ds) noexcept {
  Diagnostic out;
  (void)((ds.ok() ? false : (out = ds, true)) || ...);
  return out;
}

namespace detail {

/// Checks that every element of a result is finite (overflow of valid inputs) and, for a
/// modulus, positive (underflow to zero).
template <class T>
Diagnostic check_result(const char* quantity, const T& x, bool positive = false) noexcept {
  Diagnostic d;
  all_elements(x, [&](long i, auto v) {
    if (std::isfinite(v) && (!positive || v > 0)) return true;
    d = Diagnostic{Status::overflow,
                   quantity,
                   static_cast<double>(v),
                   positive ? "a finite, positive value (the inputs are valid but the result "
                              "overflows or underflows)"
                            : "a finite value (the inputs are valid but the result overflows)",
                   nullptr,
                   0.0,
                   i};
    return false;
  });
  return d;
}

/// check_result for a modulus: finite and > 0.
template <class T>
Diagnostic check_modulus(const char* quantity, const T& x) noexcept {
  return check_result(quantity, x, true);
}

}  // namespace detail
}  // namespace gapstiff
