// SVR phase-space maps (eq. 5-6) on the bundled model's sources: fit, radial validity, and the
// shared-kernel evaluator against libsvm's svm_predict.
#include <QtTest>
#include <numbers>
#include <random>

#include "drive/phase_map.h"
#include "model/model.h"

using namespace synergy;

namespace {
const Model& bundled() {
  static const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
  return m;
}
VdpParams normal_oscillator() {
  const Model& m = bundled();
  const double period = 1.0 / m.styles[m.find_style("normal")].frequency_hz;
  return {2.0, 1.0, omega0_for_period(period, 2.0, 1.0)};
}
}  // namespace

class TestPhaseMap : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void fitsEverySourceOnTheCycle() {
    const Model& m = bundled();
    for (int j = 0; j < m.source_count(); ++j) {
      const PhaseMaps maps(m.sources.col(j), m.delays.col(j), normal_oscillator());
      QCOMPARE(maps.signal_count(), m.signal_count());
      const Eigen::VectorXd r = maps.residual_rms();
      // 2 % of the source's SD: 4e-4 of its variance, which the synthesis may lose against the
      // model (test_synthesis holds it to that).
      QVERIFY2(r.maxCoeff() < 0.02, qPrintable(QString("source %1: worst residual %2").arg(j).arg(r.maxCoeff())));
    }
  }

  void sharedKernelEvaluatorEqualsLibsvm() {
    const Model& m = bundled();
    const PhaseMaps maps(m.sources.col(0), m.delays.col(0), normal_oscillator());
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), rad(0.6, 1.4);
    Eigen::VectorXd fast(maps.signal_count());
    double worst = 0;
    for (int n = 0; n < 200; ++n) {
      const double a = ang(rng), r = rad(rng);
      const Eigen::Vector2d x(r * std::cos(a), r * std::sin(a));
      maps.predict(x, fast);
      for (int i = 0; i < maps.signal_count(); ++i)
        worst = std::max(worst, std::abs(fast(i) - maps.predict_libsvm(i, x)));
    }
    QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));  // the same sums in another order
  }

  void offTheCycleKeepsThePhasesValue() {
    // A state pushed off the cycle (within the trained annulus 0.9..1.1, or far outside it, where
    // it is moved radially into it) maps to nearly the value of its phase on the cycle.
    const Model& m = bundled();
    const PhaseMaps maps(m.sources.col(1), m.delays.col(1), normal_oscillator());
    const Eigen::MatrixXd targets = maps.targets();
    const int M = static_cast<int>(targets.rows());
    Eigen::VectorXd out(maps.signal_count());
    double worst = 0;
    for (double r : {0.3, 0.8, 0.95, 1.05, 1.3, 3.0})
      for (int l = 0; l < M; l += 3) {
        maps.predict(r * maps.cycle_input(l), out);
        worst = std::max(worst, (out - targets.row(l).transpose()).cwiseAbs().maxCoeff());
      }
    // Sources have unit RMS: 5 % of it. The clamp keeps the phase, and the maps depend on the
    // radius inside the annulus only through the three training radii's small differences.
    QVERIFY2(worst < 0.05, qPrintable(QString::number(worst)));
  }

  void tableStaysWithinItsBound() {
    // The crowd's tabulated evaluator against the kernel evaluator, every source, inside the
    // annulus and beyond it (clamped): below 1e-3 of the source SD (docs/drive.md).
    const Model& m = bundled();
    for (int j = 0; j < m.source_count(); ++j) {
      const PhaseMaps maps(m.sources.col(j), m.delays.col(j), normal_oscillator());
      const TableError e = maps.table_error(20000);
      QVERIFY2(e.annulus < 1e-3 && e.beyond < 1e-3,
               qPrintable(QString("source %1: %2 / %3").arg(j).arg(e.annulus).arg(e.beyond)));
      // And the check can fail: a coarse table (256 directions, 2 radii) is measurably worse.
      PhaseMapOptions coarse;
      coarse.table_phases = 256;
      coarse.table_radii = 2;
      const PhaseMaps rough(m.sources.col(j), m.delays.col(j), normal_oscillator(), coarse);
      const TableError r = rough.table_error(20000);
      QVERIFY2(r.annulus > e.annulus, qPrintable(QString("%1 vs %2").arg(r.annulus).arg(e.annulus)));
      // Spot check at the origin and far out (the clamp's cases), and the Ref overload.
      Eigen::VectorXd a(maps.signal_count()), b(maps.signal_count());
      for (const Eigen::Vector2d& x : {Eigen::Vector2d(0, 0), Eigen::Vector2d(40, -3), Eigen::Vector2d(-0.01, 0.02)}) {
        maps.predict(x, a);
        maps.predict_table(x, b);
        QVERIFY2((a - b).cwiseAbs().maxCoeff() < 1e-3 * maps.source_sd(), qPrintable(QString::number((a - b).cwiseAbs().maxCoeff())));
      }
    }
  }

  void severalMapsAtOnceGiveTheSameValues() {
    // predict_tables (the crowds' lookup of all three oscillators) is predict_table one map
    // after the other, to the bit, at any direction and radius (the clamp's cases included).
    const Model& m = bundled();
    std::vector<PhaseMaps> maps;
    for (int j = 0; j < m.source_count(); ++j)
      maps.emplace_back(m.sources.col(j), m.delays.col(j), normal_oscillator());
    const int I = maps[0].signal_count();
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), rad(0.0, 2.0);
    Eigen::MatrixXd together(I, 3), alone(I, 3);
    for (int n = 0; n < 300; ++n) {
      Eigen::Vector2d inputs[3];
      double* outs[3];
      for (int j = 0; j < 3; ++j) {
        const double a = ang(rng), r = n == 0 ? 0.0 : rad(rng);
        inputs[j] = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
        outs[j] = together.col(j).data();
        maps[static_cast<size_t>(j)].predict_table(inputs[j], alone.col(j).data());
      }
      PhaseMaps::predict_tables(maps, inputs, outs);
      QVERIFY2(together == alone, qPrintable(QString("input set %1").arg(n)));
    }
  }

  void theThreadCountDoesNotChangeTheMaps() {
    // The signals' SVRs train on several threads: one thread or three give the same maps, to the
    // bit (the fit, the kernel evaluator and the table).
    const Model& m = bundled();
    PhaseMapOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const PhaseMaps a(m.sources.col(1), m.delays.col(1), normal_oscillator(), one);
    const PhaseMaps b(m.sources.col(1), m.delays.col(1), normal_oscillator(), three);
    QVERIFY(a.residual_rms() == b.residual_rms());
    QVERIFY(a.predictions() == b.predictions());
    Eigen::VectorXd pa(a.signal_count()), pb(b.signal_count()), ta(a.signal_count()),
        tb(b.signal_count());
    for (int n = 0; n < 100; ++n) {
      const double t = 2 * std::numbers::pi * n / 100, r = 0.5 + 0.01 * n;
      const Eigen::Vector2d x(r * std::cos(t), r * std::sin(t));
      a.predict(x, pa);
      b.predict(x, pb);
      a.predict_table(x, ta);
      b.predict_table(x, tb);
      QVERIFY2(pa == pb && ta == tb, qPrintable(QString("input %1").arg(n)));
      for (int i : {0, a.signal_count() / 2, a.signal_count() - 1})
        QCOMPARE(a.predict_libsvm(i, x), b.predict_libsvm(i, x));
    }
  }
};

QTEST_GUILESS_MAIN(TestPhaseMap)
#include "test_phase_map.moc"
