// Anechoic demixing: recovery of known sources, delays and weights; conventions; determinism;
// the baselines; and the targets on the Bandai styles.
#include <QtTest>
#include <numbers>
#include <random>

#include "mocap/bvh.h"
#include "synergy/anechoic.h"
#include "synergy/baselines.h"
#include "synergy/learn.h"
#include "synergy/vaf.h"
#include "test_support.h"

using namespace synergy;

namespace {

constexpr double kPi = std::numbers::pi;

struct Synthetic {
  Eigen::MatrixXd sources;  // N x J
  Eigen::MatrixXd delays;   // I x J, cycles
  std::vector<Eigen::MatrixXd> weights, data;
};

// Known sources with dominant harmonics 1, 2 and 3, random delays and weights, 1 % noise.
Synthetic make_synthetic(int N = 100, int I = 30, int S = 6, unsigned seed = 5) {
  Synthetic s;
  s.sources.resize(N, 3);
  for (int t = 0; t < N; ++t) {
    const double u = 2 * kPi * t / N;
    s.sources(t, 0) = std::sin(u) + 0.35 * std::sin(2 * u + 0.5) + 0.1 * std::cos(3 * u);
    s.sources(t, 1) = std::sin(2 * u + 1.0) + 0.3 * std::cos(4 * u) + 0.4 * std::sin(u - 0.3);
    // (not only odd harmonics: for those, half a cycle of delay is the same as a sign flip)
    s.sources(t, 2) = std::sin(3 * u) + 0.4 * std::sin(5 * u + 0.7) + 0.25 * std::cos(4 * u);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3), w(-1.0, 1.0);
  std::normal_distribution<double> noise(0, 1);
  s.delays.resize(I, 3);
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < 3; ++j) s.delays(i, j) = d(rng);
  for (int k = 0; k < S; ++k) {
    Eigen::MatrixXd W(I, 3);
    for (int i = 0; i < I; ++i)
      for (int j = 0; j < 3; ++j) W(i, j) = w(rng);
    s.weights.push_back(W);
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(N, I);
    for (int i = 0; i < I; ++i)
      for (int j = 0; j < 3; ++j) x.col(i) += W(i, j) * delayed(s.sources.col(j), s.delays(i, j));
    const double rms = std::sqrt(x.squaredNorm() / x.size());
    for (int t = 0; t < N; ++t)
      for (int i = 0; i < I; ++i) x(t, i) += 0.01 * rms * noise(rng);
    s.data.push_back(x);
  }
  return s;
}

double circular_distance(double a, double b) {  // cycles
  double d = std::fmod(a - b, 1.0);
  if (d > 0.5) d -= 1;
  if (d < -0.5) d += 1;
  return std::abs(d);
}

}  // namespace

