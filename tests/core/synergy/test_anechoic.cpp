// Anechoic demixing: recovery of known sources, delays and weights from starts that do not know
// them; conventions; determinism; the baselines; and the targets on the Bandai styles.
#include <QtTest>
#include <algorithm>
#include <array>
#include <complex>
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
constexpr int kHarmonics = 5;  // the synthetic sources' highest harmonic
// The recovery test's data sets (chosen before any was fitted: the first three).
constexpr unsigned kRecoverySeeds[] = {1, 2, 3};

struct Synthetic {
  Eigen::MatrixXd sources;  // N x J, zero mean, unit RMS (the learner's convention)
  Eigen::MatrixXd delays;   // I x J, cycles
  std::vector<Eigen::MatrixXd> weights, data;
  double noise_sd = 0;      // per sample
};

// Known sources, delays and weights, and data made from them with noise:
//   - every source is a random smooth periodic signal: harmonics 1..5, each with a random phase
//     and a random amplitude in 0.5 .. 1 over sqrt(h), so no harmonic holds more than about
//     three quarters of a source's power (no source is a pure harmonic) and the sources are not
//     orthogonal at any shift (syntheticSourcesAreNotAnyStart checks both);
//   - delays uniform over the whole cycle (-0.5 .. 0.5), weights uniform in -1 .. 1;
//   - Gaussian noise of SD `noise` x the RMS of all the noise-free data, in every sample.
Synthetic make_synthetic(int N = 100, int I = 30, int S = 6, unsigned seed = 1, double noise = 0.01,
                         double delay_range = 0.5) {
  const int J = 3;
  Synthetic s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> d(-delay_range, delay_range), w(-1.0, 1.0), amplitudes(0.5, 1.0), phases(0, 2 * kPi);
  s.sources = Eigen::MatrixXd::Zero(N, J);
  for (int j = 0; j < J; ++j) {
    for (int h = 1; h <= kHarmonics; ++h) {
      const double amplitude = amplitudes(rng) / std::sqrt(h), phase = phases(rng);
      for (int t = 0; t < N; ++t) s.sources(t, j) += amplitude * std::cos(2 * kPi * h * t / N + phase);
    }
    s.sources.col(j) /= std::sqrt(s.sources.col(j).squaredNorm() / N);
  }
  s.delays.resize(I, J);
  for (int i = 0; i < I; ++i)
    for (int j = 0; j < J; ++j) s.delays(i, j) = d(rng);
  double energy = 0;
  for (int k = 0; k < S; ++k) {
    Eigen::MatrixXd W(I, J);
    for (int i = 0; i < I; ++i)
      for (int j = 0; j < J; ++j) W(i, j) = w(rng);
    s.weights.push_back(W);
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(N, I);
    for (int i = 0; i < I; ++i)
      for (int j = 0; j < J; ++j) x.col(i) += W(i, j) * delayed(s.sources.col(j), s.delays(i, j));
    energy += x.squaredNorm();
    s.data.push_back(x);
  }
  s.noise_sd = noise * std::sqrt(energy / (static_cast<double>(S) * N * I));
  for (auto& x : s.data)
    for (int t = 0; t < N; ++t)
      for (int i = 0; i < I; ++i) x(t, i) += s.noise_sd * gauss(rng);
  return s;
}

// The truth as a fit, to measure what the model explains with the true parameters.
AnechoicFit as_fit(const Synthetic& s) {
  AnechoicFit f;
  f.sources = s.sources;
  f.delays = s.delays;
  f.weights = s.weights;
  return f;
}

double circular_distance(double a, double b) {  // cycles
  return std::abs(std::remainder(a - b, 1.0));
}

// Harmonics 1..K of a periodic signal (exp(-i w t) convention).
std::vector<std::complex<double>> spectrum(const Eigen::VectorXd& x) {
  const int N = static_cast<int>(x.size());
  std::vector<std::complex<double>> X(static_cast<size_t>((N - 1) / 2));
  for (size_t h = 0; h < X.size(); ++h)
    for (int t = 0; t < N; ++t) X[h] += x(t) * std::polar(1.0, -2 * kPi * static_cast<double>(h + 1) * t / N);
  return X;
}

