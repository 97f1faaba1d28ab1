#pragma once
// The project's seeded random generator (every draw of a run comes from a
// recorded seed). Bounded additive measurement errors, uniform in [-bound, bound], from a
// seeded 64-bit generator. The mapping from raw bits to doubles is written out
// (not std::uniform_real_distribution, whose algorithm is implementation
// defined), so a seed replays the same run on every platform.
#include <cstdint>
#include <random>

namespace shoal {

class BoundedNoise {
 public:
  explicit BoundedNoise(std::uint64_t seed) : rng_(seed) {}
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double bound) { return bound == 0 ? 0.0 : (2.0 * unit() - 1.0) * bound; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace shoal
