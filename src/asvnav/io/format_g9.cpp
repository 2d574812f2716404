#include "asvnav/io/format_g9.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace asvnav::io {
namespace {

// Powers of ten that doubles hold exactly.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// a * 10^k with one rounding: 10^|k| is exact for |k| <= 22.
double scale(double a, int k) {
  return k >= 0 ? a * kPow10[k] : a / kPow10[-k];
}

} // namespace

std::to_chars_result to_chars_g9(char* first, char* last, double v) {
  if constexpr (std::endian::native != std::endian::little) // the digit word's byte order
    return std::to_chars(first, last, v, std::chars_format::general, 9);
  const double a = std::fabs(v);
  // The fast path covers magnitudes whose scaling to nine digits needs one exact power of ten;
  // zero, NaN, infinities and the rest take the library's path.
  if (!(a >= 1e-13 && a < 1e15) || last - first < 18)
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
  // The nine digits: the first, then the other eight as ASCII in one 64-bit word (the first of
  // them in its lowest byte) by splitting in lanes: 4 + 4 digits in 32-bit lanes, 2 + 2 in
  // 16-bit lanes, 1 + 1 in bytes, each by a multiply and shift that divides exactly in its range
  // (x / 100 = x * 5243 >> 19 for x < 43699, x / 10 = x * 103 >> 10 for x < 179). Its zero
  // bytes at the top are the trailing zeros %g drops.
  const std::uint32_t d0 = m / 100000000u, r = m % 100000000u;
  std::uint64_t w = (r / 10000u) | (std::uint64_t{r % 10000u} << 32);
  const std::uint64_t h = ((w * 5243u) >> 19) & 0x0000007F0000007Full;
  w = h | ((w - h * 100u) << 16);
  const std::uint64_t t = ((w * 103u) >> 10) & 0x000F000F000F000Full;
  w = t | ((w - t * 10u) << 8);
  const int nd = w == 0 ? 1 : 9 - std::countl_zero(w) / 8; // significant digits
  const std::uint64_t ascii = w | 0x3030303030303030ull;   // digits 2..9
  const char c0 = static_cast<char>('0' + d0);
  // Written straight into [first, first + 18) by stores of fixed size, digits 2..9 as one
  // 8-byte word (shifted in a register where the point goes in): bytes past the text's end are
  // scratch. (A scratch buffer copied out at the end would stall on store-to-load forwarding.)
  char* p = first;
  if (v < 0)
    *p++ = '-';
  if (e < -4 || e >= 9) { // printf's %g: scientific notation, exponent of two digits at least
    p[0] = c0;
    p[1] = '.';
    std::memcpy(p + 2, &ascii, 8);
    p += nd > 1 ? nd + 1 : 1;
    const int ae = e < 0 ? -e : e;
    p[0] = 'e';
    p[1] = e < 0 ? '-' : '+';
    p[2] = static_cast<char>('0' + ae / 10);
    p[3] = static_cast<char>('0' + ae % 10);
    p += 4;
  } else if (e >= 0) { // digits 1..e+1, then '.' and the rest if there is one
    p[0] = c0;
    std::memcpy(p + 1, &ascii, 8);
    if (nd > e + 1) {
      p[e + 1] = '.';
      const std::uint64_t rest = ascii >> (8 * e); // digits e+2.. in the low bytes (e <= 7)
      std::memcpy(p + e + 2, &rest, 8);
      p += nd + 1;
    } else {
      p += e + 1;
    }
  } else { // "0.", -e - 1 zeros, the digits
    static constexpr char kZeros[8] = {'0', '.', '0', '0', '0', '0', '0', '0'};
    std::memcpy(p, kZeros, 8);
    p[1 - e] = c0;
    std::memcpy(p + 2 - e, &ascii, 8);
    p += 1 - e + nd;
  }
  return {p, std::errc{}};
}

} // namespace asvnav::io
