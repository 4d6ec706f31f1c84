#include "synthesis/blend.h"

#include <stdexcept>
#include <string>

namespace synergy {

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void blend4(const double* a, const double* b, const double* l, const double* r, double ca, double cb, double cl,
            double cr, double* out, long n) {
  for (long e = 0; e < n; ++e) out[e] = ca * a[e] + cb * b[e] + cl * l[e] + cr * r[e];
}

std::string size_text(const StyleMix& m) {
  return std::to_string(m.weights.rows()) + " x " + std::to_string(m.weights.cols()) + " weights with " +
         std::to_string(m.means.size()) + " means";
}

}  // namespace

void blend_mixes(const StyleMix& a, const StyleMix& b, const StyleMix& l, const StyleMix& r,
                 const std::array<double, 4>& c, StyleMix& out) {
  const auto same_size = [](const StyleMix& x, const StyleMix& y) {
    return x.weights.rows() == y.weights.rows() && x.weights.cols() == y.weights.cols() &&
           x.means.size() == y.means.size();
  };
  if (!same_size(a, b) || !same_size(a, l) || !same_size(a, r) || !same_size(a, out))
    throw std::invalid_argument("blend_mixes: expected four mixes and an output of one size, found " + size_text(a) +
                                ", " + size_text(b) + ", " + size_text(l) + ", " + size_text(r) + " and " +
                                size_text(out));
  blend4(a.weights.data(), b.weights.data(), l.weights.data(), r.weights.data(), c[0], c[1], c[2], c[3],
         out.weights.data(), a.weights.size());
  blend4(a.means.data(), b.means.data(), l.means.data(), r.means.data(), c[0], c[1], c[2], c[3], out.means.data(),
         a.means.size());
  out.omega0 = c[0] * a.omega0 + c[1] * b.omega0 + c[2] * l.omega0 + c[3] * r.omega0;
  out.travel = c[0] * a.travel + c[1] * b.travel + c[2] * l.travel + c[3] * r.travel;
}

}  // namespace synergy
