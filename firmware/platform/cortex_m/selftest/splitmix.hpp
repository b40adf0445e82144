// Deterministic random numbers for the self-test's measurements (no <random>: the same values
// on every standard library): splitmix64, uniform in [0, 1), and Box-Muller normals.
#pragma once
#include <cmath>
#include <cstdint>

namespace fmp::selftest {

// The next uniform draw in [0, 1) of the stream `state`.
inline double splitmix_uniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

// A standard normal draw (Box-Muller; the first uniform is kept away from 0 for the log).
inline double splitmix_normal(std::uint64_t& state) {
  const double u1 = splitmix_uniform(state) + 0.5 / 9007199254740992.0;
  const double u2 = splitmix_uniform(state);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace fmp::selftest