// Correlation of a(t) with b(t - shift), shift in cycles, through the spectra (Parseval); the
// signals' means do not enter.
double shifted_correlation(const std::vector<std::complex<double>>& A, const std::vector<std::complex<double>>& B,
                           double shift) {
  double dot = 0, aa = 0, bb = 0;
  for (size_t h = 0; h < A.size(); ++h) {
    const std::complex<double> b = B[h] * std::polar(1.0, -2 * kPi * static_cast<double>(h + 1) * shift);
    dot += (A[h] * std::conj(b)).real();
    aa += std::norm(A[h]);
    bb += std::norm(B[h]);
  }
  return dot / std::sqrt(aa * bb);
}

struct Alignment {
  double correlation = 0;  // signed, at the best shift
  double shift = 0;        // cycles: a(t) ~ sign * b(t - shift)
};

// The shift that maximises |correlation| of a(t) with b(t - shift): a 2000-point scan of the
// cycle, then golden-section search around the best point (to 1e-9 cycle).
Alignment align(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const auto A = spectrum(a), B = spectrum(b);
  auto score = [&](double sh) { return std::abs(shifted_correlation(A, B, sh)); };
  const int grid = 2000;
  double best = -1, at = 0;
  for (int g = 0; g < grid; ++g) {
    const double sh = -0.5 + static_cast<double>(g) / grid;
    if (score(sh) > best) best = score(sh), at = sh;
  }
  double lo = at - 1.0 / grid, hi = at + 1.0 / grid;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  while (hi - lo > 1e-9) {
    const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
    if (score(m1) > score(m2)) hi = m2;
    else lo = m1;
  }
  const double sh = 0.5 * (lo + hi);
  return {shifted_correlation(A, B, sh), sh};
}

// The SDs that the noise gives signal i's weights and delays when that signal is fitted with
// the sources known: the least-squares covariance noise_sd^2 (A^T A)^-1 of its S x J weights and
// J delays, with A the model's derivatives at the truth (the sources, fitted from all signals
// and trials, add little). Returns the SDs, weights first (trial-major), then the J delays in
// samples.
Eigen::VectorXd parameter_sd(const Synthetic& truth, int i) {
  const int N = static_cast<int>(truth.sources.rows()), J = static_cast<int>(truth.sources.cols());
  const int S = static_cast<int>(truth.weights.size());
  const double eps = 1e-4;  // cycles: central differences of a band-limited signal
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S) * N, S * J + J);
  for (int j = 0; j < J; ++j) {
    const Eigen::VectorXd s = delayed(truth.sources.col(j), truth.delays(i, j));
    const Eigen::VectorXd ds = (delayed(truth.sources.col(j), truth.delays(i, j) + eps / N) -
                                delayed(truth.sources.col(j), truth.delays(i, j) - eps / N)) / (2 * eps);
    for (int k = 0; k < S; ++k) {
      A.block(static_cast<Eigen::Index>(k) * N, k * J + j, N, 1) = s;
      A.block(static_cast<Eigen::Index>(k) * N, S * J + j, N, 1) = truth.weights[k](i, j) * ds;
    }
  }
  const Eigen::MatrixXd covariance = (A.transpose() * A).inverse() * truth.noise_sd * truth.noise_sd;
  return covariance.diagonal().cwiseSqrt();
}

// How a fit compares with the truth, after matching every true source to a fitted one (the
// permutation with the largest sum of |correlation| over shifts) and undoing each source's
// shift and sign, the ambiguities of the model.
struct Recovery {
  std::array<double, 3> source_correlation{};  // |correlation| of the matched sources
  std::array<double, 3> weight_correlation{};  // of the sign-corrected weights, all trials and signals
  double worst_weight_sd = 0;   // largest |fitted - true| weight, in its noise SD (parameter_sd)
  double worst_delay_sd = 0;    // the same for the delays
  double worst_delay_samples = 0;
};

