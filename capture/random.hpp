// Seeded randomness that is the same on every run, platform and thread count: a sequential
// generator for plants and view plans, and a counter-based one for per-pixel sensor noise
// (the value depends only on (seed, frame, pixel, stream), never on which thread draws it).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace plantrec {

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Standard normal by inverse-CDF table lookup with linear interpolation: about ten times
// faster than Box–Muller's log/sqrt/cos, exact to 1e-4 in |x| < 4 (tails beyond 4.5σ clipped).
double normalFromUniform(double u);

inline double uniformFromBits(uint64_t bits) { return double(bits >> 11) * 0x1.0p-53; }  // [0, 1)

// Counter-based draws: uniform01(key) and a standard normal from two uniforms (Box–Muller).
struct CounterRng {
  uint64_t key;
  CounterRng(uint64_t seed, uint64_t frame, uint64_t pixel)
      : key(mix64(mix64(mix64(seed) ^ frame) ^ pixel)) {}
  double uniform(uint64_t stream) const { return uniformFromBits(mix64(key ^ (stream * 0xD1B54A32D192ED03ull))); }
  double normal(uint64_t stream) const { return normalFromUniform(uniform(stream)); }
};

// Sequential generator (SplitMix64 stream) for plant shapes and view plans.
class SeededRng {
 public:
  explicit SeededRng(uint64_t seed) : state_(mix64(seed)) {}
  double uniform() { return uniformFromBits(mix64(state_++)); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  int uniformInt(int lo, int hi) { return lo + int(uniform() * (hi - lo + 1)); }  // [lo, hi]

 private:
  uint64_t state_;
};

}  // namespace plantrec
