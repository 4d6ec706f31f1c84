// Propagation over the floor (section 4.1): the stance foot holds, the figure stands on the
// floor, walks at about the captured speed, and the curved styles curve.
#include <QtTest>
#include <numbers>

#include "mocap/analysis.h"
#include "mocap/signals.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"

using namespace synergy;

namespace {

const Model& bundled() {
  static const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
  return m;
}

struct Walk {
  double speed = 0;              // units/s after the first cycle
  double turn_deg_per_cycle = 0;
  double worst_slide = 0;        // largest step of the held contact point while it is held
  double worst_floor = 0;        // largest |height of the figure's lowest point|
  // Each foot's lowest point followed while the foot stands (within 1 % of the hip height of
  // the feet's lowest in this frame and the one before, slower than half the walking speed):
  // mean horizontal speed, units/s.
  double floor_slide = 0;
  int floor_frames = 0;
  // Largest change of the hip, knee and foot rotations (clip, local) from one frame to the
  // next, degrees, after the first cycle.
  double worst_leg_step_deg = 0;
};

Walk walk_mix(const StyleMix& mix, double cycles, bool lock = true) {
  const Model& m = bundled();
  const std::vector<PhaseMaps> maps = train_maps(m, mix);
  std::vector<OscState> st;
  for (const auto& p : maps) st.push_back(p.cycle_state(0, mix.omega0));
  const double dt = 1.0 / 120, period = limit_cycle({2.0, 1.0, mix.omega0}).period_s;
  const VdpParams osc{2.0, 1.0, mix.omega0};
  const int frames = static_cast<int>(cycles * period / dt), settle = static_cast<int>(period / dt);
  Clip clip;
  clip.skeleton = m.skeleton;
  clip.up_axis = m.up_axis;
  clip.frame_time_s = dt;
  clip.resize(frames);
  FootContacts fc = foot_contacts(m);
  fc.lock = lock;
  PropagationState ps;
  Pose pose;
  Eigen::VectorXd x(m.signal_count());
  Eigen::MatrixXd scratch;
  Walk w;
  Eigen::Vector2d start(0, 0), last_foot(0, 0);
  std::array<Eigen::Vector2d, 2> last_low{};
  std::array<int, 2> last_low_point{-1, -1};
  std::vector<double> floor_steps;  // per frame and foot on the floor: the lowest point's step
  std::vector<char> figure(static_cast<size_t>(clip.joint_count()), 0);  // the pelvis and below
  for (int j = 0; j < clip.joint_count(); ++j) {
    const int p = m.skeleton.joints[static_cast<size_t>(j)].parent;
    figure[static_cast<size_t>(j)] = j == m.pelvis || (p >= 0 && figure[static_cast<size_t>(p)]);
  }
  const double on_floor = 0.01 * m.hip_height;
  double start_heading = 0;
  int last_side = -1, last_point = -1;
  for (int f = 0; f < frames; ++f) {
    joint_signals(maps, mix, st, x, scratch);
    propagate_frame(m, fc, x, ps, clip, f, pose);
    if (f == settle) {
      start = ps.ground;
      start_heading = ps.heading_rad;
    }
    // The held contact point does not move while it stays the contact.
    const Eigen::Vector2d foot = ground_of(contact_position(fc, pose, ps.side, ps.point), m.up_axis);
    if (ps.side == last_side && ps.point == last_point)
      w.worst_slide = std::max(w.worst_slide, (foot - last_foot).norm());
    last_foot = foot;
    last_side = ps.side;
    last_point = ps.point;
    double low = 1e300;
    for (int j = 0; j < clip.joint_count(); ++j)
      if (figure[static_cast<size_t>(j)])
        low = std::min({low, pose.positions[static_cast<size_t>(j)](m.up_axis), end_site_position(clip, pose, j)(m.up_axis)});
    std::array<double, 2> foot_low{1e300, 1e300};
    std::array<int, 2> foot_point{0, 0};
    for (int side = 0; side < 2; ++side)
      for (size_t k = 0; k < fc.points[static_cast<size_t>(side)].size(); ++k) {
        const double h = contact_position(fc, pose, side, static_cast<int>(k))(m.up_axis);
        low = std::min(low, h);
        if (h < foot_low[static_cast<size_t>(side)]) {
          foot_low[static_cast<size_t>(side)] = h;
          foot_point[static_cast<size_t>(side)] = static_cast<int>(k);
        }
      }
    w.worst_floor = std::max(w.worst_floor, std::abs(low));
    // The feet on the floor: how fast their lowest points move.
    for (int side = 0; side < 2; ++side) {
      const size_t i = static_cast<size_t>(side);
      const bool down = foot_low[i] - low <= on_floor;
      if (f > settle && down && last_low_point[i] >= 0) {
        const Eigen::Vector2d now = ground_of(contact_position(fc, pose, side, last_low_point[i]), m.up_axis);
        floor_steps.push_back((now - last_low[i]).norm() / dt);
      }
      last_low_point[i] = down ? foot_point[i] : -1;
      last_low[i] = ground_of(contact_position(fc, pose, side, foot_point[i]), m.up_axis);
    }
    if (f > settle)
      for (int side = 0; side < 2; ++side)
        for (int j : {fc.hip[static_cast<size_t>(side)], fc.knee[static_cast<size_t>(side)], fc.foot[static_cast<size_t>(side)]})
          w.worst_leg_step_deg = std::max(w.worst_leg_step_deg, clip.rotation(f, j).angularDistance(clip.rotation(f - 1, j)) * 180 / std::numbers::pi);
    for (auto& o : st) o = step_vdp(o, osc, dt);
  }
  const double secs = (frames - settle) * dt;
  w.speed = (ps.ground - start).norm() / secs;
  for (double v : floor_steps)
    if (v < 0.5 * w.speed) {
      w.floor_slide += v;
      ++w.floor_frames;
    }
  if (w.floor_frames) w.floor_slide /= w.floor_frames;
  w.turn_deg_per_cycle = (ps.heading_rad - start_heading) * 180 / std::numbers::pi / (secs / period);
  return w;
}

Walk walk(const char* style, double cycles, bool lock = true) {
  const Model& m = bundled();
  return walk_mix(style_mix(m, m.find_style(style)), cycles, lock);
}

}  // namespace

