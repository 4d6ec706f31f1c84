// The velocity planner (plan.h): ORCA's half-planes and the linear program on their own, the
// planner stage on states built by hand (crowd_state.h resize), and whole simulations of two and
// four avatars head-on and crossing in planner mode.
#include <QtTest>
#include <cmath>
#include <memory>
#include <numbers>

#include "crowd/plan.h"
#include "crowd/simulation.h"

using namespace synergy;

namespace {

constexpr double kDt = 1.0 / 120;
constexpr double kPi = std::numbers::pi;

double det(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
bool inside(const HalfPlane& h, const Eigen::Vector2d& v, double slack = 0) {
  return det(h.direction, v - h.point) >= -slack;
}

// Closest approach within [0, horizon] of two discs whose centres are `offset` apart, moving
// apart at the relative velocity `v` (the other's position minus t v).
double closest_within(const Eigen::Vector2d& offset, const Eigen::Vector2d& v, double horizon) {
  const double vv = v.squaredNorm();
  const double t = vv > 0 ? std::clamp(offset.dot(v) / vv, 0.0, horizon) : 0.0;
  return (offset - t * v).norm();
}

CrowdState hand_built(int n) {
  CrowdState s;
  s.dt_s = kDt;
  resize(s, n);
  s.styles.speed_units_s = {120};  // style 0 walks 1.2 m/s (the model's units are cm)
  return s;
}

ScenarioAvatar walker(Eigen::Vector2d start, Eigen::Vector2d goal, double phase) {
  ScenarioAvatar a;
  a.start_m = start;
  a.goals_m = {goal};
  a.phase_cycles = phase;
  return a;
}

}  // namespace

class TestPlan : public QObject {
  Q_OBJECT
  std::unique_ptr<Model> model_;
  std::unique_ptr<std::vector<PhaseMaps>> maps_;

  // Runs `s` in planner mode with sensing at every step; the metrics.
  SimulationMetrics run_planner(Scenario s, double seconds) {
    s.navigation = Navigation::planner;
    SimulationOptions options;
    options.navigation.sensing_hz = 0;
    Simulation sim(*model_, s, *maps_, options);
    for (long long k = 0, n = std::llround(seconds / sim.dt_s()); k < n; ++k) sim.step(1);
    return sim.metrics();
  }

 private Q_SLOTS:
  void initTestCase() {
    model_ = std::make_unique<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    maps_ = std::make_unique<std::vector<PhaseMaps>>(train_maps(*model_, style_mix(*model_, model_->find_style("normal"))));
  }

  void navigationFieldIsParsed() {
    const std::string head = R"({"format": "synergy-scenario", "version": 1, "avatars": [{"start": [0, 0]}])";
    QVERIFY(!scenario_from_json(head + "}", "s.json").navigation);
    QVERIFY(*scenario_from_json(head + R"(, "navigation": "planner"})", "s.json").navigation == Navigation::planner);
    QVERIFY(*scenario_from_json(head + R"(, "navigation": "heading"})", "s.json").navigation == Navigation::heading);
    try {
      scenario_from_json(head + R"(, "navigation": "fly"})", "s.json");
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString(e.what()), QString(R"(s.json: navigation: expected "heading" or "planner", found "fly")"));
    }
  }

  void halfPlaneOfAHeadOnPair() {
    // Two discs of summed radius 0.6 m, 4 m apart, walking into each other at 1.2 m/s.
    const Eigen::Vector2d p(4, 0), vi(1.2, 0), vj(-1.2, 0);
    const HalfPlane h = orca_half_plane(p, vi, vj, 0.6, 3, kDt, 0.5);
    QVERIFY(!inside(h, vi));  // walking on collides within the horizon
    QCOMPARE(h.direction.norm(), 1.0);
    // Both taking their half of u: the relative velocity lands on the velocity obstacle's
    // boundary, the closest approach within the horizon is the summed radius (1e-9: rounding).
    const Eigen::Vector2d u = 2 * (h.point - vi);
    QVERIFY(std::abs(closest_within(p, vi + u - vj, 3) - 0.6) < 1e-9);
    // Exactly head-on the pair keeps right: i's half-plane lies to its right (y < 0), and the
    // other's, computed from its side, mirrors it.
    QVERIFY(h.point.y() < 0);
    const HalfPlane k = orca_half_plane(-p, vj, vi, 0.6, 3, kDt, 0.5);
    QVERIFY((k.point - vj + (h.point - vi)).norm() < 1e-12);
  }

