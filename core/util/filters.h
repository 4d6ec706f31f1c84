// Filters shared by the runtime's controls.
#pragma once

#include <algorithm>

namespace synergy {

// One step of the first-order low-pass x' = (target - x) / tau, forward Euler with the step's
// gain dt / tau capped at 1, so that a time constant at or below the step lands on the target
// instead of overshooting it (tau = 0 or NaN included):
//   x + (target - x) * min(1, dt / tau)
// `T` is double or an Eigen vector.
template <class T>
T low_pass(const T& x, const T& target, double tau_s, double dt_s) {
  return x + (target - x) * std::min(1.0, dt_s / tau_s);
}

}  // namespace synergy