class TestPropagation : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void stanceFootHoldsAndFigureStandsOnTheFloor() {
    // The held contact does not move: exactly so without foot locking (the pelvis holds it);
    // with it, the held foot keeps a constant IK offset and moves only where its leg cannot
    // reach (here at most a fraction of a millimetre in a frame).
    const Walk plain = walk("sad", 4, false);
    QVERIFY2(plain.worst_slide < 1e-6, qPrintable(QString::number(plain.worst_slide)));
    const Walk w = walk("sad", 4);
    QVERIFY2(w.worst_slide < 0.05, qPrintable(QString::number(w.worst_slide)));
    // The figure's lowest point is on the floor. The bundled skeleton has a ROOT at the origin
    // above the hips; it is not part of the figure and must not hold it up.
    QVERIFY2(plain.worst_floor < 1e-6, qPrintable(QString::number(plain.worst_floor)));
    QVERIFY2(w.worst_floor < 1e-6, qPrintable(QString::number(w.worst_floor)));
    QVERIFY2(walk("giant", 3).worst_floor < 1e-6, "giant floats");
    // Sad walking: the captured speed is reproduced.
    const Model& m = bundled();
    const double captured = m.styles[m.find_style("sad")].speed;
    qInfo("sad: %.1f units/s (captured %.1f), turning %.1f deg/cycle", w.speed, captured, w.turn_deg_per_cycle);
    QVERIFY(std::abs(w.speed / captured - 1) < 0.15);
  }

  void lockedFeetDoNotSlide() {
    // Foot skate: without the lock, in double support the foot that is not held slides wherever the
    // 3-source legs do not keep the captured distance between the feet. Locked by IK, the
    // feet on the floor stay put, and the legs move no faster than without the lock. Some styles
    // hardly slide without the lock (sad: 0.00 cm/s); the lock must halve the slide of those
    // that do, and at least two of these do.
    int sliding = 0;
    for (const char* style : {"sad", "old", "normal", "not-confident"}) {
      const Walk plain = walk(style, 4, false), locked = walk(style, 4);
      const double cm = 100 * guess_metres_per_unit(bundled().hip_height);
      qInfo("%s: feet on the floor slide %.2f cm/s (%d frames) without the lock, %.2f cm/s (%d) with it; "
            "largest leg rotation step %.2f / %.2f deg",
            style, plain.floor_slide * cm, plain.floor_frames, locked.floor_slide * cm, locked.floor_frames,
            plain.worst_leg_step_deg, locked.worst_leg_step_deg);
      QVERIFY(locked.floor_frames > 0);
      QVERIFY2(locked.floor_slide * cm < 0.5, style);
      if (plain.floor_slide * cm > 0.5) {
        ++sliding;
        QVERIFY2(locked.floor_slide < 0.5 * plain.floor_slide, style);
      }
      QVERIFY2(locked.worst_leg_step_deg < 1.1 * plain.worst_leg_step_deg + 0.05, style);
      // The pelvis's path is the propagation's, not the lock's.
      QCOMPARE(locked.speed, plain.speed);
      QCOMPARE(locked.turn_deg_per_cycle, plain.turn_deg_per_cycle);
    }
    QVERIFY2(sliding >= 2,
             qPrintable(QString("%1 of 4 styles slide without the lock").arg(sliding)));
  }

  void shufflingGaitWalksForward() {
    // Not-confident walking barely lifts the swinging foot, which then passes lower than the
    // planted foot's toe; a foot moving forward relative to the pelvis is not held, so the figure
    // walks forward at about the captured speed (holding the lowest point alone gave 18 %).
    const Model& m = bundled();
    const Walk w = walk("not-confident", 4);
    const double captured = m.styles[m.find_style("not-confident")].speed;
    qInfo("not-confident: %.1f units/s (captured %.1f)", w.speed, captured);
    QVERIFY(std::abs(w.speed / captured - 1) < 0.15);
  }

  void straightBetaCancelsTheDrift() {
    // Eq. 14's beta found per style makes the balanced mix walk straight; without it the
    // balanced mix of a drifting style keeps its drift.
    const Model& m = bundled();
    const FootContacts fc = foot_contacts(m);
    const int n = m.sample_count();
    for (const char* style : {"feminine", "normal"}) {
      const Eigen::MatrixXd e = model_cycle(m, m.find_style(style)), l = model_cycle(m, m.find_style("turn-left")),
                            r = model_cycle(m, m.find_style("turn-right"));
      const double beta = straight_beta(m, fc, e, l, r);
      auto balanced = [&](double b) { return Eigen::MatrixXd(0.75 * e + (1 + b) / 8 * l + (1 - b) / 8 * r); };
      const double deg = 180 / std::numbers::pi;
      const double before = cycle_turn_rad(m, fc, balanced(0)) * deg, after = cycle_turn_rad(m, fc, balanced(beta)) * deg;
      qInfo("%s: beta %.3f, balanced mix %.2f -> %.2f deg/cycle", style, beta, before, after);
      QVERIFY(std::abs(before) > 1.5);
      QVERIFY(std::abs(after) < 0.1);
      QVERIFY(beta > -1 && beta < 1);
      QCOMPARE(static_cast<int>(e.rows()), n);
    }
  }

  void mapsCycleWalksLikeTheModelCycle() {
    // What a runtime plays (the maps along their limit cycles, maps_cycle) walks as the model's
    // cycle does, and the same every cycle, also for cycles of more samples than the maps' M
    // (at 120 Hz a cycle has about 130 frames; played at that rate the walk turns 0.3 deg per
    // cycle more, from where the discrete frames put the change of stance). Rounded down to one of
    // the M cycle states, a cycle of 100 samples from M = 50 repeated every state and walked in
    // steps: its turn per cycle varied by several degrees from cycle to cycle and straight_beta,
    // fed such cycles, left a crowd's straight walkers drifting (the bundled model's normal walker
    // needed a standing turn command of +0.17 to walk straight, 0.01 now: one walker toward a far
    // goal in the simulation, its turn morph averaged over 5-20 s).
    const Model& m = bundled();
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    const FootContacts fc = foot_contacts(m);
    const double deg = 180 / std::numbers::pi;
    for (const char* style : {"normal", "turn-left"}) {
      const int s = m.find_style(style);
      const Eigen::MatrixXd model = model_cycle(m, s);
      const double model_turn = cycle_turn_rad(m, fc, model) * deg;
      for (int samples : {m.sample_count(), 130}) {
        QVERIFY(samples > maps[0].cycle_samples());
        const Eigen::MatrixXd played = maps_cycle(maps, style_mix(m, s), samples);
        if (samples == m.sample_count()) {
          const double diff = (played - model).cwiseAbs().maxCoeff();
          QVERIFY2(diff < 0.05, qPrintable(QString("%1: %2 rad").arg(style).arg(diff)));
        }
        const double one = cycle_turn_rad(m, fc, played, 1) * deg,
                     four = cycle_turn_rad(m, fc, played, 4) * deg;
        qInfo("%s, %d samples: %.2f deg/cycle over one cycle, %.2f over four (model cycle %.2f)",
              style, samples, one, four, model_turn);
        QVERIFY(std::abs(one - four) < 0.05);
        const double off = samples == m.sample_count() ? 0.1 : 0.6;  // deg per cycle, plus 1 %
        QVERIFY(std::abs(four - model_turn) < off + 0.01 * std::abs(model_turn));
      }
    }
  }

  void curvedStylesCurve() {
    // The legs turn the figure: curved styles turn to their side (a positive heading change is
    // a left turn, Y up).
    const Walk left = walk("turn-left", 5), right = walk("turn-right", 5);
    qInfo("turn-left %.1f deg/cycle, turn-right %.1f deg/cycle", left.turn_deg_per_cycle, right.turn_deg_per_cycle);
    QVERIFY(left.turn_deg_per_cycle > 15);
    QVERIFY(right.turn_deg_per_cycle < -10);
  }

  void turningByMorphing() {
    // Section 4.3 / eq. 14: morphing the balanced mix toward the curved walks turns the figure
    // more the further it goes.
    const Model& m = bundled();
    const StyleMix e = style_mix(m, m.find_style("normal")), l = style_mix(m, m.find_style("turn-left")),
                   r = style_mix(m, m.find_style("turn-right"));
    const StyleMix b = balanced_mix(e, l, r, 0.0);
    double previous = -1e9;
    for (double turn : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      const double t = walk_mix(turn_mix(b, l, r, turn), 4).turn_deg_per_cycle;
      qInfo("turn %+.1f: %.1f deg/cycle", turn, t);
      QVERIFY2(t > previous, qPrintable(QString("turn %1 gave %2 deg/cycle after %3").arg(turn).arg(t).arg(previous)));
      previous = t;
    }
  }
};

QTEST_GUILESS_MAIN(TestPropagation)
#include "test_propagation.moc"
