// Numerical guard for the avatars' oscillator triples (eq. 8): keeps a step of the runtime from
// producing, or passing on, a non-finite or runaway state.
//
//   * Stiff settings (a large coupling alpha, lambda or omega0 against the step dt) make the
//     fixed-step RK4 of step_triple unstable; the guard then splits the step into n equal
//     sub-steps with h * rate <= 1 (rate: a bound on the largest eigenvalue of the local
//     Jacobian). At the usual settings (dt = 1/120 s, omega0 ~ 2 pi, lambda 2, alpha 0.5) n = 1
//     and the result is bit-identical to step_triple.
//   * A state that is non-finite or far outside the limit cycle (|y| > 50 sqrt(k), or |y'| beyond
//     50 times the cycle's velocity scale) before or after the step is reset onto the cycle
//     (y = 2 sqrt(k) cos(theta), y' = -2 sqrt(k) omega0 sin(theta)) at the phase theta of the last
//     finite state (0 if there is none), from where the oscillator returns to its limit cycle.
//
// Counting is thread-safe (relaxed atomics, touched only when the guard acts), so one guard can
// serve every worker thread of a runtime; the totals do not depend on the thread count.
#pragma once

#include <array>
#include <atomic>

#include "drive/oscillator.h"

namespace synergy {

struct GuardCounts {
  long long non_finite_resets = 0;  // oscillators reset because a value was NaN or infinite
  long long diverged_resets = 0;    // oscillators reset because they ran away from the cycle
  long long substepped_steps = 0;   // triple steps split into sub-steps (stiff settings)
  long long substeps = 0;           // sub-steps taken in those
  long long resets() const { return non_finite_resets + diverged_resets; }
};

// Most sub-steps one step is split into (a rate beyond that is stepped at h * rate > 1, and any
// divergence that follows is caught by the reset).
inline constexpr int kMaxSubsteps = 256;

// The number of equal sub-steps of dt that keeps h * rate <= 1 for this state (1 at usual settings).
int substeps_for(const Triple& s, const TripleParams& p, double alpha, double dt);

// True if the oscillator state is finite and within the bounds above.
bool oscillator_state_ok(const OscState& s, const VdpParams& p);

// The state on (about) the limit cycle at the phase of `s` (phase 0 if `s` is not finite).
OscState reset_to_cycle(const OscState& s, const VdpParams& p);

class OscillatorGuard {
 public:
  // step_triple with the checks above: returns a finite state within the bounds, counting what
  // it had to do. Never throws.
  Triple step(const Triple& s, const TripleParams& p, double alpha, double dt,
              const std::array<double, 3>& external = {0, 0, 0});
  GuardCounts counts() const;

 private:
  // Resets the oscillators of `s` that are not ok (phase taken from `last`), counting them.
  void repair(Triple& s, const Triple& last, const TripleParams& p);
  std::atomic<long long> non_finite_{0}, diverged_{0}, substepped_{0}, substeps_{0};
};

}  // namespace synergy
