// core::huge_page_alloc and its allocator: alignment, the path taken by size, memory that
// holds what is written to it, vector growth across the threshold, and the bad-size errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "asvnav/core/huge_pages.h"

namespace asvnav::core {
namespace {

std::uintptr_t addr(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p);
}

TEST(HugePages, SmallRequestsTakeOperatorNewAndLargeOnesAreAlignedToTwoMebibytes) {
  EXPECT_FALSE(huge_page_path(0));
  EXPECT_FALSE(huge_page_path(kHugePageMinBytes - 1));
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
  EXPECT_TRUE(huge_page_path(kHugePageMinBytes));
  EXPECT_TRUE(huge_page_path(3 * kHugePageBytes + 1));
#endif
  for (std::size_t bytes : {std::size_t{1}, std::size_t{4096}, kHugePageMinBytes,
                            kHugePageBytes - 8, kHugePageBytes + 8, 3 * kHugePageBytes + 1}) {
    void* p = huge_page_alloc(bytes);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(addr(p) % alignof(std::max_align_t), 0u) << bytes;
    if (huge_page_path(bytes)) {
      EXPECT_EQ(addr(p) % kHugePageBytes, 0u) << bytes;
    }
    // Every byte is writable and keeps its value (first, last, and one per 4 KiB page).
    auto* c = static_cast<unsigned char*>(p);
    for (std::size_t i = 0; i < bytes; i += 4096)
      c[i] = static_cast<unsigned char>(i / 4096 + 1);
    c[bytes - 1] = 0xA5;
    for (std::size_t i = 0; i + 1 < bytes; i += 4096)
      EXPECT_EQ(c[i], static_cast<unsigned char>(i / 4096 + 1)) << bytes << " at " << i;
    EXPECT_EQ(c[bytes - 1], 0xA5);
    huge_page_free(p, bytes);
  }
  huge_page_free(nullptr, kHugePageBytes); // no effect
}

TEST(HugePages, OverAlignedRequestsGetTheirAlignment) {
  for (std::size_t bytes : {std::size_t{64}, std::size_t{1} << 20}) {
    void* p = huge_page_alloc(bytes, 256);
    EXPECT_EQ(addr(p) % 256, 0u) << bytes;
    static_cast<char*>(p)[bytes - 1] = 1;
    huge_page_free(p, bytes, 256);
  }
}

TEST(HugePages, VectorGrowsAcrossTheThresholdAndKeepsItsValues) {
  HugePageVector<double> v;
  std::vector<double> ref;
  for (int i = 0; i < 300000; ++i) { // 2.4 MB: from operator new to two huge pages
    v.push_back(0.5 * i);
    ref.push_back(0.5 * i);
  }
  ASSERT_EQ(v.size(), ref.size());
  EXPECT_TRUE(std::equal(v.begin(), v.end(), ref.begin()));
  HugePageVector<double> w = v; // copies use the same allocator
  EXPECT_EQ(w, v);
  v.clear();
  v.shrink_to_fit();
  EXPECT_EQ(std::accumulate(w.begin(), w.end(), 0.0), std::accumulate(ref.begin(), ref.end(), 0.0));
}

TEST(HugePages, ArrayIsUninitialisedStorageOfItsSize) {
  HugePageArray<double> a(kHugePageBytes / sizeof(double) + 1);
  EXPECT_EQ(a.size(), kHugePageBytes / sizeof(double) + 1);
  for (std::size_t i = 0; i < a.size(); ++i)
    a.data()[i] = static_cast<double>(i);
  EXPECT_EQ(a.data()[a.size() - 1], static_cast<double>(a.size() - 1));
}

TEST(HugePages, ImpossibleSizesAreBadAllocNotACrash) {
  HugePageAllocator<double> al;
  EXPECT_THROW((void)al.allocate(static_cast<std::size_t>(-1) / 4), std::bad_array_new_length);
#if !defined(__SANITIZE_ADDRESS__) // AddressSanitizer reports such a request as an error itself
  EXPECT_THROW((void)huge_page_alloc(static_cast<std::size_t>(-1) / 2 - 4096), std::bad_alloc);
#endif
}

} // namespace
} // namespace asvnav::core
