#include "asvnav/core/random.h"

#include <cmath>

namespace asvnav::core {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t x = splitmix64(seed) ^ splitmix64(index + 0x632BE59BD9B4E019ULL);
  for (auto& s : s_) {
    x = splitmix64(x);
    s = x;
  }
}

static inline std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

std::uint64_t RandomStream::next_u64() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double RandomStream::uniform() {
  return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

namespace {

// Ziggurat of Marsaglia and Tsang (2000) for the standard normal, 256 layers of equal area
// kZigArea under f(x) = exp(-x^2 / 2), the base layer's rectangle ending at kZigR with the
// tail beyond it. Layer i spans [0, x_i) with x_0 = kZigArea / f(kZigR) (the base layer's
// equivalent width), x_1 = kZigR, x_{i+1} = f^-1(f(x_i) + kZigArea / x_i) and x_256 = 0.
constexpr int kZigLayers = 256;
constexpr double kZigR = 3.6541528853610088;
constexpr double kZigArea = 4.92867323399e-3;

struct ZigguratTables {
  double x[kZigLayers + 1];
  double f[kZigLayers + 1];
  std::uint64_t k[kZigLayers]; ///< 2^53 x_{i+1} / x_i: below it, a draw is inside x_{i+1}
  double w[kZigLayers];        ///< x_i / 2^53
  ZigguratTables() {
    const auto fx = [](double v) { return std::exp(-0.5 * v * v); };
    x[0] = kZigArea / fx(kZigR);
    x[1] = kZigR;
    for (int i = 1; i < kZigLayers - 1; ++i)
      x[i + 1] = std::sqrt(-2.0 * std::log(fx(x[i]) + kZigArea / x[i]));
    x[kZigLayers] = 0.0;
    for (int i = 0; i <= kZigLayers; ++i)
      f[i] = fx(x[i]);
    for (int i = 0; i < kZigLayers; ++i) {
      k[i] = static_cast<std::uint64_t>(x[i + 1] / x[i] * 0x1.0p53);
      w[i] = x[i] * 0x1.0p-53;
    }
  }
};

const ZigguratTables& zig() {
  static const ZigguratTables t; // initialised on first use (any static-initialisation order)
  return t;
}

} // namespace

double RandomStream::normal() {
  const ZigguratTables& z = zig();
  for (;;) {
    // One draw: 8 bits pick the layer, one the sign, 53 the position along the layer.
    const std::uint64_t r = next_u64();
    const int i = static_cast<int>(r & 0xFF);
    const bool negative = (r >> 8) & 1;
    const std::uint64_t u = r >> 11;
    const double x = static_cast<double>(u) * z.w[i];
    if (u < z.k[i]) // inside the rectangle under the curve (about 99 % of draws)
      return negative ? -x : x;
    if (i == 0) {
      // The tail beyond kZigR (Marsaglia 1964): x = r - ln(u1) / r, accepted when
      // -2 ln(u2) > (x - r)^2.
      double t, y;
      do {
        t = -std::log1p(-uniform()) / kZigR;
        y = -std::log1p(-uniform());
      } while (y + y <= t * t);
      return negative ? -(kZigR + t) : kZigR + t;
    }
    // The wedge between the rectangles x_{i+1} and x_i: accept under the curve.
    if (z.f[i] + uniform() * (z.f[i + 1] - z.f[i]) < std::exp(-0.5 * x * x))
      return negative ? -x : x;
  }
}

RandomStream RandomStream::fork(std::uint64_t tag) {
  return RandomStream(next_u64(), tag);
}

} // namespace asvnav::core
