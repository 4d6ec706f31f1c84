// Maps from an oscillator's phase space to the delayed sources (paper eq. 5 and 6):
//   s~_ij(t) = s_j(t - tau_ij) = f_ij(y_j(t), y_j'(t)),
// learned with libsvm epsilon-SVR (RBF kernel) from M samples of one stationary cycle of the
// oscillator, taken equidistantly in time and aligned in phase with the source cycle (source
// sample 0 at the oscillator's upward zero crossing).
//
// Inputs are normalised, (y / A, y' / (A omega0)) with A the cycle's amplitude, so the maps stay
// valid when omega0 is morphed; the cycle is nearly a unit circle there. Training also uses
// radially scaled copies of the cycle (default radii 0.9, 1, 1.1) with the same targets, and
// inputs further off are moved radially into that annulus before evaluation: a state pushed off
// the cycle by couplings or perturbations maps smoothly to the source value of its phase.
//
// Hyper-parameters by rule (documented, not tuned per data set): M = 50 samples per cycle;
// gamma = 1 / (2 sigma^2) with sigma = one sample spacing on the unit circle (2 pi / M);
// C = 10 x the target's range; epsilon = 0.2 % of the target's range. The fit is reported on the
// states halfway between the training samples (residual_rms), where interpolation errors show.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "drive/oscillator.h"

namespace synergy {

struct PhaseMapOptions {
  int samples = 50;  // M samples of the cycle
  std::vector<double> radii = {0.9, 1.0, 1.1};
  double sigma_spacings = 1.0;
  double c_factor = 10;
  double epsilon_fraction = 0.002;
  // libsvm's stopping tolerance (its default). 1e-4 takes 4 times the iterations for maps that
  // differ by at most 4.4e-3 of the source's SD, below the fit's own error (docs/drive.md).
  double tolerance = 1e-3;
  // Tabulated evaluator (predict_table): nodes in the direction of the clamped input (a
  // multiple of 256, the radius table's resolution, so table intervals never straddle one of
  // its kinks) and in its relative radius across the annulus (>= 2).
  int table_phases = 512;
  int table_radii = 9;
  // Threads that train the signals' SVRs (0: one per core). The maps are the same for any count.
  int threads = 0;
};

// Largest difference between the tabulated and the kernel evaluator, relative to the source's
// standard deviation, over sampled inputs.
struct TableError {
  double annulus = 0;  // inputs inside the trained annulus (every radius in it)
  double beyond = 0;   // inputs off it (radii 0.05 .. 5 of the cycle's), clamped by both
  int inputs = 0;      // how many inputs were compared (per region)
};

// The maps of ONE oscillator: every signal's delayed copy of that oscillator's source.
class PhaseMaps {
 public:
  // `source`: one cycle of s_j (N samples); `delays`: tau_ij for every signal i (cycles);
  // `oscillator`: its parameters (the cycle is simulated to get the training inputs).
  // Throws std::invalid_argument on inconsistent input, std::runtime_error if libsvm fails.
  PhaseMaps(const Eigen::VectorXd& source, const Eigen::VectorXd& delays, const VdpParams& oscillator,
            const PhaseMapOptions& options = {});
  ~PhaseMaps();
  PhaseMaps(PhaseMaps&&) noexcept;
  PhaseMaps& operator=(PhaseMaps&&) noexcept;

  int signal_count() const;
  double amplitude() const;  // A of the training cycle

  // Normalised input of an oscillator state (omega0 of the state's oscillator, which may differ
  // from the training one when morphed).
  Eigen::Vector2d normalise(const OscState& s, double omega0) const;

  // The input moved radially into the trained annulus (the maps depend on the phase only).
  Eigen::Vector2d clamp(const Eigen::Vector2d& input) const;

  // libsvm's own prediction of map i (reference; slow). Inputs are clamped first.
  double predict_libsvm(int signal, const Eigen::Vector2d& input) const;
  // All maps at once, sharing the kernel values (every map was trained on the same inputs):
  // equals predict_libsvm to rounding. `out` gets one value per signal.
  void predict(const Eigen::Vector2d& input, Eigen::Ref<Eigen::VectorXd> out) const;

  // Tabulated evaluator for crowds: predict's values at a grid of directions x relative radii
  // of the clamped input (built with the maps), cubic Hermite in the direction (values and
  // derivatives) and cubic (Lagrange, 4 nodes) in the radius, stored in 16 bits. Differs from
  // predict by at most table_error(); no allocation, about 7x faster than predict and 450x
  // than svm_predict per map (`synergy bench maps`). `out` gets one value per signal.
  void predict_table(const Eigen::Vector2d& input, double* out) const;
  void predict_table(const Eigen::Vector2d& input, Eigen::Ref<Eigen::VectorXd> out) const;
  // predict_table of several maps at once, maps[j] at inputs[j] into outs[j] (the same values):
  // faster than one after the other (their scalar set-ups overlap). What the crowds use.
  static void predict_tables(const std::vector<PhaseMaps>& maps, const Eigen::Vector2d* inputs,
                             double* const* outs);
  // Measures predict_table against predict on `inputs` directions x radii (deterministic).
  TableError table_error(int inputs = 20000) const;
  double source_sd() const;  // of the source the maps were trained on
  std::size_t table_bytes() const;

  // Fit on the cycle: residual RMS of every map, on the states halfway between the training
  // samples, relative to the source's standard deviation; the training targets and the
  // predictions on the training states, for plots.
  Eigen::VectorXd residual_rms() const;
  Eigen::MatrixXd targets() const;      // M x I on the unit-radius cycle
  Eigen::Vector2d cycle_input(int sample) const;  // normalised state of cycle sample l
  int cycle_samples() const;                      // M
  // The oscillator state (not normalised) at cycle sample l for an oscillator at `omega0`:
  // where to start it so that it is at that phase of the sources.
  OscState cycle_state(int sample, double omega0) const;
  Eigen::MatrixXd predictions() const;  // M x I (predict on the same inputs)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace synergy
