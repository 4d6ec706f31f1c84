// Anechoic demixing of periodic signals (paper section 2.2, eq. 1):
//
//   x_i^s(t) = sum_j w_ij^s s_j(t - tau_ij)
//
// for trials (styles) s, signals i and sources j. Sources s_j and delays tau_ij are shared by all
// trials; the weights w^s belong to each trial. The data are one cycle per trial, resampled to N
// samples and treated as periodic, so the model is fitted in the Fourier domain, where a delay is
// a phase factor: delays are continuous (fractional samples) and exact.
//
// Algorithm (alternating least squares with restarts, a joint delay search where it stalls, then
// an optional joint refinement):
//   1. starts: 0 from PCA (the first J temporal components, their signs fixed, delays 0); 1 from
//      pure harmonics 1..J with each signal's best-aligned delay (unless `harmonic_start` is
//      off); further ones from PCA with random delays. Every restart runs 30 passes; the best
//      quarter (at least two) are then run to convergence and refined, and the best kept.
//   2. each pass: for every signal and source, the delay that best fits the data — in the
//      first passes, every 10th and before convergence is declared, by a scan over the whole
//      window with all of that signal's weights re-optimised (which frees the other sources from
//      compensating a wrong delay), otherwise by safeguarded Newton steps; all weights by linear
//      least squares; every source's Fourier coefficients by least squares per harmonic; then
//      an extrapolated step (factor pass^(1/3)) when it lowers the residual.
//   3. converged when a pass with a scan changes the residual by less than `tolerance`
//      (relative to the data's energy), or after `max_iterations` passes.
//   4. joint delay search (`joint_delay_search`), for every finalist once it has converged: for
//      each signal, with the sources fixed and the weights eliminated by least squares, the
//      delays of all its sources at once (of every pair of sources when J > 3) chosen from every
//      combination on a grid of at most 100 steps over the window. It leaves optima where two
//      or three delays of a signal are wrong together, which the scans (one delay at a time)
//      cannot. A signal moves only when that explains more than `tolerance` of the data's
//      energy; then 10 passes of the alternation follow, and the search is repeated until no
//      signal moves (at most 20 times); then the alternation runs to convergence.
//   5. refinement (`refine_steps`, off by default): Levenberg-Marquardt on all sources and delays at once with the weights
//      eliminated (Schur complement; weights re-solved after every step, i.e. variable
//      projection), which converges where the alternation crawls along a valley.
// The default delay window is the whole period (+-0.5 cycle): left and right limbs move half a
// cycle apart, and a narrower window makes the fit stand in a sign flip for that shift, which
// fails for joints that are not sinusoidal (3 sources on the 15 Bandai styles, `synergy compare
// --max-sources 3 [--delay-window 0.25]`: VAF 0.961 with +-0.25, 0.967 with +-0.5).
//
// Conventions that remove the model's ambiguities (applied after every iteration and at the end):
//   - every source has unit RMS over the cycle (weights carry the amplitude, in signal units);
//   - the delays of each source have weighted mean zero (weight: sum_s (w_ij^s)^2);
//   - every source's sign makes its largest-magnitude weight positive;
//   - sources are ordered by dominant frequency (harmonic with most power), lowest first, then
//     by power; the paper couples avatars through the lowest-frequency source ("Oc1").
// Delays are stored as fractions of the cycle, |tau| <= delay_window.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace synergy {

struct AnechoicOptions {
  int sources = 3;
  double delay_window = 0.5;  // largest |delay|, as a fraction of the cycle (0.5: any shift)
  int restarts = 6;
  int max_iterations = 150;
  double tolerance = 1e-7;  // relative change of the residual between iterations
  unsigned seed = 1;
  int refine_steps = -1;    // joint Levenberg-Marquardt steps after the alternation (0: none,
                            // -1: the default, kDefaultRefineSteps in anechoic.cpp)
  int only_start = -1;      // >= 0: run only this start (0: PCA, 1: the harmonic start,
                            // r > 1: PCA with the r-th random delays)
  bool joint_delay_search = true;  // false: the alternation alone (no joint search of a signal's
                                   // delays where it stalls)
  bool harmonic_start = true;  // false: start 1 is PCA with random delays too, so that no start
                               // assumes the sources' shape (the synthetic recovery test)
};

struct AnechoicFit {
  Eigen::MatrixXd sources;               // N samples x J sources, unit RMS
  Eigen::MatrixXd delays;                // I signals x J sources, fractions of a cycle
  std::vector<Eigen::MatrixXd> weights;  // per trial: I x J
  double vaf = 0;                        // of the best restart, on the mean-free data
  int iterations = 0;                    // of the best restart
  int best_restart = 0;
  std::vector<double> restart_vaf;       // every restart's final VAF

  int sample_count() const { return static_cast<int>(sources.rows()); }
  int source_count() const { return static_cast<int>(sources.cols()); }
  int signal_count() const { return static_cast<int>(delays.rows()); }
};

// Called with the fraction done (0..1); returning false cancels (fit_anechoic then throws
// Cancelled, util/error.h).
using Progress = std::function<bool(double)>;

// Fits the model to `trials` (each N samples x I signals; the mean of every column is removed
// first). All trials must have the same shape, N >= 8. Deterministic for a given seed.
// Throws std::invalid_argument for inconsistent input.
AnechoicFit fit_anechoic(const std::vector<Eigen::MatrixXd>& trials,
                         const AnechoicOptions& options = {}, const Progress& progress = {});

// The model's reconstruction of every trial (N x I each, zero mean).
std::vector<Eigen::MatrixXd> reconstruct(const AnechoicFit& fit);

// s(t - delay) for a periodic signal sampled at N points, delay in cycles (exact for the
// band-limited signal through its Fourier series).
Eigen::VectorXd delayed(const Eigen::VectorXd& signal, double delay_cycles);

// A source is periodic; the harmonics above those its cycle-averaged data support hold the
// residue of averaging few cycles and make the source jagged. The fewest harmonics 1..H of
// `signal` (N samples, periodic, its mean left out) holding at least `share` of its variance
// (0 < share <= 1; the Nyquist term of an even N never counts), and the signal through
// harmonics 1..H only, its mean kept (and any Nyquist term dropped).
int harmonics_holding(const Eigen::VectorXd& signal, double share);
Eigen::VectorXd through_harmonics(const Eigen::VectorXd& signal, int harmonics);

// Weights of new trials for fixed sources and delays (least squares), e.g. to place a new
// style in an existing model. Returns I x J per trial.
std::vector<Eigen::MatrixXd> fit_weights(const AnechoicFit& fit,
                                         const std::vector<Eigen::MatrixXd>& trials);

}  // namespace synergy
