// Deterministic per-item random numbers (avatars' start phases): the same seed and index give the
// same value on every machine and for any thread count.
#pragma once

#include <cstdint>

namespace synergy {

// SplitMix64 of (seed, index), mapped to [0, 1).
inline double unit_random(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 53);
}

}  // namespace synergy
