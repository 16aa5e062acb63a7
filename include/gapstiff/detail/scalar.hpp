/// @file
/// Scalar-type plumbing shared by the model headers: the plain value of a scalar (the scalar part
/// of a ceres::Jet, without including Ceres), element-wise visiting of Eigen arrays, and the
/// element type of an argument. Internal: not part of the public API.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <type_traits>
#include <utility>

namespace gapstiff::detail {

/// True for types shaped like ceres::Jet (a scalar part `a` and a derivative part `v`).
template <class T, class = void>
struct is_jet_like : std::false_type {};
template <class T>
struct is_jet_like<
    T, std::void_t<decltype(std::declval<const T&>().a), decltype(std::declval<const T&>().v)>>
    : std::true_type {};

/// True for Eigen arrays and array expressions (vectorised evaluation over many states).
template <class T>
struct is_eigen_array : std::is_base_of<Eigen::ArrayBase<T>, T> {};
template <class T>
inline constexpr bool is_eigen_array_v = is_eigen_array<T>::value;

/// The floating-point type underneath T: T itself for float/double/long double, the scalar of a
/// Jet, the element scalar of an Eigen array.
template <class T, class = void>
struct base_scalar {
  using type = T;
};
template <class T>
struct base_scalar<T, std::enable_if_t<is_eigen_array_v<T>>> {
  using type = typename base_scalar<typename T::Scalar>::type;
};
template <class T>
struct base_scalar<T, std::enable_if_t<is_jet_like<T>::value>> {
  using type = typename base_scalar<std::decay_t<decltype(std::declval<const T&>().a)>>::type;
};
template <class T>
using base_scalar_t = typename base_scalar<T>::type;

/// The type in which mixture constants (double) are combined for a state of type T: long double
/// when T is long double (so a long double evaluation is a true reference), double otherwise.
template <class T>
using mixture_real_t =
    std::conditional_t<std::is_same_v<base_scalar_t<T>, long double>, long double, double>;

/// The element type of T: T::Scalar for an Eigen array, T otherwise.
template <class T, class = void>
struct element {
  using type = T;
};
template <class T>
struct element<T, std::enable_if_t<is_eigen_array_v<T>>> {
  using type = typename T::Scalar;
};
template <class T>
using element_t = typename element<T>::type;

/// The type that holds a value of T: T itself, or the plain array of an Eigen map or expression.
template <class T, class = void>
struct plain {
  using type = T;
};
template <class T>
struct plain<T, std::enable_if_t<is_eigen_array_v<T>>> {
  using type = typename T::PlainObject;
};
template <class T>
using plain_t = typename plain<T>::type;

/// The plain value of a scalar, for validity checks and messages: the value itself for
/// floating-point types (long double stays long double, float widens to double), the scalar part
/// for a Jet (nested Jets too). Checks run in double unless the scalar is long double.
template <class T>
mixture_real_t<T> scalar_part(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<mixture_real_t<T>>(x);
  } else if constexpr (is_jet_like<T>::value) {
    return scalar_part(x.a);
  } else {
    static_assert(std::is_floating_point_v<T> || is_jet_like<T>::value,
                  "gapstiff: unsupported scalar type (use float, double, long double, ceres::Jet "
                  "or an Eigen array of those)");
    return 0.0;
  }
}

/// Calls f(index, value) for every element of x: once with index -1 for a scalar, for every
/// coefficient of an Eigen array. Stops at the first call that returns false; returns whether
/// every call returned true.
template <class T, class F>
bool all_elements(const T& x, F&& f) {
  if constexpr (is_eigen_array_v<T>) {
    const auto& a = x.derived();
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      if (!f(static_cast<long>(i), scalar_part(a.coeff(i)))) return false;
    }
    return true;
  } else {
    return f(-1L, scalar_part(x));
  }
}

/// A value of the same shape as x with every element equal to one.
template <class T>
T ones_like(const T& x) {
  if constexpr (is_eigen_array_v<T>) {
    return T::Ones(x.rows(), x.cols());
  } else {
    (void)x;
    return T(1);
  }
}

/// Refuses integer arguments at compile time (integer division would silently truncate).
template <class... T>
inline constexpr bool no_integers_v = (!std::is_integral_v<T> && ...);

}  // namespace gapstiff::detail
