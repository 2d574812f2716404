#pragma once
// Memory for large buffers that a run writes once and then reuses, in the kernel's transparent
// huge pages (2 MiB) where it offers them (Linux with THP in "madvise" or "always" mode, the
// Debian default being "madvise"). The first write to fresh memory costs a page fault per page:
// on this project's virtual machine about 9 us per 4 KiB page (2.4 ms per MB), against about
// 0.07 ms per MB in 2 MiB pages (docs/filter.md, Performance). Requests under
// kHugePageMinBytes, sanitizer builds (so that AddressSanitizer keeps its checks) and other
// systems take operator new. Without THP the hint does nothing and the pages are 4 KiB.
#include <cstddef>
#include <new>
#include <type_traits>
#include <vector>

namespace asvnav::core {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
/// Smaller requests come from operator new: a huge page is zeroed whole on its first touch.
inline constexpr std::size_t kHugePageMinBytes = std::size_t{256} << 10;

/// `bytes` of uninitialised memory, aligned to `align` (at least; huge-page memory is aligned to
/// 2 MiB). Throws std::bad_alloc. Release with huge_page_free and the same `bytes` and `align`.
void* huge_page_alloc(std::size_t bytes, std::size_t align = alignof(std::max_align_t));
void huge_page_free(void* p, std::size_t bytes,
                    std::size_t align = alignof(std::max_align_t)) noexcept;
/// Whether a request of `bytes` is served by the huge-page path (mapped on its own and
/// advised) on this build and system.
bool huge_page_path(std::size_t bytes) noexcept;

/// A standard allocator over huge_page_alloc, for std::vector and the like.
template <class T> struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T))
      throw std::bad_array_new_length();
    return static_cast<T*>(huge_page_alloc(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { huge_page_free(p, n * sizeof(T), alignof(T)); }
  template <class U> bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

template <class T> using HugePageVector = std::vector<T, HugePageAllocator<T>>;

/// n uninitialised T from huge_page_alloc, released on destruction (for trivial T that the
/// user writes before reading: no zeroing pass touches the pages ahead of their use).
template <class T> class HugePageArray {
  static_assert(std::is_trivially_default_constructible_v<T> &&
                std::is_trivially_destructible_v<T>);

public:
  explicit HugePageArray(std::size_t n) : p_(HugePageAllocator<T>().allocate(n)), n_(n) {}
  ~HugePageArray() { HugePageAllocator<T>().deallocate(p_, n_); }
  HugePageArray(const HugePageArray&) = delete;
  HugePageArray& operator=(const HugePageArray&) = delete;
  T* data() noexcept { return p_; }
  const T* data() const noexcept { return p_; }
  std::size_t size() const noexcept { return n_; }

private:
  T* p_;
  std::size_t n_;
};

} // namespace asvnav::core
