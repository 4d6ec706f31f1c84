// The oscillators' numerical guard (drive/guard.h): bit-identical at usual settings, resets of
// non-finite and runaway states onto the cycle, sub-stepping of stiff settings, and the counts.
#include <QtTest>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "drive/guard.h"

using namespace synergy;

namespace {
constexpr double kPi = std::numbers::pi;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(const Triple& s) {
  for (const OscState& o : s)
    if (!std::isfinite(o.y) || !std::isfinite(o.v)) return false;
  return true;
}
double max_abs_y(const Triple& s) { return std::max({std::abs(s[0].y), std::abs(s[1].y), std::abs(s[2].y)}); }
// The synthesis' settings: lambda 2, k 1, a 1.05 Hz gait.
const VdpParams kUsual{2.0, 1.0, 2 * kPi * 1.05};
const TripleParams kUsual3{kUsual, kUsual, kUsual};
}  // namespace

class TestGuard : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void usualSettingsAreUntouched() {
    // At dt = 1/120 s the guard must not change a single bit of step_triple's result.
    OscillatorGuard guard;
    Triple a{{{1.9, 0.3}, {-0.4, 11.0}, {0.2, -12.5}}}, b = a;
    for (int n = 0; n < 2400; ++n) {
      a = step_triple(a, kUsual3, 0.5, 1.0 / 120, {0.3, 0, 0});
      b = guard.step(b, kUsual3, 0.5, 1.0 / 120, {0.3, 0, 0});
      for (int i = 0; i < 3; ++i) {
        QCOMPARE(std::bit_cast<std::uint64_t>(a[i].y), std::bit_cast<std::uint64_t>(b[i].y));
        QCOMPARE(std::bit_cast<std::uint64_t>(a[i].v), std::bit_cast<std::uint64_t>(b[i].v));
      }
    }
    const GuardCounts c = guard.counts();
    QCOMPARE(c.resets(), 0LL);
    QCOMPARE(c.substepped_steps, 0LL);
  }

  void nanStateIsResetAndRecovers() {
    OscillatorGuard guard;
    Triple s{{{kNaN, 1.0}, {1.0, 0.0}, {0.5, std::numeric_limits<double>::infinity()}}};
    s = guard.step(s, kUsual3, 0.5, 1.0 / 120);
    QVERIFY(finite(s));
    QCOMPARE(guard.counts().non_finite_resets, 2LL);
    QCOMPARE(guard.counts().diverged_resets, 0LL);
    // Back on the limit cycle (amplitude about 2 sqrt(k) = 2) after some cycles.
    double amplitude = 0;
    for (int n = 0; n < 1200; ++n) {
      s = guard.step(s, kUsual3, 0.5, 1.0 / 120);
      if (n >= 600) amplitude = std::max(amplitude, max_abs_y(s));
    }
    QVERIFY2(std::abs(amplitude - 2.0) < 0.1, qPrintable(QString::number(amplitude)));
    QCOMPARE(guard.counts().resets(), 2LL);  // no further resets once recovered
  }

  void runawayStateIsResetAtItsPhase() {
    OscillatorGuard guard;
    // y = 1e30 with v = 0: phase 0, so the reset puts it at (2 sqrt(k), 0).
    Triple s{{{1e30, 0.0}, {1.0, 0.0}, {-1.0, 0.0}}};
    const Triple out = guard.step(s, kUsual3, 0.0, 1e-9);
    QCOMPARE(guard.counts().diverged_resets, 1LL);
    QCOMPARE(guard.counts().non_finite_resets, 0LL);
    QVERIFY(std::abs(out[0].y - 2.0) < 1e-6);
    QVERIFY(std::abs(out[0].v) < 1e-6);
    // The reset is phase-preserving: a runaway state at phase pi/2 (y = 0, v < 0) stays there.
    const OscState r = reset_to_cycle({0.0, -1e40}, kUsual);
    QVERIFY(std::abs(r.y) < 1e-9);
    QVERIFY(std::abs(r.v + 2 * kUsual.omega0) < 1e-9);
    QVERIFY(!oscillator_state_ok({1e30, 0}, kUsual));
    QVERIFY(!oscillator_state_ok({0, kNaN}, kUsual));
    QVERIFY(oscillator_state_ok({2.0, 2 * kUsual.omega0}, kUsual));
  }

  void stiffCouplingIsSubStepped() {
    // alpha = 100 and dt = 0.1 s (both accepted by the scenario format): plain RK4 explodes.
    const double alpha = 100, dt = 0.1;
    Triple plain{{{2.0, 0.0}, {0.0, 12.0}, {-2.0, 0.0}}}, guarded = plain;
    OscillatorGuard guard;
    for (int n = 0; n < 200; ++n) {
      plain = step_triple(plain, kUsual3, alpha, dt);
      guarded = guard.step(guarded, kUsual3, alpha, dt);
    }
    QVERIFY2(!finite(plain) || max_abs_y(plain) > 1e6, "plain RK4 should be unstable here");
    QVERIFY(finite(guarded));
    QVERIFY(max_abs_y(guarded) < 3);
    const GuardCounts c = guard.counts();
    QCOMPARE(c.substepped_steps, 200LL);
    QVERIFY(c.substeps >= 200LL * 30);  // h * rate <= 1 with rate >= 3 alpha = 300
    QCOMPARE(c.resets(), 0LL);          // sub-stepping alone kept it stable
    QCOMPARE(substeps_for(guarded, kUsual3, 0.5, 1.0 / 120), 1);
  }

  void nonFiniteParametersStillGiveAFiniteState() {
    OscillatorGuard guard;
    const VdpParams bad{2.0, 1.0, kNaN};
    const Triple out = guard.step({{{kNaN, 0}, {0, 0}, {0, 0}}}, {bad, bad, bad}, 0.5, 1.0 / 120);
    QVERIFY(finite(out));
  }
};

QTEST_GUILESS_MAIN(TestGuard)
#include "test_guard.moc"
