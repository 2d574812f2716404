#pragma once
// Seeded random streams. Every draw comes from an explicit seed; Monte Carlo run i uses
// stream(base_seed, i), so results do not depend on the thread count (DESIGN.md).
// The generator and the normal sampler are implemented here (not std::normal_distribution)
// so that a seed gives the same numbers with any standard library.
#include <cstdint>

namespace asvnav::core {

/// SplitMix64 finaliser, used to derive independent seeds.
std::uint64_t splitmix64(std::uint64_t x);

/// xoshiro256** generator with a portable standard-normal sampler.
class RandomStream {
public:
  /// Stream `index` of base seed `seed`.
  explicit RandomStream(std::uint64_t seed, std::uint64_t index = 0);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal N(0, 1) (Marsaglia and Tsang's ziggurat, 256 layers, one 64-bit draw for
  /// about 99 % of the numbers).
  double normal();
  /// N(mean, sigma^2).
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// A child stream, independent of this one, for sub-components (e.g. one per sensor).
  RandomStream fork(std::uint64_t tag);

private:
  std::uint64_t s_[4];
};

} // namespace asvnav::core
