/// @file
/// Three natural logarithms of packets of doubles that share one division, for the array kernel
/// of Eq. (17). Internal: not part of the public API.
///
/// ln x = k ln 2 + ln m with m in [1/sqrt 2, sqrt 2), and ln m = 2 atanh(f) = 2f + f s Q(s),
/// f = (m - 1) / (m + 1), s = f^2 <= (3 - 2 sqrt 2)^2. The three reciprocals 1 / (m_i + 1) come
/// from one division, 1 / ((m_1 + 1)(m_2 + 1)(m_3 + 1)), times the other two factors; that is
/// where the time goes in Eigen's plog, which divides once per logarithm (and handles zero,
/// negative, denormal and infinite arguments each time: the caller here checks its arguments
/// once, for all three). Q is a degree-6 Chebyshev fit of (2 atanh(f) / f - 2) / s on
/// [0, (3 - 2 sqrt 2)^2], made in 50-digit arithmetic (mpmath.chebyfit) and rounded to double:
/// its own error is below 0.05 ulp of ln m. Each f carries about 2 ulps from the shared
/// reciprocal, which is at most 2 ulps of |ln m| <= 0.35, i.e. under one ulp of 1 in absolute
/// terms, the error that G = exp(sum) sees.
#pragma once

#include <Eigen/Core>

namespace gapstiff::detail::packet {

/// m in [1/sqrt 2, sqrt 2) and k (as a double) with x = m 2^k, for a positive normal x.
template <class Packet>
EIGEN_STRONG_INLINE Packet split_exponent(const Packet& x, Packet& k) {
  using namespace Eigen::internal;
  const Packet one = pset1<Packet>(1.0);
  const Packet mantissa_bits = pset1frombits<Packet>(Eigen::numext::uint64_t{0x000FFFFFFFFFFFFFu});
  Packet m = por(pand(x, mantissa_bits), one);  // in [1, 2)
  k = psub(pfrexp_generic_get_biased_exponent(x), pset1<Packet>(1023.0));
  const Packet above = pcmp_lt(pset1<Packet>(1.4142135623730951), m);
  m = pselect(above, pmul(m, pset1<Packet>(0.5)), m);
  k = padd(k, pand(above, one));
  return m;
}

/// k ln 2 + 2 atanh(f), ln 2 split so that k ln2_hi is exact (|k| < 2^11).
template <class Packet>
EIGEN_STRONG_INLINE Packet log_from_atanh(const Packet& k, const Packet& f) {
  using namespace Eigen::internal;
  const Packet s = pmul(f, f);
  Packet q = pset1<Packet>(0.14616449685043406);
  q = pmadd(q, s, pset1<Packet>(0.15331721600556042));
  q = pmadd(q, s, pset1<Packet>(0.18182889125261723));
  q = pmadd(q, s, pset1<Packet>(0.22222211134795081));
  q = pmadd(q, s, pset1<Packet>(0.28571428625975487));
  q = pmadd(q, s, pset1<Packet>(0.39999999999899505));
  q = pmadd(q, s, pset1<Packet>(0.66666666666666696));
  const Packet ln2_hi = pset1<Packet>(6.93147180369123816490e-01);  // 0x3FE62E42FEE00000
  const Packet ln2_lo = pset1<Packet>(1.90821492927058770002e-10);  // ln 2 - ln2_hi
  const Packet high = pmadd(k, ln2_hi, padd(f, f));
  const Packet low = pmadd(k, ln2_lo, pmul(pmul(f, s), q));
  return padd(high, low);
}

/// ln x1, ln x2, ln x3 for arguments the caller has checked to be positive and finite (those
/// below the smallest normal are taken as it, like Eigen's plog does).
template <class Packet>
EIGEN_STRONG_INLINE void log3(const Packet& x1, const Packet& x2, const Packet& x3, Packet& ln1,
                              Packet& ln2, Packet& ln3) {
  using namespace Eigen::internal;
  const Packet one = pset1<Packet>(1.0);
  const Packet smallest_normal = pset1<Packet>(2.2250738585072014e-308);
  Packet k1;
  Packet k2;
  Packet k3;
  const Packet m1 = split_exponent(pmax(x1, smallest_normal), k1);
  const Packet m2 = split_exponent(pmax(x2, smallest_normal), k2);
  const Packet m3 = split_exponent(pmax(x3, smallest_normal), k3);
  const Packet d1 = padd(m1, one);
  const Packet d2 = padd(m2, one);
  const Packet d3 = padd(m3, one);
  const Packet d12 = pmul(d1, d2);
  const Packet r = pdiv(one, pmul(d12, d3));  // the one division
  const Packet r_d3 = pmul(r, d3);
  // m - 1 is exact (Sterbenz), so each f carries the reciprocal's rounding only.
  ln1 = log_from_atanh(k1, pmul(psub(m1, one), pmul(r_d3, d2)));
  ln2 = log_from_atanh(k2, pmul(psub(m2, one), pmul(r_d3, d1)));
  ln3 = log_from_atanh(k3, pmul(psub(m3, one), pmul(r, d12)));
}

}  // namespace gapstiff::detail::packet
