// The linear blend of four style mixes that every avatar of a crowd walks each step (eq. 9's
// emotion morph, eq. 14's balance and the turn morph of section 4.3, written as one blend:
// crowd/synthesize.h mix_coefficients).
#pragma once

#include <array>
#include <bit>
#include <cstdint>

#include "synthesis/synthesis.h"

namespace synergy {

// out = c[0] a + c[1] b + c[2] l + c[3] r for the weights, the means, omega0 and the travel, each element
// summed left to right: the numbers of the Eigen expression written that way, to the bit (the
// file is built without fused multiply-adds), on four lanes where the processor has AVX2. `out`
// must have the mixes' sizes (no allocation).
void blend_mixes(const StyleMix& a, const StyleMix& b, const StyleMix& l, const StyleMix& r,
                 const std::array<double, 4>& c, StyleMix& out);

// The last few blends a thread made, by the styles and coefficients that made them: avatars
// that walk the same styles with the same coefficients in a step (a crowd walking straight in
// shared styles) reuse one blend instead of computing it again. Coefficients compare bit for
// bit, so a reused blend is the one the avatar would have computed.
class BlendCache {
 public:
  // The blend of styles (ia, ib) with coefficients c, made by `make(out)` on a miss.
  template <class Make>
  StyleMix& get(int ia, int ib, const std::array<double, 4>& c, Make&& make) {
    for (Entry& e : entries_)
      if (e.a == ia && e.b == ib && same(e.c, c)) return e.mix;
    Entry& e = entries_[next_];
    next_ = (next_ + 1) % kEntries;
    e.a = ia, e.b = ib, e.c = c;
    make(e.mix);
    return e.mix;
  }
  // Gives every entry a mix of `like`'s sizes (and forgets what they held).
  void fit(const StyleMix& like) {
    for (Entry& e : entries_) e = {-1, -1, {}, like};
  }

 private:
  static bool same(const std::array<double, 4>& x, const std::array<double, 4>& y) {
    for (size_t i = 0; i < 4; ++i)
      if (std::bit_cast<std::uint64_t>(x[i]) != std::bit_cast<std::uint64_t>(y[i])) return false;
    return true;
  }
  static constexpr size_t kEntries = 8;
  struct Entry {
    int a = -1, b = -1;
    std::array<double, 4> c{};
    StyleMix mix;
  };
  std::array<Entry, kEntries> entries_;
  size_t next_ = 0;
};

}  // namespace synergy