  void halfPlaneAllowsWhatDoesNotCollide() {
    // Walking side by side, or away from each other, or passing 2 m apart: the velocity they
    // have is allowed.
    QVERIFY(inside(orca_half_plane({0, 1}, {1.2, 0}, {1.2, 0}, 0.6, 3, kDt, 0.5), {1.2, 0}));
    QVERIFY(inside(orca_half_plane({3, 0}, {-1, 0}, {1, 0}, 0.6, 3, kDt, 0.5), {-1, 0}));
    QVERIFY(inside(orca_half_plane({4, 2}, {1.2, 0}, {-1.2, 0}, 0.6, 3, kDt, 0.5), {1.2, 0}));
    // A collision later than the horizon does not count: 20 m apart at 2.4 m/s is 8 s away.
    QVERIFY(inside(orca_half_plane({20, 0}, {1.2, 0}, {-1.2, 0}, 0.6, 3, kDt, 0.5), {1.2, 0}));
    // Overlapping discs: the half-plane asks for separation within one step.
    const HalfPlane o = orca_half_plane({0.3, 0}, {0, 0}, {0, 0}, 0.6, 3, kDt, 0.5);
    QVERIFY(o.point.x() < -10);  // (0.6 - 0.3) m / dt, half of it: -18 m/s
  }

  void linearProgramFindsTheNearestAllowedVelocity() {
    std::array<HalfPlane, 8> scratch;
    // One half-plane y <= -0.5 (direction -x: left of it is y < -0.5): the preferred (1, 0)
    // goes to (1, -0.5).
    std::vector<HalfPlane> lines = {{{0, -0.5}, {-1, 0}}};
    Eigen::Vector2d v = best_velocity(lines, 0, 2, {1, 0}, scratch);
    QVERIFY((v - Eigen::Vector2d(1, -0.5)).norm() < 1e-12);
    // Within the speed limit: (1, 0) with |v| <= 0.8 and y <= -0.5 is (sqrt(0.8^2 - 0.25), -0.5).
    v = best_velocity(lines, 0, 0.8, {1, 0}, scratch);
    QVERIFY((v - Eigen::Vector2d(std::sqrt(0.64 - 0.25), -0.5)).norm() < 1e-12);
    // Two that exclude each other (y <= -0.5 and y >= 0.5): the least worst violates both by
    // 0.5.
    lines.push_back({{0, 0.5}, {1, 0}});
    v = best_velocity(lines, 0, 2, {1, 0}, scratch);
    QVERIFY(std::abs(v.y()) < 1e-9);
    // The same with the first one fixed: it holds, the second gives way.
    v = best_velocity(lines, 1, 2, {1, 0}, scratch);
    QVERIFY(inside(lines[0], v, 1e-12));
  }

  void plannerKeepsToWhatTheLegsCanDo() {
    // Avatar 0 walks east at 1.2 m/s toward a goal behind it: the planner may not turn it
    // round at once, only within the cone, and not slow it below min_speed.
    NavigationParams nav;
    nav.mode = Navigation::planner;
    CrowdState s = hand_built(1);
    s.velocity_m_s = {{1.2, 0}};
    s.goals.points_m = {{{-10, 0.1}}};
    s.goals.current_m = {{-10, 0.1}};
    s.goals.count = {1};
    NeighbourGrid g;
    build_neighbour_grid(s, nav.neighbour_radius_m, g, true);
    plan(s, g, nav, {}, 100, 0, 1);
    const Eigen::Vector2d v = s.planned_velocity_m_s[0];
    const double theta = nav.max_turn_rate_rad_s * nav.planner.turn_horizon_s;
    qInfo("planned (%.3f, %.3f), cone %.1f deg", v.x(), v.y(), theta * 180 / kPi);
    // The goal is behind on the left: it turns left as far as the cone lets it, at full pace
    // (1e-9: rounding).
    QVERIFY(std::abs(std::atan2(v.y(), v.x()) - theta) < 1e-9);
    QVERIFY(std::abs(v.norm() - 1.2) < 1e-9);
    QCOMPARE(s.sensed.speed[0], std::clamp(v.norm() / 1.2, nav.min_speed, 1.0));
    // Walled in ahead (static obstacles 0.7 m off on every forward direction): it does not
    // stop or walk backward, it keeps at least min_speed forward within the cone.
    std::vector<Obstacle> wall;
    for (int k = -4; k <= 4; ++k) wall.push_back({{0.9 * std::cos(0.35 * k), 0.9 * std::sin(0.35 * k)}, 0.2});
    s.goals.current_m = {{10, 0}};
    plan(s, g, nav, wall, 100, 0, 1);
    const Eigen::Vector2d w = s.planned_velocity_m_s[0];
    qInfo("walled in: planned (%.3f, %.3f)", w.x(), w.y());
    QVERIFY(w.x() >= nav.min_speed * 1.2 - 1e-9);
    QVERIFY(std::abs(std::atan2(w.y(), w.x())) <= theta + 1e-9);
    QCOMPARE(s.sensed.speed[0], std::clamp(w.norm() / 1.2, nav.min_speed, 1.0));
  }

