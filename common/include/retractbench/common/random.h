#pragma once
// The project's random numbers, defined bit for bit so that the same seed gives the same numbers
// with any compiler and standard library (training runs, demonstrations, bootstrap intervals and
// fake run folders are all compared byte for byte):
//   - SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
//     OOPSLA 2014): a tiny generator of its own (bootstrap resampling, fake runs) and, through
//     MixSeed(), the mixer that turns nearby seeds (seed, seed + 1, ...) into unrelated ones.
//   - Rng: std::mt19937_64, whose output sequence the C++ standard fixes, with distributions
//     written here because std::uniform_real_distribution & co. are not fixed (training, tasks,
//     demonstrations).
#include <cstdint>
#include <random>
#include <string>

namespace rb {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n) without modulo bias: reject the incomplete top range.
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x;
    do {
      x = Next();
    } while (x >= limit);
    return x % n;
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// SplitMix64's first output for `seed`: decorrelates nearby seeds before they seed an Rng.
inline std::uint64_t MixSeed(std::uint64_t seed) { return SplitMix64(seed).Next(); }

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}

  std::uint64_t Next() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), unbiased (rejection of the top partial range).
  std::uint64_t UniformInt(std::uint64_t n);
  // Uniform integer in [lo, hi] (inclusive), by UniformInt(hi - lo + 1).
  int UniformInt(int lo, int hi);
  // True with probability p.
  bool Chance(double p) { return Uniform() < p; }
  // Standard normal by Box-Muller (one value per call; no cached second value, so the state
  // is the engine alone).
  double Normal();
  // Normal truncated to +-2 standard deviations by rejection (TensorFlow's truncated_normal).
  double TruncatedNormal();

  // The engine state as text (the standard's operator<< format) for checkpoints.
  std::string State() const;
  void SetState(const std::string& state);  // throws rb::Error on a malformed state

 private:
  std::mt19937_64 engine_;
};

}  // namespace rb
