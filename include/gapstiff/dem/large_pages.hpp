/// @file
/// An allocator for the static probe's large work arrays (about 3 KB per body, tens of MB at paper
/// scale, allocated afresh by every probe). Blocks of 4 MiB and more are 2 MiB-aligned and, on
/// Linux, marked for transparent huge pages (madvise(MADV_HUGEPAGE); a no-op where THP is off), so
/// that touching them for the first time costs one page fault per 2 MiB instead of one per 4 KiB.
/// On this project's VM a 4 KiB fault costs about 13 us: first touching 57 MB took 0.18-0.20 s in
/// small pages and 0.007-0.085 s in huge pages, and at 20,000 bodies the faults were 40 % of a
/// static probe. Smaller blocks come from the aligned operator new as usual.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gapstiff::dem {

template <class T>
struct LargePageAllocator {
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t{2} << 20;
  static constexpr std::size_t threshold = std::size_t{4} << 20;

  LargePageAllocator() noexcept = default;
  template <class U>
  explicit LargePageAllocator(const LargePageAllocator<U>& /*other*/) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < threshold) return static_cast<T*>(::operator new(bytes, alignment()));
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = ::operator new(rounded, std::align_val_t(huge_page));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure leaves small pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < threshold)
      ::operator delete(p, alignment());
    else
      ::operator delete(p, std::align_val_t(huge_page));
  }
  template <class U>
  bool operator==(const LargePageAllocator<U>& /*other*/) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargePageAllocator<U>& /*other*/) const noexcept {
    return false;
  }

 private:
  static constexpr std::align_val_t alignment() noexcept {
    return std::align_val_t(alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__
                                ? alignof(T)
                                : __STDCPP_DEFAULT_NEW_ALIGNMENT__);
  }
};

/// std::vector in large pages (see LargePageAllocator).
template <class T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace gapstiff::dem
