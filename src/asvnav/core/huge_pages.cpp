#include "asvnav/core/huge_pages.h"

#include <cstdint>

#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
#include <sys/mman.h>
#if defined(MADV_HUGEPAGE)
#define ASVNAV_HUGE_PAGES 1
#endif
#endif

namespace asvnav::core {

namespace {

[[maybe_unused]] std::size_t round_up(std::size_t bytes) {
  return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

} // namespace

bool huge_page_path(std::size_t bytes) noexcept {
#if defined(ASVNAV_HUGE_PAGES)
  return bytes >= kHugePageMinBytes && bytes <= static_cast<std::size_t>(-1) / 2;
#else
  (void)bytes;
  return false;
#endif
}

void* huge_page_alloc(std::size_t bytes, std::size_t align) {
#if defined(ASVNAV_HUGE_PAGES)
  if (huge_page_path(bytes) && align <= kHugePageBytes) {
    // Map one huge page more than needed, keep the 2 MiB-aligned part (THP maps only aligned
    // 2 MiB ranges) and give back the rest.
    const std::size_t len = round_up(bytes);
    void* m = mmap(nullptr, len + kHugePageBytes, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED)
      throw std::bad_alloc();
    const auto a = reinterpret_cast<std::uintptr_t>(m);
    const std::uintptr_t p = (a + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    if (p > a)
      munmap(m, p - a);
    const std::uintptr_t end = a + len + kHugePageBytes;
    if (end > p + len)
      munmap(reinterpret_cast<void*>(p + len), end - (p + len));
    // A hint: where the kernel has no huge page to give, the range keeps 4 KiB pages.
    (void)madvise(reinterpret_cast<void*>(p), len, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(p);
  }
#endif
  if (align > alignof(std::max_align_t))
    return ::operator new(bytes, std::align_val_t(align));
  return ::operator new(bytes);
}

void huge_page_free(void* p, std::size_t bytes, std::size_t align) noexcept {
  if (p == nullptr)
    return;
#if defined(ASVNAV_HUGE_PAGES)
  if (huge_page_path(bytes) && align <= kHugePageBytes) {
    munmap(p, round_up(bytes));
    return;
  }
#endif
  (void)bytes; // not sized: clang without -fsized-deallocation has no sized operator delete
  if (align > alignof(std::max_align_t))
    ::operator delete(p, std::align_val_t(align));
  else
    ::operator delete(p);
}

} // namespace asvnav::core
