/// @file
/// An allocator for the static probe's large work arrays (about 3 KB per body, tens of MB at paper
/// scale, allocated afresh by every probe). Blocks of 4 MiB and more are 2 MiB-aligned and, on
/// Linux, marked for transparent huge pages (madvise(MADV_HUGEPAGE); a no-op where THP is off), so
/// that touching them for the first time costs one page fault per 2 MiB instead of one per 4 KiB.
/// On this project's VM a 4 KiB fault costs about 13 us: first touching 57 MB took 0.18-0.20 s in
/// small pages and 0.007-0.085 s in huge pages, and at 20,000 bodies the faults were 40 % of a
/// static probe. Smaller blocks come from the aligned operator new as usual.
///
/// Freed large blocks are kept for the next allocation of about the same size (up to
/// `large_block_cache_limit` bytes in all, released by release_large_blocks()): a fresh huge page
/// is zeroed by the kernel when first touched, and at 20,000 bodies that zeroing (about 120 MB per
/// probe) was 15 % of a static probe called again and again, as gapstiff-dem-series does.
#pragma once

#include <cstddef>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gapstiff::dem {

/// The most bytes of freed large blocks kept for reuse.
inline constexpr std::size_t large_block_cache_limit = std::size_t{512} << 20;

namespace large_pages_detail {
inline constexpr std::align_val_t huge_page_alignment{std::size_t{2} << 20};

/// Freed large blocks (pointer, usable bytes), for reuse; never destroyed, so that vectors freed
/// during static destruction still find it (its blocks stay reachable, not leaks).
class BlockCache {
 public:
  static BlockCache& instance() {
    static auto* cache = new BlockCache;  // deliberately never deleted (see above)
    return *cache;
  }
  /// A kept block of at least `bytes` and at most 1.5x that, or nullptr.
  void* take(std::size_t bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t best = blocks_.size();
    for (std::size_t i = 0; i < blocks_.size(); ++i)
      if (blocks_[i].second >= bytes && blocks_[i].second <= bytes + bytes / 2 &&
          (best == blocks_.size() || blocks_[i].second < blocks_[best].second))
        best = i;
    if (best == blocks_.size()) return nullptr;
    const auto block = blocks_[best];
    blocks_[best] = blocks_.back();
    blocks_.pop_back();
    kept_ -= block.second;
    return block.first;
  }
  /// Keeps the block if the limit allows, else frees it.
  void give(void* p, std::size_t bytes) noexcept {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (kept_ + bytes <= large_block_cache_limit) {
        try {
          blocks_.emplace_back(p, bytes);
          kept_ += bytes;
          return;
        } catch (...) {  // no room to remember it: free it
        }
      }
    }
    ::operator delete(p, huge_page_alignment);
  }
  [[nodiscard]] std::size_t kept_bytes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return kept_;
  }
  void release() noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& block : blocks_) ::operator delete(block.first, huge_page_alignment);
    blocks_.clear();
    kept_ = 0;
  }

 private:
  BlockCache() = default;
  std::mutex mutex_;
  std::vector<std::pair<void*, std::size_t>> blocks_;
  std::size_t kept_ = 0;
};
}  // namespace large_pages_detail

/// Returns the freed large blocks kept for reuse to the system.
inline void release_large_blocks() noexcept {
  large_pages_detail::BlockCache::instance().release();
}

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
    const std::size_t rounded = rounded_bytes(bytes);
    if (void* kept = large_pages_detail::BlockCache::instance().take(rounded))
      return static_cast<T*>(kept);
    void* p = ::operator new(rounded, large_pages_detail::huge_page_alignment);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure leaves small pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < threshold)
      ::operator delete(p, alignment());
    else
      large_pages_detail::BlockCache::instance().give(p, rounded_bytes(n * sizeof(T)));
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
  static constexpr std::size_t rounded_bytes(std::size_t bytes) noexcept {
    return (bytes + huge_page - 1) / huge_page * huge_page;
  }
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