Recovery compare(const Synthetic& truth, const AnechoicFit& fit) {
  const int N = static_cast<int>(truth.sources.rows()), J = 3, I = static_cast<int>(truth.delays.rows());
  const int S = static_cast<int>(truth.weights.size());
  Alignment al[3][3];
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < J; ++k) al[j][k] = align(truth.sources.col(j), fit.sources.col(k));
  std::array<int, 3> perm{0, 1, 2}, match = perm;
  double best = -1;
  do {
    double sum = 0;
    for (int j = 0; j < J; ++j) sum += std::abs(al[j][perm[j]].correlation);
    if (sum > best) best = sum, match = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::vector<Eigen::VectorXd> sd;
  for (int i = 0; i < I; ++i) sd.push_back(parameter_sd(truth, i));
  Recovery r;
  for (int j = 0; j < J; ++j) {
    const int k = match[j];
    const Alignment a = al[j][k];
    const double sign = a.correlation < 0 ? -1 : 1;
    r.source_correlation[j] = std::abs(a.correlation);
    // Weights: fitted = sign x true (both sources have unit RMS). Delays: truth(t) =
    // sign x fit(t - shift), so the true delay is the fitted one minus the shift.
    Eigen::VectorXd t(S * I), f(S * I);
    for (int i = 0; i < I; ++i) {
      for (int s = 0; s < S; ++s) {
        t(s * I + i) = truth.weights[s](i, j);
        f(s * I + i) = sign * fit.weights[s](i, k);
        r.worst_weight_sd = std::max(r.worst_weight_sd, std::abs(t(s * I + i) - f(s * I + i)) / sd[i](s * J + j));
      }
      const double err = circular_distance(truth.delays(i, j), fit.delays(i, k) - a.shift) * N;
      r.worst_delay_samples = std::max(r.worst_delay_samples, err);
      r.worst_delay_sd = std::max(r.worst_delay_sd, err / sd[i](S * J + j));
    }
    const Eigen::VectorXd tc = t.array() - t.mean(), fc = f.array() - f.mean();
    r.weight_correlation[j] = tc.dot(fc) / (tc.norm() * fc.norm());
  }
  return r;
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

  // The harmonics that hold a share of a periodic signal's variance, and the signal through them.
  void harmonicsHoldingAShare() {
    const int n = 100;
    Eigen::VectorXd x(n);
    for (int t = 0; t < n; ++t) {
      const double a = 2 * std::numbers::pi * t / n;
      x(t) = 3 + std::sin(a) + 0.01 * std::cos(5 * a);  // variance 0.5 and 0.00005
    }
    QCOMPARE(harmonics_holding(x, 0.9999), 1);  // 0.5 / 0.50005 = 0.99990001
    QCOMPARE(harmonics_holding(x, 0.99995), 5);
    QCOMPARE(harmonics_holding(x, 1.0), 5);
    const Eigen::VectorXd one = through_harmonics(x, 1), five = through_harmonics(x, 5);
    for (int t = 0; t < n; ++t) {
      const double a = 2 * std::numbers::pi * t / n;
      QVERIFY(std::abs(one(t) - (3 + std::sin(a))) < 1e-12);
      QVERIFY(std::abs(five(t) - x(t)) < 1e-12);
    }
  }

  void syntheticSourcesAreNotAnyStart() {
    // The premise of the recovery test: no start of the learner is the truth. No source is a
    // pure harmonic (the harmonic start's sources): the correlation with one at any shift is the
    // square root of the power that harmonic holds, at most about 0.87 by construction; and the
    // sources are not orthogonal: some pair correlates above 0.3 at some shift.
    for (unsigned seed : kRecoverySeeds) {
      const Synthetic truth = make_synthetic(100, 30, 6, seed);
      const int N = static_cast<int>(truth.sources.rows());
      double harmonic = 0, pair = 0;
      for (int j = 0; j < 3; ++j) {
        for (int h = 1; h <= kHarmonics; ++h) {
          Eigen::VectorXd c(N);
          for (int t = 0; t < N; ++t) c(t) = std::cos(2 * kPi * h * t / N);
          harmonic = std::max(harmonic, std::abs(align(truth.sources.col(j), c).correlation));
        }
        for (int k = j + 1; k < 3; ++k)
          pair = std::max(pair, std::abs(align(truth.sources.col(j), truth.sources.col(k)).correlation));
      }
      qInfo("seed %u: largest |correlation| over shifts %.3f with a pure harmonic, %.3f between two sources", seed,
            harmonic, pair);
      QVERIFY2(harmonic < 0.9, qPrintable(QString::number(harmonic)));
      QVERIFY2(pair > 0.3, qPrintable(QString::number(pair)));
    }
  }

  void recoversKnownSourcesDelaysWeights_data() {
    QTest::addColumn<unsigned>("seed");
    for (unsigned seed : kRecoverySeeds) QTest::addRow("seed %u", seed) << seed;
  }

  // 3 sources, 30 signals, 6 trials, 1 % noise, fitted from PCA and random starts only (the
  // harmonic start off; the default 6 restarts otherwise).
  void recoversKnownSourcesDelaysWeights() {
    QFETCH(unsigned, seed);
    const Synthetic truth = make_synthetic(100, 30, 6, seed);
    AnechoicOptions o;
    o.harmonic_start = false;
    QElapsedTimer clock;
    clock.start();
    const AnechoicFit fit = fit_anechoic(truth.data, o);
    const double seconds = static_cast<double>(clock.elapsed()) / 1000;
    const double truth_vaf = vaf(remove_means(truth.data), reconstruct(as_fit(truth)));
    const Recovery r = compare(truth, fit);
    QStringList restarts;
    for (double v : fit.restart_vaf) restarts << QString::number(v, 'f', 5);
    qInfo("VAF %.7f, the truth's %.7f (restarts %s; %.1f s)", fit.vaf, truth_vaf, qPrintable(restarts.join(' ')),
          seconds);
    qInfo("|r| of the sources %.6f %.6f %.6f, r of the weights %.6f %.6f %.6f; largest error of a weight %.2f SD, "
          "of a delay %.2f SD (%.4f samples)",
          r.source_correlation[0], r.source_correlation[1], r.source_correlation[2], r.weight_correlation[0],
          r.weight_correlation[1], r.weight_correlation[2], r.worst_weight_sd, r.worst_delay_sd,
          r.worst_delay_samples);
    // The truth is one point of the model, so the least-squares optimum explains at least as
    // much; the slack is ten times the solver's convergence tolerance (relative residual change).
    QVERIFY2(fit.vaf >= truth_vaf - 10 * o.tolerance, qPrintable(QString("%1 < %2").arg(fit.vaf).arg(truth_vaf)));
    for (int j = 0; j < 3; ++j) {
      // The bar for sources and weights, after order, shift and sign are matched.
      QVERIFY2(r.source_correlation[j] >= 0.99, qPrintable(QString::number(r.source_correlation[j])));
      QVERIFY2(r.weight_correlation[j] >= 0.99, qPrintable(QString::number(r.weight_correlation[j])));
    }
    // Every weight and delay within 6 of its noise SDs: the largest of 540 weight (90 delay)
    // errors drawn from a normal distribution exceeds 5 SD with a chance below 3e-4; from 5 to 6
    // is room for the sources' own error, which parameter_sd leaves out.
    QVERIFY2(r.worst_weight_sd <= 6, qPrintable(QString::number(r.worst_weight_sd)));
    QVERIFY2(r.worst_delay_sd <= 6, qPrintable(QString::number(r.worst_delay_sd)));
  }

  void alternationAloneStopsShort_data() { recoversKnownSourcesDelaysWeights_data(); }

  // The premise of the recovery test's VAF bar: on the same data and starts, the alternation
  // without the joint delay search stops in a local optimum below the truth's fit (the slack as
  // in the recovery test), so that bar tests the joint search.
  void alternationAloneStopsShort() {
    QFETCH(unsigned, seed);
    const Synthetic truth = make_synthetic(100, 30, 6, seed);
    AnechoicOptions o;
    o.harmonic_start = false;
    o.joint_delay_search = false;
    const AnechoicFit fit = fit_anechoic(truth.data, o);
    const double truth_vaf = vaf(remove_means(truth.data), reconstruct(as_fit(truth)));
    const Recovery r = compare(truth, fit);
    qInfo("without the joint delay search: VAF %.7f, the truth's %.7f; largest error of a delay %.1f samples", fit.vaf,
          truth_vaf, r.worst_delay_samples);
    QVERIFY2(fit.vaf < truth_vaf - 10 * o.tolerance, qPrintable(QString("%1 >= %2").arg(fit.vaf).arg(truth_vaf)));
  }

  void refinementClimbsAndKeepsAnOptimum() {
    // Four alternating passes (without the joint delay search, which would add its own) leave
    // the fit short of an optimum; the joint Levenberg-Marquardt steps on all sources and delays
    // (weights eliminated) climb from there; from a converged fit they do not lose anything (a
    // step is taken only when it lowers the residual, so the VAF may differ by rounding alone).
    const Synthetic truth = make_synthetic();
    AnechoicOptions o;
    o.restarts = 1;
    o.max_iterations = 4;
    o.refine_steps = 0;
    o.joint_delay_search = false;
    const AnechoicFit coarse = fit_anechoic(truth.data, o);
    o.refine_steps = 60;
    const AnechoicFit refined = fit_anechoic(truth.data, o);
    o = AnechoicOptions{};  // all restarts, to convergence
    o.refine_steps = 0;
    const AnechoicFit converged = fit_anechoic(truth.data, o);
    o.refine_steps = 20;
    const AnechoicFit polished = fit_anechoic(truth.data, o);
    qInfo("4 passes %.6f, refined %.6f; converged %.8f, polished %.8f", coarse.vaf, refined.vaf, converged.vaf,
          polished.vaf);
    QVERIFY2(refined.vaf > coarse.vaf, qPrintable(QString("%1 -> %2").arg(coarse.vaf).arg(refined.vaf)));
    QVERIFY2(polished.vaf >= converged.vaf - 1e-12,
             qPrintable(QString("%1 -> %2").arg(converged.vaf).arg(polished.vaf)));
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
      // Centred before the last least-squares update of the weights, which changes them by what
      // the last pass did: zero to well within a tenth of a sample (1/800 cycle here).
      QVERIFY2(std::abs(num / den) < 1.0 / 800, qPrintable(QString::number(num / den)));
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
    // The sources have harmonics 1..5 only: five Fourier terms leave the noise, 1e-4 of the
    // variance at 1 % noise (0.999: ten times that). Harmonics 3..5 hold at least 11 % of every
    // source's power by construction (amplitudes 0.5 .. 1 over sqrt(h)): two terms cannot
    // explain 90 %.
    QVERIFY(fou[4] > 0.999);
    QVERIFY(fou[1] < 0.9);
    // A delayed source spans the cosine and sine of every harmonic it has (10 dimensions for
    // 5 harmonics): three PCA components cannot hold three such sources.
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
    // The paper's figure: "> 96 %" with three sources.
    QVERIFY2(fit.vaf >= 0.96, qPrintable(QString("VAF %1").arg(fit.vaf)));
    // Better than PCA with one more component (PCA needs 5 to pass it: see docs/learning.md).
    QVERIFY2(fit.vaf > pca[3], qPrintable(QString("VAF %1, PCA-4 %2").arg(fit.vaf).arg(pca[3])));
    // Source 1 has the lowest dominant frequency: the gait frequency itself (harmonic 1 holds
    // the most power).
    const auto X = spectrum(fit.sources.col(0));
    const auto dominant = std::max_element(X.begin(), X.end(), [](auto a, auto b) { return std::norm(a) < std::norm(b); });
    QCOMPARE(dominant - X.begin(), 0);
  }
};

QTEST_GUILESS_MAIN(TestAnechoic)
#include "test_anechoic.moc"
