#include "drive/guard.h"

#include <algorithm>
#include <cmath>

namespace synergy {

namespace {

bool finite(const OscState& s) { return std::isfinite(s.y) && std::isfinite(s.v); }

// Velocity scale of the cycle: the harmonic part (amplitude 2 sqrt(k) times omega0) plus the
// relaxation jumps of a large lambda (about lambda k^1.5).
double velocity_scale(const VdpParams& p) {
  const double sk = std::sqrt(p.k);
  return 2 * sk * p.omega0 + p.lambda * p.k * sk;
}

}  // namespace

int substeps_for(const Triple& s, const TripleParams& p, double alpha, double dt) {
  // Jacobian of one oscillator at (y, v): [[0, 1], [-2 lambda y v - omega0^2, -lambda (y^2 - k)]],
  // plus the velocity coupling, whose difference modes decay at 3 alpha. Bound its eigenvalues
  // by omega0 + sqrt(|2 lambda y v|) + |lambda (y^2 - k)| + 3 |alpha|.
  double rate = 3 * std::abs(alpha);
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    const OscState& x = s[static_cast<size_t>(i)];
    const VdpParams& q = p[static_cast<size_t>(i)];
    worst = std::max(worst, q.omega0 + std::sqrt(std::abs(2 * q.lambda * x.y * x.v)) + std::abs(q.lambda * (x.y * x.y - q.k)));
  }
  rate += worst;
  const double n = std::ceil(std::abs(dt) * rate);
  if (!(n > 1)) return 1;  // also when not finite: the reset handles that state
  return static_cast<int>(std::min(n, static_cast<double>(kMaxSubsteps)));
}

bool oscillator_state_ok(const OscState& s, const VdpParams& p) {
  if (!finite(s)) return false;
  return std::abs(s.y) <= 50 * std::sqrt(p.k) && std::abs(s.v) <= 50 * velocity_scale(p);
}

OscState reset_to_cycle(const OscState& s, const VdpParams& p) {
  const double theta = finite(s) ? std::atan2(-s.v / p.omega0, s.y) : 0.0;
  const double amplitude = 2 * std::sqrt(p.k);
  const OscState r{amplitude * std::cos(theta), -amplitude * p.omega0 * std::sin(theta)};
  return finite(r) ? r : OscState{2, 0};  // parameters themselves not finite: any sound state
}

void OscillatorGuard::repair(Triple& s, const Triple& last, const TripleParams& p) {
  for (size_t i = 0; i < 3; ++i) {
    if (oscillator_state_ok(s[i], p[i])) continue;
    (finite(s[i]) ? diverged_ : non_finite_).fetch_add(1, std::memory_order_relaxed);
    // The phase of the last state if that was sound, else of this one (if finite).
    s[i] = reset_to_cycle(oscillator_state_ok(last[i], p[i]) ? last[i] : s[i], p[i]);
  }
}

Triple OscillatorGuard::step(const Triple& s, const TripleParams& p, double alpha, double dt,
                             const std::array<double, 3>& external) {
  Triple x = s;
  repair(x, s, p);
  const int n = substeps_for(x, p, alpha, dt);
  Triple out;
  if (n == 1) {
    out = step_triple(x, p, alpha, dt, external);
  } else {
    substepped_.fetch_add(1, std::memory_order_relaxed);
    substeps_.fetch_add(n, std::memory_order_relaxed);
    out = x;
    const double h = dt / n;
    for (int k = 0; k < n; ++k) out = step_triple(out, p, alpha, h, external);
  }
  repair(out, x, p);
  return out;
}

GuardCounts OscillatorGuard::counts() const {
  GuardCounts c;
  c.non_finite_resets = non_finite_.load(std::memory_order_relaxed);
  c.diverged_resets = diverged_.load(std::memory_order_relaxed);
  c.substepped_steps = substepped_.load(std::memory_order_relaxed);
  c.substeps = substeps_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace synergy
