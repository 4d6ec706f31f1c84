// Propagation over the floor (section 4.1): the stance foot holds, the figure stands on the
// floor, walks at about the captured speed, and the curved styles curve.
#include <QtTest>
#include <numbers>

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
  double worst_floor = 0;        // largest |lowest point height|
};

Walk walk_mix(const StyleMix& mix, double cycles) {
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
  const FootContacts fc = foot_contacts(m);
  PropagationState ps;
  Pose pose;
  Eigen::VectorXd x(m.signal_count());
  Eigen::MatrixXd scratch;
  Walk w;
  Eigen::Vector2d start(0, 0), last_foot(0, 0);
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
      low = std::min({low, pose.positions[static_cast<size_t>(j)](m.up_axis), end_site_position(clip, pose, j)(m.up_axis)});
    for (int side = 0; side < 2; ++side)
      for (size_t k = 0; k < fc.points[static_cast<size_t>(side)].size(); ++k)
        low = std::min(low, contact_position(fc, pose, side, static_cast<int>(k))(m.up_axis));
    w.worst_floor = std::max(w.worst_floor, std::abs(low));
    for (auto& o : st) o = step_vdp(o, osc, dt);
  }
  const double secs = (frames - settle) * dt;
  w.speed = (ps.ground - start).norm() / secs;
  w.turn_deg_per_cycle = (ps.heading_rad - start_heading) * 180 / std::numbers::pi / (secs / period);
  return w;
}

Walk walk(const char* style, double cycles) {
  const Model& m = bundled();
  return walk_mix(style_mix(m, m.find_style(style)), cycles);
}

}  // namespace

class TestPropagation : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void stanceFootHoldsAndFigureStandsOnTheFloor() {
    const Walk w = walk("sad", 4);
    QVERIFY2(w.worst_slide < 1e-6, qPrintable(QString::number(w.worst_slide)));
    QVERIFY2(w.worst_floor < 1e-6, qPrintable(QString::number(w.worst_floor)));
    // Sad walking: the captured speed is reproduced.
    const Model& m = bundled();
    const double captured = m.styles[m.find_style("sad")].speed;
    qInfo("sad: %.1f units/s (captured %.1f), turning %.1f deg/cycle", w.speed, captured, w.turn_deg_per_cycle);
    QVERIFY(std::abs(w.speed / captured - 1) < 0.15);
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
    for (const char* style : {"feminine", "masculinity"}) {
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
