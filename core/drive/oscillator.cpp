#include "drive/oscillator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include "util/error.h"

namespace synergy {

namespace {

void check(const VdpParams& p) {
  if (!(p.lambda > 0 && std::isfinite(p.lambda)) || !(p.k > 0 && std::isfinite(p.k)) ||
      !(p.omega0 > 0 && std::isfinite(p.omega0)))
    throw std::invalid_argument("Van der Pol parameters: expected lambda, k and omega0 positive and finite, found lambda " +
                                number_text(p.lambda) + ", k " + number_text(p.k) + ", omega0 " +
                                number_text(p.omega0));
}

}  // namespace

OscState step_vdp(const OscState& s, const VdpParams& p, double dt, double f) {
  const double k1y = s.v, k1v = vdp_acceleration(p, s.y, s.v, f);
  const double y2 = s.y + 0.5 * dt * k1y, v2 = s.v + 0.5 * dt * k1v;
  const double k2y = v2, k2v = vdp_acceleration(p, y2, v2, f);
  const double y3 = s.y + 0.5 * dt * k2y, v3 = s.v + 0.5 * dt * k2v;
  const double k3y = v3, k3v = vdp_acceleration(p, y3, v3, f);
  const double y4 = s.y + dt * k3y, v4 = s.v + dt * k3v;
  const double k4y = v4, k4v = vdp_acceleration(p, y4, v4, f);
  return {s.y + dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y), s.v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)};
}

Triple step_triple(const Triple& s, const TripleParams& p, double alpha, double dt,
                   const std::array<double, 3>& ext) {
  // Derivative of the whole triple: (y_i, v_i) -> (v_i, a_i).
  auto deriv = [&](const Triple& x, Triple& d) {
    for (int i = 0; i < 3; ++i) {
      double coupling = 0;
      for (int l = 0; l < 3; ++l)
        if (l != i) coupling += x[l].v - x[i].v;
      d[i].y = x[i].v;
      d[i].v = vdp_acceleration(p[i], x[i].y, x[i].v, alpha * coupling + ext[i]);
    }
  };
  auto add = [](const Triple& a, const Triple& d, double h) {
    Triple r;
    for (int i = 0; i < 3; ++i) r[i] = {a[i].y + h * d[i].y, a[i].v + h * d[i].v};
    return r;
  };
  Triple k1, k2, k3, k4;
  deriv(s, k1);
  deriv(add(s, k1, 0.5 * dt), k2);
  deriv(add(s, k2, 0.5 * dt), k3);
  deriv(add(s, k3, dt), k4);
  Triple out;
  for (int i = 0; i < 3; ++i) {
    out[i].y = s[i].y + dt / 6 * (k1[i].y + 2 * k2[i].y + 2 * k3[i].y + k4[i].y);
    out[i].v = s[i].v + dt / 6 * (k1[i].v + 2 * k2[i].v + 2 * k3[i].v + k4[i].v);
  }
  return out;
}

LimitCycle limit_cycle(const VdpParams& p, double dt) {
  check(p);
  if (!(dt > 0)) throw std::invalid_argument("limit_cycle: expected a time step dt > 0 s, found " + number_text(dt));
  // Time scale: the slower of the harmonic period and the relaxation time.
  const double harmonic = 2 * std::numbers::pi / p.omega0;
  const double scale = std::max(harmonic, p.lambda * p.k / (p.omega0 * p.omega0) * 4);
  const double h = std::min(dt, harmonic / 200);
  OscState s{2 * std::sqrt(p.k), 0};
  // Settle onto the cycle.
  const long settle = static_cast<long>(std::ceil(20 * scale / h));
  for (long n = 0; n < settle; ++n) s = step_vdp(s, p, h);
  // Measure over several cycles between upward zero crossings (interpolated).
  LimitCycle c;
  double t = 0, first = -1, last = -1;
  int crossings = 0;
  const long limit = static_cast<long>(std::ceil(40 * scale / h));
  for (long n = 0; n < limit && crossings < 6; ++n) {
    const OscState next = step_vdp(s, p, h);
    if (crossings > 0) {
      c.amplitude = std::max(c.amplitude, std::abs(next.y));
      c.max_velocity = std::max(c.max_velocity, std::abs(next.v));
    }
    if (s.y < 0 && next.y >= 0) {
      const double tc = t + h * (-s.y) / (next.y - s.y);
      if (first < 0) first = tc;
      last = tc;
      ++crossings;
    }
    s = next;
    t += h;
  }
  if (crossings < 2)
    throw std::runtime_error("limit_cycle: expected an oscillation (2 upward zero crossings or more), found " +
                             std::to_string(crossings) + " in " + number_text(t) + " s (lambda " + number_text(p.lambda) +
                             ", k " + number_text(p.k) + ", omega0 " + number_text(p.omega0) + ")");
  c.period_s = (last - first) / (crossings - 1);
  return c;
}

double omega0_for_period(double period_s, double lambda, double k) {
  if (!(period_s > 0 && std::isfinite(period_s)))
    throw std::invalid_argument("omega0_for_period: expected a finite period > 0 s, found " + number_text(period_s));
  // Bracket: T(omega0) * omega0 is a function of lambda k / omega0 only, and T falls with omega0.
  auto period = [&](double w) { return limit_cycle({lambda, k, w}, period_s / 2000).period_s; };
  double lo = 2 * std::numbers::pi / period_s, hi = lo;
  // The Van der Pol cycle is slower than the harmonic one: the answer is above 2 pi / T.
  while (period(hi) > period_s) hi *= 1.5;
  for (int it = 0; it < 100 && (hi - lo) > 1e-7 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (period(mid) > period_s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace synergy
