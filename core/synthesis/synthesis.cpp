#include "synthesis/synthesis.h"

#include <algorithm>
#include <array>
#include <numbers>
#include <stdexcept>

#include "mocap/rotation.h"
#include "synergy/anechoic.h"
#include "synergy/vaf.h"

namespace synergy {

Eigen::MatrixXd model_cycle(const Model& m, int s) {
  AnechoicFit fit;
  fit.sources = m.sources;
  fit.delays = m.delays;
  fit.weights = {m.styles.at(static_cast<size_t>(s)).weights};
  return reconstruct(fit)[0].rowwise() + m.styles[static_cast<size_t>(s)].means.transpose();
}

StyleFit fit_style_onto(const Model& m, const Eigen::MatrixXd& cycle) {
  const int n = m.sample_count(), signals = m.signal_count(), sources = m.source_count();
  if (cycle.rows() != n || cycle.cols() != signals)
    throw std::invalid_argument("fit_style_onto: expected a cycle of " + std::to_string(n) + " samples x " +
                                std::to_string(signals) + " signals (the model's), found " +
                                std::to_string(cycle.rows()) + " x " + std::to_string(cycle.cols()));
  StyleFit f;
  f.weights.resize(signals, sources);
  f.means.resize(signals);
  f.cycle.resize(n, signals);
  Eigen::MatrixXd a(n, sources + 1);
  for (int i = 0; i < signals; ++i) {
    for (int j = 0; j < sources; ++j) a.col(j) = delayed(m.sources.col(j), m.delays(i, j));
    a.col(sources).setOnes();
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(cycle.col(i));
    f.weights.row(i) = x.head(sources).transpose();
    f.means(i) = x(sources);
    f.cycle.col(i) = a * x;
  }
  f.vaf = vaf({cycle}, {f.cycle});
  return f;
}

Eigen::MatrixXd maps_cycle(const std::vector<PhaseMaps>& maps, const StyleMix& mix, int samples) {
  Eigen::MatrixXd cycle(samples, mix.means.size());
  std::vector<OscState> st(maps.size());
  Eigen::VectorXd x(mix.means.size());
  Eigen::MatrixXd scratch;
  for (int k = 0; k < samples; ++k) {
    for (size_t j = 0; j < maps.size(); ++j) {
      // Phase k / samples lies between two of the M cycle samples: interpolated between them
      // (the maps read the phase only). Rounded down to a sample instead, a cycle of more
      // samples than M repeated states and walked in steps, its heading changing from cycle
      // to cycle by degrees (straight_beta, fed such cycles, missed the drift it cancels).
      const int m = maps[j].cycle_samples();
      const long long scaled = static_cast<long long>(k) * m;
      const int s0 = static_cast<int>(scaled / samples % m);
      const double f = static_cast<double>(scaled % samples) / samples;
      const OscState a = maps[j].cycle_state(s0, mix.omega0),
                     b = maps[j].cycle_state((s0 + 1) % m, mix.omega0);
      st[j] = {a.y + f * (b.y - a.y), a.v + f * (b.v - a.v)};
    }
    joint_signals_table(maps, mix, st, x, scratch);
    cycle.row(k) = x.transpose();
  }
  return cycle;
}

StyleMix style_mix(const Model& model, int style, const DriveParameters& drive) {
  if (style < 0 || style >= static_cast<int>(model.styles.size()))
    throw std::out_of_range("style_mix: expected a style index below " + std::to_string(model.styles.size()) +
                            " (the model's style count), found " + std::to_string(style));
  const StyleModel& s = model.styles[static_cast<size_t>(style)];
  const double travel = s.travel_deg * std::numbers::pi / 180;
  return {s.weights, s.means, omega0_for_period(1.0 / s.frequency_hz, drive.lambda, drive.k),
          Eigen::Vector2d(std::cos(travel), std::sin(travel))};
}

StyleMix morph(const StyleMix& a, const StyleMix& b, double mu) {
  return {mu * a.weights + (1 - mu) * b.weights, mu * a.means + (1 - mu) * b.means,
          mu * a.omega0 + (1 - mu) * b.omega0, mu * a.travel + (1 - mu) * b.travel};
}

StyleMix balanced_mix(const StyleMix& e, const StyleMix& l, const StyleMix& r, double beta) {
  beta = std::clamp(beta, -1.0, 1.0);
  const double we = 0.75, wl = (1 + beta) / 8, wr = (1 - beta) / 8;
  return {we * e.weights + wl * l.weights + wr * r.weights, we * e.means + wl * l.means + wr * r.means,
          we * e.omega0 + wl * l.omega0 + wr * r.omega0, we * e.travel + wl * l.travel + wr * r.travel};
}

StyleMix turn_mix(const StyleMix& balanced, const StyleMix& left, const StyleMix& right, double turn) {
  turn = std::clamp(turn, -1.0, 1.0);
  return turn >= 0 ? morph(left, balanced, turn) : morph(right, balanced, -turn);
}

std::vector<PhaseMaps> train_maps(const Model& model, const StyleMix& reference,
                                  const DriveParameters& drive) {
  std::vector<PhaseMaps> maps;
  const VdpParams osc{drive.lambda, drive.k, reference.omega0};
  for (int j = 0; j < model.source_count(); ++j)
    maps.emplace_back(model.sources.col(j), model.delays.col(j), osc);
  return maps;
}

void joint_signals(const std::vector<PhaseMaps>& maps, const StyleMix& mix,
                   const std::vector<OscState>& states, Eigen::Ref<Eigen::VectorXd> out,
                   Eigen::MatrixXd& scratch) {
  const int J = static_cast<int>(maps.size());
  const int I = maps.empty() ? 0 : maps[0].signal_count();
  scratch.resize(I, J);
  for (int j = 0; j < J; ++j)
    maps[j].predict(maps[j].normalise(states[static_cast<size_t>(j)], mix.omega0), scratch.col(j));
  out = mix.means + (mix.weights.cwiseProduct(scratch)).rowwise().sum();
}

void joint_signals_table(const std::vector<PhaseMaps>& maps, const StyleMix& mix,
                         const std::vector<OscState>& states, Eigen::Ref<Eigen::VectorXd> out,
                         Eigen::MatrixXd& scratch) {
  const int J = static_cast<int>(maps.size());
  const int I = maps.empty() ? 0 : maps[0].signal_count();
  if (scratch.rows() != I || scratch.cols() != J) scratch.resize(I, J);
  constexpr int kStack = 8;
  std::array<Eigen::Vector2d, kStack> inputs;
  std::array<double*, kStack> outs;
  if (J <= kStack) {
    for (int j = 0; j < J; ++j) {
      inputs[static_cast<size_t>(j)] =
          maps[j].normalise(states[static_cast<size_t>(j)], mix.omega0);
      outs[static_cast<size_t>(j)] = scratch.col(j).data();
    }
    PhaseMaps::predict_tables(maps, inputs.data(), outs.data());
  } else {
    for (int j = 0; j < J; ++j)
      maps[j].predict_table(maps[j].normalise(states[static_cast<size_t>(j)], mix.omega0),
                            scratch.col(j).data());
  }
  // Eq. 7 column by column (both matrices are column-major I x J). Here, not in predict_table's
  // AVX2 build, where the compiler would fuse the multiply-adds and change their rounding.
  out = mix.means;
  for (int j = 0; j < J; ++j) out.array() += mix.weights.col(j).array() * scratch.col(j).array();
}

void pose_frame(const Model& model, const Eigen::VectorXd& x, const Eigen::Vector2d& ground,
                double heading, Clip& clip, int frame) {
  const int up = model.up_axis;
  const int n = clip.joint_count();
  if (x.size() < static_cast<Eigen::Index>(3 * model.joints.size() + 1))
    throw std::invalid_argument("pose_frame: expected " + std::to_string(3 * model.joints.size() + 1) +
                                " signals or more (3 per rotating joint and the pelvis height), found " +
                                std::to_string(x.size()));
  if (n == 0) return;
  Eigen::Quaterniond* R = &clip.rotation(frame, 0);
  Eigen::Vector3d* T = &clip.translation(frame, 0);
  const Joint* joints = model.skeleton.joints.data();
  for (int j = 0; j < n; ++j) {
    R[j] = Eigen::Quaterniond::Identity();
    // A crowd's frames keep their offsets from step to step: not rewriting them leaves their
    // memory clean (nothing to write back).
    if (T[j] != joints[j].offset) T[j] = joints[j].offset;
  }
  const double* v = x.data();
  for (size_t k = 0; k < model.joints.size(); ++k) {
    const int j = model.joints[k];
    Eigen::Quaterniond q = model.reference_rotations[k] *
                           quat_exp(Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]));
    if (j == model.pelvis) q = rotation_about(up, heading) * q;  // joints above it are at rest
    R[j] = q;
  }
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p((up + 1) % 3) = ground.x();
  p((up + 2) % 3) = ground.y();
  p(up) = x(x.size() - 1) * model.hip_height;
  T[model.pelvis] = p;
}

}  // namespace synergy
