/// @file
/// Element-wise evaluation over numpy arguments, for the module's array calls: numpy's
/// broadcasting, any strides, float64 or float32. Arguments contiguous along the innermost axis
/// are read in place (and a contiguous output written in place); the others are gathered block
/// by block into buffers on the stack. The GIL is released while the states are evaluated.
///
/// A refusal is the one the library gives for the flattened (C-order) broadcast states: the
/// element is named by its position in the flattened result, and an argument given as a scalar
/// is named without an index, as the library names a scalar.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <gapstiff/diagnostic.hpp>
#include <string>
#include <vector>

namespace gapstiff::python {

namespace py = pybind11;
using Index = py::ssize_t;

/// Block length of the library calls that take arrays held on the stack (Eigen arrays of at most
/// this many values).
inline constexpr Index block_length = 256;

/// Block length for arguments that are not read in place (gathered into buffers).
inline constexpr Index gather_length = 4096;

/// float32 or float64: the precision of a call's states.
enum class Precision { single, double_precision };

/// One input of an element-wise call: its name (as the library names the quantity) and value.
/// `fixed_double`: read as float64 whatever the call's precision (a mixture constant such as
/// psi_a, which the library holds as a double).
struct Input {
  const char* name;
  py::handle value;
  bool fixed_double = false;
};

/// True for a Python float or int (numbers that adapt to the arrays' precision).
inline bool is_python_number(py::handle h) {
  return PyFloat_Check(h.ptr()) || PyLong_Check(h.ptr());
}

/// The value of a Python float or int.
inline double number_value(py::handle h) {
  const double x = PyFloat_Check(h.ptr()) ? PyFloat_AS_DOUBLE(h.ptr()) : PyLong_AsDouble(h.ptr());
  if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  return x;
}

/// The argument as a numpy array (no copy of an array), refusing non-numeric dtypes by name.
inline py::array as_array(const char* name, py::handle h) {
  py::array a = py::array::ensure(h);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(std::string("gapstiff: ") + name + " must be a number or an array of " +
                         "numbers, not " + std::string(py::str(h.get_type().attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b') {
    throw py::type_error(std::string("gapstiff: ") + name + " has dtype " +
                         std::string(py::str(a.dtype())) +
                         "; allowed: real numbers (float64, float32, integers)");
  }
  return a;
}

/// float32 when every numpy argument that follows the precision (arrays and numpy scalars) is
/// float32 and there is at least one; float64 otherwise (Python numbers adapt).
template <std::size_t K>
Precision precision_of(const std::array<Input, K>& inputs) {
  bool single = false;
  for (const Input& in : inputs) {
    if (is_python_number(in.value)) continue;
    const py::array a = as_array(in.name, in.value);
    if (in.fixed_double) continue;
    const py::dtype dt = a.dtype();
    if (dt.kind() == 'f' && dt.itemsize() == 4) {
      single = true;
    } else {
      return Precision::double_precision;
    }
  }
  return single ? Precision::single : Precision::double_precision;
}

/// Start and end (std::chrono::steady_clock, ns: CLOCK_MONOTONIC, as Python's time.monotonic_ns)
/// of this thread's last evaluation with the GIL released.
struct KernelInterval {
  std::int64_t start = 0;
  std::int64_t end = 0;
};
inline KernelInterval& last_kernel_interval() {
  thread_local KernelInterval interval;
  return interval;
}

inline std::string shape_text(const std::vector<Index>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    s += std::to_string(shape[i]);
    if (shape.size() == 1 || i + 1 < shape.size()) s += shape.size() == 1 ? "," : ", ";
  }
  return s + ")";
}

/// K inputs broadcast together into M outputs of the call's scalar type Scalar.
template <class Scalar, std::size_t K, std::size_t M>
class Elementwise {
 public:
  static constexpr std::size_t operands = K + M;

  /// Converts the inputs (no copy of an array already of its dtype), broadcasts their shapes,
  /// and allocates the outputs (C order), or takes `out` (M = 1) after checking its dtype,
  /// shape and writability.
  Elementwise(const std::array<Input, K>& inputs, py::handle out = py::none()) {
    for (std::size_t k = 0; k < K; ++k) {
      names_[k] = inputs[k].name;
      if (inputs[k].fixed_double) {
        arrays_[k] = py::array_t<double, py::array::forcecast>::ensure(inputs[k].value);
      } else {
        arrays_[k] = py::array_t<Scalar, py::array::forcecast>::ensure(inputs[k].value);
      }
      if (!arrays_[k]) throw py::error_already_set();
      scalar_[k] = arrays_[k].ndim() == 0;
    }
    broadcast_shapes();
    if (!out.is_none()) {
      if constexpr (M != 1) throw py::type_error("gapstiff: out= is for calls with one result");
      take_out(out);
    } else {
      for (std::size_t j = 0; j < M; ++j) arrays_[K + j] = py::array_t<Scalar>(shape_);
    }
    unalias_inputs();
    layout();
  }

  /// The output j: an array of the broadcast shape, or its numpy scalar when the shape is ()
  /// and no `out` was given.
  [[nodiscard]] py::object result(std::size_t j = 0) const {
    const py::array& a = arrays_[K + j];
    if (shape_.empty() && !out_given_) return a[py::tuple()];
    return a;
  }

  /// True when input k has one value for every element (a number, or broadcast along every axis).
  [[nodiscard]] bool uniform(std::size_t k) const {
    for (const auto& st : steps_) {
      if (st[k] != 0) return false;
    }
    return true;
  }

  /// Evaluates chunk(in, out, n) over the broadcast elements, blocks in C order; chunk returns
  /// the library's diagnostic for its n elements (indices local to the chunk). `max_chunk`
  /// bounds the length of a chunk read in place. On a refusal the flattened states are
  /// evaluated once more in one chunk, so that the refusal is the library's for all of them.
  template <class Chunk>
  Diagnostic run(Chunk&& chunk, Index max_chunk) {
    Diagnostic d;
    {
      py::gil_scoped_release release;
      const std::int64_t start = now();
      d = evaluate(chunk, max_chunk);
      if (!d.ok()) d = name_refusal(chunk);
      last_kernel_interval() = KernelInterval{start, now()};
    }
    if (!d.ok() && d.index >= 0) {
      bool scalar = shape_.empty();
      for (std::size_t k = 0; k < K; ++k) {
        if (scalar_[k] && std::strcmp(d.quantity, names_[k]) == 0) scalar = true;
      }
      if (scalar) d.index = -1;
    }
    return d;
  }

 private:
  static std::int64_t now() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  void broadcast_shapes() {
    std::size_t ndim = 0;
    for (std::size_t k = 0; k < K; ++k) ndim = std::max(ndim, std::size_t(arrays_[k].ndim()));
    shape_.assign(ndim, 1);
    bool ok = true;
    for (std::size_t k = 0; k < K; ++k) {
      const auto nd = std::size_t(arrays_[k].ndim());
      for (std::size_t i = 0; i < nd; ++i) {
        const Index n = arrays_[k].shape(Index(i));
        Index& r = shape_[ndim - nd + i];
        if (n == r || n == 1) continue;
        if (r == 1) {
          r = n;
        } else {
          ok = false;
        }
      }
    }
    if (!ok) {
      std::string m = "gapstiff: the arguments' shapes do not broadcast together:";
      for (std::size_t k = 0; k < K; ++k) {
        std::vector<Index> s(arrays_[k].shape(), arrays_[k].shape() + arrays_[k].ndim());
        m += std::string(k ? ", " : " ") + names_[k] + " " + shape_text(s);
      }
      throw py::value_error(m);
    }
  }

  void take_out(py::handle out) {
    if (!py::isinstance<py::array>(out)) {
      throw py::type_error("gapstiff: out must be a numpy array");
    }
    py::array a = py::reinterpret_borrow<py::array>(out);
    if (!py::isinstance<py::array_t<Scalar>>(out)) {
      throw py::type_error("gapstiff: out has dtype " + std::string(py::str(a.dtype())) +
                           "; the result is " + std::string(py::str(py::dtype::of<Scalar>())));
    }
    std::vector<Index> s(a.shape(), a.shape() + a.ndim());
    if (s != shape_) {
      throw py::value_error("gapstiff: out has shape " + shape_text(s) +
                            "; the arguments broadcast to " + shape_text(shape_));
    }
    if (!a.writeable()) throw py::value_error("gapstiff: out is read-only");
    arrays_[K] = a;
    out_given_ = true;
  }

  /// An input whose memory overlaps the output's other than element for element is copied
  /// first (the output would overwrite states not yet read).
  void unalias_inputs() {
    if (!out_given_) return;
    const auto extent = [](const py::array& a) {
      const char* lo = static_cast<const char*>(a.data());
      const char* hi = lo;
      for (Index i = 0; i < a.ndim(); ++i) {
        if (a.shape(i) == 0) return std::pair{lo, lo};
        const Index step = (a.shape(i) - 1) * a.strides(i);
        (step < 0 ? lo : hi) += step;
      }
      return std::pair{lo, hi + a.itemsize()};
    };
    const auto [olo, ohi] = extent(arrays_[K]);
    for (std::size_t k = 0; k < K; ++k) {
      const auto [lo, hi] = extent(arrays_[k]);
      if (hi <= olo || ohi <= lo) continue;
      const py::array& o = arrays_[K];
      const py::array& a = arrays_[k];
      bool same = a.data() == o.data() && a.ndim() == o.ndim() && a.itemsize() == o.itemsize();
      for (Index i = 0; same && i < a.ndim(); ++i) same = a.strides(i) == o.strides(i);
      if (!same) arrays_[k] = py::array(arrays_[k].attr("copy")());
    }
  }

  /// Strides of every operand over the broadcast shape (0 where broadcast), with unit axes
  /// dropped and axes merged where every operand steps through them as through one.
  void layout() {
    const std::size_t ndim = shape_.size();
    size_ = 1;
    for (const Index n : shape_) size_ *= n;
    std::vector<Index> dims;
    std::vector<std::array<Index, operands>> steps;
    for (std::size_t i = 0; i < ndim; ++i) {
      if (shape_[i] == 1) continue;
      std::array<Index, operands> st{};
      for (std::size_t k = 0; k < operands; ++k) {
        const py::array& a = arrays_[k];
        const auto nd = std::size_t(a.ndim());
        const std::size_t first = ndim - nd;
        st[k] = (i < first || a.shape(Index(i - first)) == 1) ? 0 : a.strides(Index(i - first));
      }
      bool merge = !dims.empty();
      for (std::size_t k = 0; merge && k < operands; ++k) {
        merge = steps.back()[k] == st[k] * shape_[i];
      }
      if (merge) {
        dims.back() *= shape_[i];
        steps.back() = st;
      } else {
        dims.push_back(shape_[i]);
        steps.push_back(st);
      }
    }
    if (dims.empty()) {
      dims.push_back(1);
      steps.push_back({});
    }
    dims_ = dims;
    steps_ = steps;
    for (std::size_t k = 0; k < operands; ++k) {
      item_[k] = arrays_[k].itemsize();
      base_[k] = static_cast<char*>(const_cast<void*>(arrays_[k].data()));
    }
  }

  /// Calls visit(flat, bases, length) for every run along the innermost axis, in C order.
  template <class Visit>
  bool for_each_run(Visit&& visit) const {
    if (size_ == 0) return true;
    const std::size_t nd = dims_.size();
    std::vector<Index> counter(nd, 0);
    std::array<char*, operands> at = base_;
    const Index length = dims_.back();
    for (Index flat = 0; flat < size_; flat += length) {
      if (!visit(flat, at, length)) return false;
      // next position of the outer axes (odometer)
      for (std::size_t i = nd - 1; i-- > 0;) {
        if (++counter[i] < dims_[i]) {
          for (std::size_t k = 0; k < operands; ++k) at[k] += steps_[i][k];
          break;
        }
        for (std::size_t k = 0; k < operands; ++k) at[k] -= steps_[i][k] * (dims_[i] - 1);
        counter[i] = 0;
      }
    }
    return true;
  }

  /// Copies n values of `item` bytes, `step` bytes apart from p, into a contiguous buffer.
  static void gather(const char* p, Index step, Index item, Index n, char* buffer) {
    if (item == 8) {
      copy_strided<std::uint64_t>(p, step, n, buffer, 8);
    } else {
      copy_strided<std::uint32_t>(p, step, n, buffer, 4);
    }
  }

  /// Copies n values from a contiguous buffer to q, `step` bytes apart.
  static void scatter(const char* buffer, Index item, Index n, char* q, Index step) {
    if (item == 8) {
      copy_strided<std::uint64_t>(buffer, 8, n, q, step);
    } else {
      copy_strided<std::uint32_t>(buffer, 4, n, q, step);
    }
  }

  template <class Word>
  static void copy_strided(const char* from, Index from_step, Index n, char* to, Index to_step) {
    if (from_step == 0) {
      Word w;
      std::memcpy(&w, from, sizeof w);
      for (Index i = 0; i < n; ++i) std::memcpy(to + i * to_step, &w, sizeof w);
      return;
    }
    for (Index i = 0; i < n; ++i) {
      Word w;
      std::memcpy(&w, from + i * from_step, sizeof w);
      std::memcpy(to + i * to_step, &w, sizeof w);
    }
  }

  template <class Chunk>
  Diagnostic evaluate(Chunk& chunk, Index max_chunk) {
    std::array<const void*, K> in{};
    std::array<void*, M> out{};
    // no elements: the constants are still checked
    if (size_ == 0) return chunk(in, out, 0);
    const Index length = dims_.back();
    bool all_direct = true;
    for (std::size_t k = 0; k < operands; ++k) {
      all_direct = all_direct && steps_.back()[k] == item_[k] && aligned(k);
    }
    const Index chunk_length = std::max<Index>(
        1, all_direct ? std::min(max_chunk, length) : std::min({max_chunk, length, gather_length}));
    // buffers for the operands that are not read or written in place, sized to the work
    std::vector<std::uint64_t> storage;
    std::array<char*, operands> buffer{};
    std::array<const char*, operands> filled_from{};  // a constant operand's buffer holds it
    if (!all_direct) {
      storage.resize(operands * std::size_t(chunk_length));
      for (std::size_t k = 0; k < operands; ++k) {
        buffer[k] = reinterpret_cast<char*>(storage.data() + k * std::size_t(chunk_length));
      }
    }
    Diagnostic failure;
    for_each_run([&](Index flat, const std::array<char*, operands>& at, Index run) {
      for (Index j = 0; j < run; j += chunk_length) {
        const Index n = std::min(chunk_length, run - j);
        for (std::size_t k = 0; k < operands; ++k) {
          const Index step = steps_.back()[k];
          char* p = at[k] + j * step;
          const bool here = (n == 1 || step == item_[k]) && aligned(k);
          if (k >= K) {
            out[k - K] = here ? static_cast<void*>(p) : static_cast<void*>(buffer[k]);
          } else if (here) {
            in[k] = p;
          } else {
            if (step != 0 || filled_from[k] != p) gather(p, step, item_[k], n, buffer[k]);
            filled_from[k] = step == 0 && n == chunk_length ? p : nullptr;
            in[k] = buffer[k];
          }
        }
        Diagnostic d = chunk(in, out, n);
        if (!d.ok()) {
          if (d.index >= 0) d.index += flat + j;
          failure = d;
          return false;
        }
        for (std::size_t k = K; k < operands; ++k) {
          if (out[k - K] == buffer[k]) {
            scatter(buffer[k], item_[k], n, at[k] + j * steps_.back()[k], steps_.back()[k]);
          }
        }
      }
      return true;
    });
    return failure;
  }

  /// True when every element of operand k is aligned for its type.
  [[nodiscard]] bool aligned(std::size_t k) const {
    bool ok = reinterpret_cast<std::uintptr_t>(base_[k]) % std::uintptr_t(item_[k]) == 0;
    for (const auto& st : steps_) ok = ok && st[k] % item_[k] == 0;
    return ok;
  }

  /// The refusal the library gives for all the flattened states at once.
  template <class Chunk>
  Diagnostic name_refusal(Chunk& chunk) const {
    std::array<std::vector<char>, operands> flat;
    for (std::size_t k = 0; k < operands; ++k) {
      flat[k].resize(std::size_t(std::max<Index>(size_, 1) * item_[k]));
    }
    for_each_run([&](Index at_flat, const std::array<char*, operands>& at, Index length) {
      for (std::size_t k = 0; k < K; ++k) {
        gather(at[k], steps_.back()[k], item_[k], length, flat[k].data() + at_flat * item_[k]);
      }
      return true;
    });
    std::array<const void*, K> in{};
    std::array<void*, M> out{};
    for (std::size_t k = 0; k < K; ++k) in[k] = flat[k].data();
    for (std::size_t j = 0; j < M; ++j) out[j] = flat[K + j].data();
    return chunk(in, out, size_);
  }

  std::array<py::array, operands> arrays_;
  std::array<const char*, K> names_{};
  std::array<bool, K> scalar_{};
  bool out_given_ = false;
  std::vector<Index> shape_;
  Index size_ = 0;
  std::vector<Index> dims_;
  std::vector<std::array<Index, operands>> steps_;
  std::array<Index, operands> item_{};
  std::array<char*, operands> base_{};
};

}  // namespace gapstiff::python
