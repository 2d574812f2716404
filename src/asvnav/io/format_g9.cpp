#include "asvnav/io/format_g9.h"

#include <bit>
#include <cmath>
#include <cstdint>

namespace asvnav::io {
namespace {

// Powers of ten that doubles hold exactly.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

constexpr char kDigits2[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// a * 10^k with one rounding: 10^|k| is exact for |k| <= 22.
double scale(double a, int k) {
  return k >= 0 ? a * kPow10[k] : a / kPow10[-k];
}

} // namespace

std::to_chars_result to_chars_g9(char* first, char* last, double v) {
  const double a = std::fabs(v);
  // The fast path covers magnitudes whose scaling to nine digits needs one exact power of ten;
  // zero, NaN, infinities and the rest take the library's path.
  if (!(a >= 1e-13 && a < 1e15) || last - first < 16)
    return std::to_chars(first, last, v, std::chars_format::general, 9);
  // The decimal exponent: floor(e2 log10 2) is the true one or one less.
  const int e2 = static_cast<int>((std::bit_cast<std::uint64_t>(a) >> 52) & 0x7ff) - 1023;
  int e = (e2 * 78913) >> 18; // 78913 / 2^18 = log10(2) to 6e-7; exact for |e2| < 1650
  double s = scale(a, 8 - e);
  if (s >= 1e9) {
    ++e;
    s = scale(a, 8 - e);
  }
  // s carries a relative error of at most 2^-53 (below 1.2e-7 in absolute terms): away from a
  // rounding tie, rounding s gives the digits of the exact value. Near one, the library decides,
  // and also for an s just below 10^8 that rounds to fewer than nine digits.
  const auto fl = static_cast<double>(static_cast<std::int64_t>(s)); // floor: s > 0
  if (std::fabs(s - fl - 0.5) < 1e-6)
    return std::to_chars(first, last, v, std::chars_format::general, 9);
  auto m = static_cast<std::uint32_t>(s - fl > 0.5 ? fl + 1 : fl);
  if (m >= 1000000000u) { // rounded up to the next power of ten
    m = 100000000u;
    ++e;
  } else if (m < 100000000u) {
    return std::to_chars(first, last, v, std::chars_format::general, 9);
  }
  char d[9];
  for (int i = 7; i >= 1; i -= 2) {
    const std::uint32_t r = m % 100;
    m /= 100;
    d[i] = kDigits2[2 * r];
    d[i + 1] = kDigits2[2 * r + 1];
  }
  d[0] = static_cast<char>('0' + m);
  int nd = 9;
  while (d[nd - 1] == '0')
    --nd;
  char* p = first;
  if (v < 0)
    *p++ = '-';
  if (e < -4 || e >= 9) { // printf's %g: scientific notation, exponent of two digits at least
    *p++ = d[0];
    if (nd > 1) {
      *p++ = '.';
      for (int i = 1; i < nd; ++i)
        *p++ = d[i];
    }
    *p++ = 'e';
    *p++ = e < 0 ? '-' : '+';
    const int ae = e < 0 ? -e : e;
    *p++ = static_cast<char>('0' + ae / 10);
    *p++ = static_cast<char>('0' + ae % 10);
  } else if (e >= 0) {
    for (int i = 0; i <= e; ++i)
      *p++ = d[i];
    if (nd > e + 1) {
      *p++ = '.';
      for (int i = e + 1; i < nd; ++i)
        *p++ = d[i];
    }
  } else {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -e - 1; ++i)
      *p++ = '0';
    for (int i = 0; i < nd; ++i)
      *p++ = d[i];
  }
  return {p, std::errc{}};
}

} // namespace asvnav::io
