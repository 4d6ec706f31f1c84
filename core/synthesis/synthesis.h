// From oscillator states to joint angles and a posed skeleton (paper eq. 7, 9 and 10).
//
//   x_i = m_i + sum_j w_ij f_ij(y_j, y_j')      (eq. 7, with the phase maps of core/drive)
//
// Style morphing interpolates weights, means and omega0 between two styles (eq. 9, 10).
// Joint signals become rotations q = q_ref exp(v); the pelvis signal is its orientation relative
// to the heading, and the height signal times the hip height is the pelvis height.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "drive/oscillator.h"
#include "drive/phase_map.h"
#include "mocap/clip.h"
#include "model/model.h"

namespace synergy {

// Weights, means and eigenfrequency of a (possibly morphed) style.
struct StyleMix {
  Eigen::MatrixXd weights;  // I x J
  Eigen::VectorXd means;    // I
  double omega0 = 0;        // rad/s
  // The direction of travel relative to the heading (x along it, y to its left), blended like
  // the rest: (1, 0) for a forward walk, (-1, 0) backwards (StyleModel::travel_deg), shorter
  // where the blend's gaits travel in different directions. The propagation's swing test
  // (propagation.h) looks along its direction.
  Eigen::Vector2d travel{1, 0};
};

// The oscillator parameters of the synthesis (the same lambda and k for every source).
struct DriveParameters {
  double lambda = 2.0;
  double k = 1.0;
};

// A style of the model as a mix, with omega0 giving its captured gait period.
StyleMix style_mix(const Model& model, int style, const DriveParameters& drive = {});

// Eq. 9-10: mu = 1 gives a, mu = 0 gives b (the paper's convention).
StyleMix morph(const StyleMix& a, const StyleMix& b, double mu);

// Eq. 14: the balanced mixture of straight (emotional) walking with curved walking to the left
// and right, 3/4 straight + 1/8 (1 + beta) left + 1/8 (1 - beta) right; beta in [-1, 1] balances
// the left-right declination of a style.
StyleMix balanced_mix(const StyleMix& straight, const StyleMix& left, const StyleMix& right,
                      double beta);

// Turning by morphing (section 4.3): turn in [-1, 1] (positive = left) moves piecewise linearly
// from the balanced mixture (0) to pure left (1) or pure right (-1) walking.
StyleMix turn_mix(const StyleMix& balanced, const StyleMix& left, const StyleMix& right, double turn);

// The phase maps of every source of the model, trained on the oscillator of `reference` (whose
// normalised cycle the maps are valid for at any omega0). Throws as PhaseMaps does.
std::vector<PhaseMaps> train_maps(const Model& model, const StyleMix& reference,
                                  const DriveParameters& drive = {});

// Joint signals (I) from the three oscillators' states (eq. 7).
void joint_signals(const std::vector<PhaseMaps>& maps, const StyleMix& mix,
                   const std::vector<OscState>& states, Eigen::Ref<Eigen::VectorXd> out,
                   Eigen::MatrixXd& scratch);

// The same with the tabulated maps (PhaseMaps::predict_table, within its measured table_error of
// joint_signals' maps): what the crowd runtimes use. No allocation once `scratch` has its size.
void joint_signals_table(const std::vector<PhaseMaps>& maps, const StyleMix& mix,
                         const std::vector<OscState>& states, Eigen::Ref<Eigen::VectorXd> out,
                         Eigen::MatrixXd& scratch);

// Eq. 1: the model's cycle of style `style`, m_i + sum_j w_ij s_j(t - tau_ij) (N x I).
Eigen::MatrixXd model_cycle(const Model& model, int style);

// A cycle the model did not learn, on the model's sources and delays: per signal i the weights
// w_ij and mean m_i that fit cycle(:, i) best in least squares, x_i(t) = m_i + sum_j w_ij
// s_j(t - tau_ij) (eq. 1 with the sources and delays held). `cycle`: N x I with means, the
// model's samples and signals (std::invalid_argument otherwise). What the model's synergies can
// make of a new walk, and the weights a new style would get.
struct StyleFit {
  Eigen::MatrixXd weights;  // I x J
  Eigen::VectorXd means;    // I
  Eigen::MatrixXd cycle;    // N x I, the fit's reconstruction with means
  double vaf = 0;           // of the reconstruction against `cycle`
};
StyleFit fit_style_onto(const Model& model, const Eigen::MatrixXd& cycle);

// One cycle of joint signals (samples x I) from the tabulated maps along their oscillators'
// limit cycles (joint_signals_table at `samples` equidistant phases): what a runtime plays.
Eigen::MatrixXd maps_cycle(const std::vector<PhaseMaps>& maps, const StyleMix& mix, int samples);

// Writes one frame of `clip` (whose skeleton is the model's) from joint signals, with the pelvis
// at floor position `ground` (the two non-up axes) and heading `heading_rad`.
void pose_frame(const Model& model, const Eigen::VectorXd& signals, const Eigen::Vector2d& ground,
                double heading_rad, Clip& clip, int frame);

}  // namespace synergy
