#pragma once
// Deterministic derivation of independent random streams from one seed.

#include <cstdint>
#include <initializer_list>

namespace exo {

/// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mix.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A seed for the stream named by `keys` (e.g. {seed, iteration, stream, worker}). Distinct key
/// lists give unrelated seeds; the same list always gives the same seed, on every platform.
constexpr uint64_t DeriveSeed(std::initializer_list<uint64_t> keys) {
  uint64_t h = 0x6A09E667F3BCC909ull;
  for (uint64_t k : keys) {
    h = SplitMix64(h ^ SplitMix64(k));
  }
  return h;
}

/// Named random streams of the trainer (the third DeriveSeed key).
enum class RandomStream : uint64_t {
  kInitialization = 1,  ///< network initialisation
  kRollout = 2,         ///< a worker's actions and episode seeds
  kFvpSubsample = 3,    ///< which samples the Fisher-vector products use
  kValueMinibatch = 4,  ///< value-fit minibatch order
};

}  // namespace exo
