// io::to_chars_g9 against the library it replaces on the hot path: its text must be exactly
// std::to_chars(general, 9)'s (and so printf's "%.9g"), for random bit patterns, every decade
// of the fast path, values next to powers of ten and rounding ties, and the special values.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "asvnav/core/error.h"
#include "asvnav/io/csv_writer.h"
#include "asvnav/io/format_g9.h"

using asvnav::io::to_chars_g9;

namespace {

std::string ours(double v) {
  char b[64];
  const auto r = to_chars_g9(b, b + sizeof b, v);
  EXPECT_EQ(r.ec, std::errc{});
  return {b, r.ptr};
}

std::string library(double v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 9);
  return {b, r.ptr};
}

// Counts mismatches and reports the first few.
struct Checker {
  long n = 0, bad = 0;
  void operator()(double v) {
    ++n;
    const std::string a = ours(v), b = library(v);
    if (a != b && ++bad <= 5)
      ADD_FAILURE() << "value " << std::hexfloat << v << ": ours '" << a << "', library '" << b
                    << "'";
  }
};

} // namespace

TEST(FormatG9, MatchesPrintfOnFixedExamples) {
  // printf's %.9g is the specification; these cover both notations, the switch points at
  // exponents -5/-4 and 8/9, trailing zeros, rounding up into the next decade, and signs.
  const std::vector<double> v = {1.0,
                                 -1.0,
                                 0.5,
                                 0.1,
                                 1e-4,
                                 1e-5,
                                 9.99999999e-5,
                                 123456789.0,
                                 1e9,
                                 999999999.4,
                                 999999999.6,
                                 1234567890.0,
                                 0.000123456789,
                                 -3.14159265358979,
                                 2.5e-13,
                                 6.02214076e14,
                                 100.0,
                                 1e8,
                                 0.30102999566};
  for (double x : v) {
    char p[64];
    std::snprintf(p, sizeof p, "%.9g", x);
    EXPECT_EQ(ours(x), std::string(p)) << std::hexfloat << x;
  }
}

TEST(FormatG9, MatchesTheLibraryOnRandomBitPatterns) {
  std::mt19937_64 g(20261217);
  Checker c;
  for (int i = 0; i < 500'000; ++i) {
    const std::uint64_t bits = g();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    c(v);
  }
  EXPECT_EQ(c.bad, 0) << "of " << c.n;
}

TEST(FormatG9, MatchesTheLibraryInEveryDecadeOfTheFastPath) {
  // Log-uniform over 1e-15 .. 1e17: the fast path's range (1e-13 .. 1e15) and both edges.
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> ex(-15.0, 17.0);
  Checker c;
  for (int i = 0; i < 500'000; ++i) {
    const double v = std::pow(10.0, ex(g));
    c(v);
    c(-v);
  }
  EXPECT_EQ(c.bad, 0) << "of " << c.n;
}

// Numbers of 1 to 9 significant digits in every decade of the fast path and past its edges:
// every count of trailing zeros that %g drops, with the point before, inside and after the
// digits, and in scientific notation.
TEST(FormatG9, MatchesTheLibraryOnShortDecimalsInEveryDecade) {
  std::mt19937_64 g(11);
  Checker c;
  for (int k = -16; k <= 17; ++k)
    for (int digits = 1; digits <= 9; ++digits) {
      const auto lo = static_cast<std::int64_t>(std::pow(10.0, digits - 1));
      std::uniform_int_distribution<std::int64_t> m(lo, 10 * lo - 1);
      for (int i = 0; i < 200; ++i) {
        const double v = static_cast<double>(m(g)) * std::pow(10.0, k - digits + 1);
        c(v);
        c(-v);
      }
    }
  EXPECT_EQ(c.bad, 0) << "of " << c.n;
}

TEST(FormatG9, MatchesTheLibraryNextToPowersOfTenAndRoundingTies) {
  Checker c;
  for (int k = -16; k <= 17; ++k) {
    const double p = std::pow(10.0, k);
    double lo = p, hi = p;
    for (int j = 0; j < 64; ++j) { // the doubles on either side of 10^k
      lo = std::nextafter(lo, 0.0);
      hi = std::nextafter(hi, 2.0 * hi);
      c(lo);
      c(hi);
    }
    for (int j = -200; j <= 200; ++j) // ties and near-ties in the 9th and 10th digits
      c(p * (1.0 + j * 5e-10));
  }
  // Nine-digit integers plus one half: exact ties of the 10th significant digit at scale 1, and
  // exact values with long expansions when scaled by other powers of two; with their neighbours.
  std::mt19937_64 g(3);
  std::uniform_int_distribution<std::int64_t> m(100'000'000, 999'999'999);
  for (int i = 0; i < 200'000; ++i) {
    const double t = std::ldexp(static_cast<double>(m(g)) + 0.5, static_cast<int>(i % 81) - 60);
    c(t);
    c(std::nextafter(t, 0.0));
    c(std::nextafter(t, 2.0 * t));
  }
  EXPECT_EQ(c.bad, 0) << "of " << c.n;
}

TEST(FormatG9, SpecialValuesAndSmallBuffers) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double v :
       {0.0, -0.0, inf, -inf, nan, -nan, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308})
    EXPECT_EQ(ours(v), library(v));
  // A buffer too small for the text: the library's error, nothing written past its end.
  char b[8];
  std::memset(b, 'x', sizeof b);
  const auto r = to_chars_g9(b, b + 4, 0.000123456789);
  EXPECT_EQ(r.ec, std::errc::value_too_large);
  EXPECT_EQ(b[4], 'x');
}

TEST(FormatG9, CsvWriterRowsUseIt) {
  const std::string path = ::testing::TempDir() + "format_g9_test.csv";
  {
    asvnav::io::CsvWriter w(path, {"a", "b", "c"});
    const double row[3] = {0.1, -2.5e-7, 123456789012.0};
    w.row(row, 3);
    w.row(std::vector<double>{1.0, std::nan(""), 1e300});
    EXPECT_THROW(w.row(std::vector<double>{1.0}), asvnav::Error);
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  char text[256] = {};
  const std::size_t n = std::fread(text, 1, sizeof text - 1, f);
  std::fclose(f);
  EXPECT_EQ(std::string(text, n), "a,b,c\n0.1,-2.5e-07,1.23456789e+11\n1,nan,1e+300\n");
}