  void plannerTurnsAPairApart() {
    // Two avatars head-on 5 m apart at 1.2 m/s, each with its goal behind the other: both
    // plan velocities that pass each other (the planned relative velocity's closest approach
    // within the horizon at least the discs' 0.6 m, 1e-6: rounding), mirrored, both to their
    // right; a third avatar far away keeps its preferred velocity.
    NavigationParams nav;
    nav.mode = Navigation::planner;
    CrowdState s = hand_built(3);
    s.position_m = {{0, 0}, {5, 0}, {0, 50}};
    s.velocity_m_s = {{1.2, 0}, {-1.2, 0}, {1.2, 0}};
    s.propagation[1].heading_rad = kPi;
    s.goals.points_m = {{{20, 0}}, {{-15, 0}}, {{20, 50}}};
    s.goals.current_m = {{20, 0}, {-15, 0}, {20, 50}};
    s.goals.count = {1, 1, 1};
    NeighbourGrid g;
    build_neighbour_grid(s, nav.neighbour_radius_m, g, true);
    plan(s, g, nav, {}, 100, 0, 3);
    const Eigen::Vector2d v0 = s.planned_velocity_m_s[0], v1 = s.planned_velocity_m_s[1];
    qInfo("planned (%.3f, %.3f) and (%.3f, %.3f)", v0.x(), v0.y(), v1.x(), v1.y());
    QVERIFY(closest_within({5, 0}, v0 - v1, nav.planner.horizon_s) >= 2 * nav.planner.radius_m - 1e-6);
    QVERIFY(v0.y() < 0);  // 0 heads east: its right is -y
    QVERIFY((v0 + v1).norm() < 1e-9);
    QVERIFY((s.planned_velocity_m_s[2] - Eigen::Vector2d(1.2, 0)).norm() < 1e-12);
    // A pillar on 2's way: it plans around it.
    const std::vector<Obstacle> pillar = {{{3, 50}, 0.5}};
    plan(s, g, nav, pillar, 100, 2, 3);
    const Eigen::Vector2d v2 = s.planned_velocity_m_s[2];
    QVERIFY(closest_within({3, 0}, v2, nav.planner.obstacle_horizon_s) >= 0.5 + nav.planner.radius_m - 1e-6);
  }

  void twoAndFourAvatarsPassWithoutContact_data() {
    QTest::addColumn<int>("layout");
    QTest::newRow("two head-on") << 0;
    QTest::newRow("two crossing") << 1;
    QTest::newRow("four head-on") << 2;
    QTest::newRow("four crossing") << 3;
  }

  void twoAndFourAvatarsPassWithoutContact() {
    QFETCH(int, layout);
    // Exactly symmetric starts (no jitter), the same start phase: nothing but the planner
    // breaks the symmetry.
    Scenario s;
    s.duration_s = 40;
    const double d = 10;
    switch (layout) {
      case 0:  // two toward each other's start
        s.avatars = {walker({-d, 0}, {d, 0}, 0), walker({d, 0}, {-d, 0}, 0)};
        break;
      case 1:  // two crossing at right angles
        s.avatars = {walker({-d, 0}, {d, 0}, 0), walker({0, -d}, {0, d}, 0)};
        break;
      case 2:  // two pairs head-on, side by side 1 m apart
        s.avatars = {walker({-d, 0.5}, {d, 0.5}, 0), walker({-d, -0.5}, {d, -0.5}, 0.5),
                     walker({d, 0.5}, {-d, 0.5}, 0.25), walker({d, -0.5}, {-d, -0.5}, 0.75)};
        break;
      default:  // four from the four sides to the opposite ones
        s.avatars = {walker({-d, 0}, {d, 0}, 0), walker({d, 0}, {-d, 0}, 0), walker({0, -d}, {0, d}, 0),
                     walker({0, d}, {0, -d}, 0)};
    }
    for (size_t a = 0; a < s.avatars.size(); ++a) s.avatars[a].group = static_cast<int>(a);
    const SimulationMetrics m = run_planner(s, s.duration_s);
    qInfo("closest %.3f m, %lld contacts, %d of %d goals, path ratio %.3f, home in %.1f s", m.min_distance_m.value_or(-1),
          m.collisions, m.goals_reached, m.goals_total, m.path_ratio.value_or(-1), m.home_95_s.value_or(-1));
    // No contact: the roots stay 0.45 m apart (two discs of 0.25 m touch at 0.5 m; 5 cm of the
    // legs' sway and lag allowed).
    QVERIFY(m.min_distance_m && *m.min_distance_m >= 0.45);
    QCOMPARE(m.close_events, 0LL);
    QCOMPARE(m.goals_reached, m.goals_total);
  }
};

QTEST_GUILESS_MAIN(TestPlan)
#include "test_plan.moc"
