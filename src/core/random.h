// SplitMix64 (Steele, Lea & Flood 2014): the project's one source of fixed, portable pseudo-random
// bits. Every deterministic stage that needs randomness (the spectrum's start block, D2's xoshiro
// seeding, the synthetic creatures' seeds) and the index's id hash use these two functions, so
// their output is the same on every platform and standard library.
#pragma once

#include <cstdint>

namespace topomatch {

// The sequence's increment (2^64 / golden ratio, odd).
constexpr uint64_t kSplitMix64Gamma = 0x9e3779b97f4a7c15ull;

// The output function of SplitMix64: a bijective mix of 64 bits (a good integer hash by itself).
constexpr uint64_t splitmix64_mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// One step of the sequence: advances state by the increment and returns the mix of the new state.
constexpr uint64_t splitmix64_next(uint64_t& state) {
  state += kSplitMix64Gamma;
  return splitmix64_mix(state);
}

// The first output of a sequence started at x: a hash of x that differs from splitmix64_mix(x).
constexpr uint64_t splitmix64_hash(uint64_t x) { return splitmix64_next(x); }

}  // namespace topomatch