class TestAnechoic : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void delayedShiftsExactly() {
    const int N = 40;
    Eigen::VectorXd x(N);
    for (int t = 0; t < N; ++t) x(t) = std::sin(2 * kPi * t / N) + 0.5 * std::cos(6 * kPi * t / N) + 2.0;
    const Eigen::VectorXd y = delayed(x, 3.0 / N);  // three samples later
    for (int t = 0; t < N; ++t) QVERIFY(std::abs(y(t) - x((t - 3 + N) % N)) < 1e-12);
    // Fractional: half a sample twice is one sample.
    const Eigen::VectorXd h = delayed(delayed(x, 0.5 / N), 0.5 / N);
    for (int t = 0; t < N; ++t) QVERIFY(std::abs(h(t) - x((t - 1 + N) % N)) < 1e-12);
  }

  void recoversKnownSourcesDelaysWeights() {
    const Synthetic truth = make_synthetic();
    const int N = 100;
    const AnechoicFit fit = fit_anechoic(truth.data);
    int checked = 0;
    QVERIFY2(fit.vaf >= 0.99, qPrintable(QString::number(fit.vaf)));
    QCOMPARE(fit.source_count(), 3);
    // Sources come out ordered by dominant harmonic, which matches the truth's order.
    for (int j = 0; j < 3; ++j) {
      // Compare up to the source's own shift (the delay convention) and sign: the best circular
      // correlation over shifts.
      const Eigen::VectorXd a = truth.sources.col(j).array() - truth.sources.col(j).mean();
      double best = 0, best_shift = 0;
      for (double sh = -0.5; sh < 0.5; sh += 0.001) {
        const Eigen::VectorXd b = delayed(fit.sources.col(j), sh);
        const double c = a.dot(b) / (a.norm() * b.norm());
        if (std::abs(c) > std::abs(best)) {
          best = c;
          best_shift = sh;
        }
      }
      QVERIFY2(std::abs(best) >= 0.99, qPrintable(QString("source %1: correlation %2").arg(j).arg(best)));
      // Delays: truth(t) = fit(t - shift), so the truth's delays are the fitted ones minus it.
      for (int i = 0; i < truth.delays.rows(); ++i) {
        // A delay is only determined where the source contributes: skip weights that are small
        // in every style (RMS over styles below 0.2).
        double w2 = 0;
        for (const auto& w : truth.weights) w2 += w(i, j) * w(i, j);
        if (std::sqrt(w2 / truth.weights.size()) < 0.2) continue;
        ++checked;
        QVERIFY2(circular_distance(truth.delays(i, j), fit.delays(i, j) - best_shift) * N <= 0.5,
                 qPrintable(QString("delay %1,%2: %3 vs %4").arg(i).arg(j)
                                .arg(truth.delays(i, j)).arg(fit.delays(i, j) - best_shift)));
      }
    }
    QVERIFY(checked > 70);  // of 90
  }

  void refinementClimbsAndKeepsAnOptimum() {
    // Four alternating passes leave the fit short of an optimum (VAF 0.961); the joint
    // Levenberg-Marquardt steps on all sources and delays (weights eliminated) climb from there
    // (to 0.966: not to the truth, whose delays are in another basin, which only the scans of
    // the alternation reach); from a converged fit they do not lose anything.
    const Synthetic truth = make_synthetic();
    AnechoicOptions o;
    o.restarts = 1;
    o.max_iterations = 4;
    o.refine_steps = 0;
    const AnechoicFit coarse = fit_anechoic(truth.data, o);
    o.refine_steps = 60;
    const AnechoicFit refined = fit_anechoic(truth.data, o);
    QVERIFY2(refined.vaf > coarse.vaf + 0.002, qPrintable(QString("%1 -> %2").arg(coarse.vaf).arg(refined.vaf)));
    o = AnechoicOptions{};  // all restarts, to convergence
    o.refine_steps = 0;
    const AnechoicFit converged = fit_anechoic(truth.data, o);
    o.refine_steps = 20;
    const AnechoicFit polished = fit_anechoic(truth.data, o);
    QVERIFY2(polished.vaf >= converged.vaf - 1e-9 && polished.vaf > 0.9998,
             qPrintable(QString("%1 -> %2").arg(converged.vaf).arg(polished.vaf)));
  }

  void harmonicStartRecoversTheSources() {
    // Start 1: pure harmonics with each signal's best-aligned delay (no SVD involved).
    const Synthetic truth = make_synthetic();
    AnechoicOptions o;
    o.only_start = 1;
    const AnechoicFit fit = fit_anechoic(truth.data, o);
    QVERIFY2(fit.vaf >= 0.999, qPrintable(QString::number(fit.vaf)));
  }

  void conventionsHold() {
    const Synthetic truth = make_synthetic(80, 20, 4, 11);
    const AnechoicFit fit = fit_anechoic(truth.data);
    for (int j = 0; j < fit.source_count(); ++j) {
      const Eigen::VectorXd s = fit.sources.col(j);
      QVERIFY(std::abs(std::sqrt(s.squaredNorm() / s.size()) - 1) < 1e-9);  // unit RMS
      QVERIFY(std::abs(s.mean()) < 1e-9);
      double num = 0, den = 0, big = 0;
      for (int i = 0; i < fit.signal_count(); ++i) {
        double a = 0;
        for (const auto& w : fit.weights) {
          a += w(i, j) * w(i, j);
          if (std::abs(w(i, j)) > std::abs(big)) big = w(i, j);
        }
        num += a * fit.delays(i, j);
        den += a;
        QVERIFY(std::abs(fit.delays(i, j)) <= 0.5 + 1e-12);
      }
      QVERIFY2(std::abs(num / den) < 0.01, qPrintable(QString::number(num / den)));
      QVERIFY(big > 0);
    }
  }

  void delayWindowIsRespected() {
    const Synthetic truth = make_synthetic(64, 12, 3, 2);
    AnechoicOptions o;
    o.delay_window = 0.1;
    const AnechoicFit fit = fit_anechoic(truth.data, o);
    QVERIFY(fit.delays.cwiseAbs().maxCoeff() <= 0.1 + 1e-12);
  }

  void deterministicForASeed() {
    const Synthetic truth = make_synthetic(64, 12, 3, 9);
    const AnechoicFit a = fit_anechoic(truth.data), b = fit_anechoic(truth.data);
    QVERIFY(a.sources == b.sources);
    QVERIFY(a.delays == b.delays);
    QCOMPARE(a.vaf, b.vaf);
  }

  void rejectsBadInput() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, fit_anechoic({}));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             fit_anechoic({Eigen::MatrixXd::Zero(10, 3), Eigen::MatrixXd::Zero(10, 4)}));
    Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(10, 3);
    nan(2, 1) = std::nan("");
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, fit_anechoic({nan}));
  }

  void baselines() {
    const Synthetic truth = make_synthetic(100, 20, 4, 3);
    const auto pca = pca_vaf(truth.data, 8), ica = ica_vaf(truth.data, 8), fou = fourier_vaf(truth.data, 8);
    QCOMPARE(pca.size(), size_t(8));
    for (size_t k = 1; k < 8; ++k) {
      QVERIFY(pca[k] >= pca[k - 1] - 1e-12);
      QVERIFY(fou[k] >= fou[k - 1] - 1e-12);
      QVERIFY(ica[k] <= pca[k] + 1e-9);  // PCA is the best k-dimensional subspace
    }
    QVERIFY(std::abs(ica[7] - pca[7]) < 1e-6);  // all ICs span the PCA subspace
    // The sources have harmonics 1..5 only: five Fourier terms explain all but the noise.
    QVERIFY(fou[4] > 0.999);
    QVERIFY(fou[1] < 0.99);
    // Three delayed sources need more than three PCA components.
    QVERIFY(pca[2] < 0.95);
  }

  void vafDefinition() {
    Eigen::MatrixXd x(4, 1), m(4, 1);
    x << 1, 2, 3, 4;   // mean 2.5, variance sum 5
    m << 1, 2, 3, 3;   // error sum 1
    QCOMPARE(vaf({x}, {m}), 0.8);
    QCOMPARE(vaf({x}, {x}), 1.0);
  }

  void bandaiStylesMeetTheTargets() {
    SYNERGY_REQUIRE_SHARED_DATA();
    LearnOptions o;
    const TrialSet set = build_trials(load_clips(test::bandai_clips("dataset-1_walk_"), o));
    QCOMPARE(set.trials.size(), size_t(15));
    const auto data = trial_cycles(set);
    const AnechoicFit fit = fit_anechoic(data);
    const auto pca = pca_vaf(data, 5);
    QVERIFY2(fit.vaf >= 0.96, qPrintable(QString("VAF %1").arg(fit.vaf)));
    // Better than PCA with one more component (PCA needs 5 to pass it: see docs/learning.md).
    QVERIFY2(fit.vaf > pca[3], qPrintable(QString("VAF %1, PCA-4 %2").arg(fit.vaf).arg(pca[3])));
    // Source 1 has the lowest dominant frequency: the gait frequency itself.
    const Eigen::VectorXd s = fit.sources.col(0);
    double c1 = 0, s1 = 0;
    for (int t = 0; t < s.size(); ++t) {
      c1 += s(t) * std::cos(2 * kPi * t / s.size());
      s1 += s(t) * std::sin(2 * kPi * t / s.size());
    }
    QVERIFY(std::hypot(c1, s1) / s.size() > 0.3);
  }
};

QTEST_GUILESS_MAIN(TestAnechoic)
#include "test_anechoic.moc"
