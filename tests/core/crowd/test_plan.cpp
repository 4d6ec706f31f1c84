// The velocity planner (plan.h): ORCA's half-planes and the linear program on their own, the
// planner stage on states built by hand (crowd_state.h resize), and whole simulations of two and
// four avatars head-on and crossing in planner mode.
#include <QtTest>
#include <cmath>
#include <memory>
#include <numbers>

#include "crowd/measure.h"
#include "crowd/plan.h"
#include "crowd/setup.h"
#include "crowd/synthesize.h"
#include "mocap/foot_contact.h"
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

  void wallsFieldIsParsed() {
    const std::string head = R"({"format": "synergy-scenario", "version": 1, "avatars": [{"start": [0, 0]}])";
    QVERIFY(scenario_from_json(head + "}", "s.json").walls.empty());
    const Scenario s =
        scenario_from_json(head + R"(, "walls": [{"from": [0, -2], "to": [30, -2]}, {"from": [1, 2], "to": [1, 3]}]})",
                           "s.json");
    QCOMPARE(s.walls.size(), size_t(2));
    QCOMPARE(s.walls[0].from_m, Eigen::Vector2d(0, -2));
    QCOMPARE(s.walls[0].to_m, Eigen::Vector2d(30, -2));
    QCOMPARE(s.walls[1].to_m, Eigen::Vector2d(1, 3));
    const auto message = [&](const std::string& walls) {
      try {
        scenario_from_json(head + R"(, "walls": )" + walls + "}", "s.json");
      } catch (const ScenarioError& e) {
        return std::string(e.what());
      }
      return std::string("(no error)");
    };
    QCOMPARE(message("3"), std::string("s.json: walls: expected an array, found 3"));
    QCOMPARE(message(R"([{"from": [0, 0]}])"), std::string("s.json: walls[0].to: expected [x, y], found nothing"));
    QCOMPARE(message(R"([{"from": [0, 0], "to": [1, 0]}, {"from": [0], "to": [1, 0]}])"),
             std::string("s.json: walls[1].from: expected [x, y], found [0]"));
    QCOMPARE(message(R"([{"from": [1, 1], "to": [1, 1]}])"),
             std::string(R"(s.json: walls[0].to: expected a point at least 1 mm from "from", found [1, 1])"));
  }

  void nearestPointOfAWall() {
    const Wall w{{0, -2}, {10, -2}};
    QCOMPARE(nearest_point(w, {3, 5}), Eigen::Vector2d(3, -2));   // beside it: the foot of the perpendicular
    QCOMPARE(nearest_point(w, {-4, 0}), Eigen::Vector2d(0, -2));  // beyond an end: the end
    QCOMPARE(nearest_point(w, {12, -7}), Eigen::Vector2d(10, -2));
  }

  void wallHalfPlaneExcludesTheWholeWall() {
    // A wall along x = 2 (nearest point (2, 0) from the origin), R = 0.4 m, tau = 1.5 s: the
    // allowed velocities close in at most (2 - 0.4) / 1.5 m/s, head-on or obliquely, whatever
    // their component along the wall (1e-12: rounding).
    const HalfPlane h = wall_half_plane({2, 0}, 0.4, 1.5);
    const double bound = 1.6 / 1.5;
    for (const double along : {-3.0, 0.0, 0.7, 3.0}) {
      QVERIFY(inside(h, {bound - 1e-12, along}));
      QVERIFY(!inside(h, {bound + 1e-9, along}));
    }
    // Every velocity it allows stays R off every point of the wall within tau: sampled along
    // the wall and in time (the straight walk x(t) = v_x t against the wall at x = 2).
    for (const Eigen::Vector2d& v : {Eigen::Vector2d(bound, 1.0), Eigen::Vector2d(bound * 0.5, -1.2)})
      for (double t = 0; t <= 1.5; t += 0.01) QVERIFY(2 - v.x() * t >= 0.4 - 1e-12);
    // ORCA's tangent half-plane of a radius-0 obstacle at (2, 0) lets an oblique walker through
    // beside the point: what the wall's own half-plane is for.
    const Eigen::Vector2d oblique(1.16, -0.29);
    QVERIFY(inside(orca_half_plane({1.86, 0}, oblique, {0, 0}, 0.4, 1.5, kDt, 1.0), oblique));
    QVERIFY(!inside(wall_half_plane({1.86, 0}, 0.4, 1.5), oblique));
    // Already closer than R: it must move away, at (R - |p|) / tau.
    const HalfPlane o = wall_half_plane({0, 0.1}, 0.4, 1.5);
    QVERIFY(!inside(o, {0, 0}));
    QVERIFY(inside(o, {0, -0.3 / 1.5 - 1e-12}));
  }

  void plannerBoundsTheSpeedTowardAWall() {
    // Avatar 0 walks east at 1.2 m/s, its goal beyond a wall 2 m ahead: the planned velocity
    // closes in on the wall by at most (|p| - R) / tau (plan.h; 1e-9: rounding; keeping right
    // turns it along the wall), and a wall
    // beside its path (avatar 1, walking along a wall 1 m to its left) leaves its velocity as
    // it is.
    NavigationParams nav;
    nav.mode = Navigation::planner;
    CrowdState s = hand_built(2);
    s.position_m = {{0, 0}, {0, 50}};
    s.velocity_m_s = {{1.2, 0}, {1.2, 0}};
    s.goals.points_m = {{{10, 0}}, {{20, 50}}};
    s.goals.current_m = {{10, 0}, {20, 50}};
    s.goals.count = {1, 1};
    NeighbourGrid g;
    build_neighbour_grid(s, nav.neighbour_radius_m, g, true);
    const std::vector<Wall> walls = {{{2, -10}, {2, 10}}, {{-10, 51}, {30, 51}}};
    plan(s, g, nav, {}, walls, 100, 0, 2);
    const Eigen::Vector2d v = s.planned_velocity_m_s[0];
    const double bound = (2 - nav.planner.radius_m) / nav.planner.obstacle_horizon_s;
    qInfo("toward the wall: planned (%.3f, %.3f), bound %.3f m/s", v.x(), v.y(), bound);
    QVERIFY(v.x() <= bound + 1e-9);
    QVERIFY((s.planned_velocity_m_s[1] - Eigen::Vector2d(1.2, 0)).norm() < 1e-12);
  }

  void walkerKeepsOffAWall_data() {
    QTest::addColumn<double>("angle_deg");
    QTest::newRow("head-on") << 0.0;
    QTest::newRow("at 30 degrees") << 30.0;
    QTest::newRow("at 60 degrees") << 60.0;
  }

  void walkerKeepsOffAWall() {
    // A walker heading for a long wall 6 m ahead (at 0, 30 or 60 degrees to its normal), its
    // goal 4 m behind the wall: it stops or turns and its root never comes within 0.25 m of the
    // wall (no wall contact), nor past it.
    QFETCH(double, angle_deg);
    const double a = angle_deg * kPi / 180;
    Scenario s;
    s.duration_s = 20;
    const Eigen::Vector2d start(0, 0), dir(std::cos(a), std::sin(a));
    s.avatars = {walker(start, start + (10 / std::cos(a)) * dir, 0)};
    s.walls = {{{6, -40}, {6, 40}}};
    s.navigation = Navigation::planner;
    SimulationOptions options;
    options.navigation.sensing_hz = 0;
    Simulation sim(*model_, s, *maps_, options);
    double closest = 1e300;
    for (long long k = 0, n = std::llround(s.duration_s / sim.dt_s()); k < n; ++k) {
      sim.step(1);
      closest = std::min(closest, 6 - sim.root_m(0).x());
    }
    const SimulationMetrics m = sim.metrics();
    qInfo("closest to the wall %.3f m, ends at (%.2f, %.2f), %lld wall contacts", closest, sim.root_m(0).x(),
          sim.root_m(0).y(), m.wall_contacts);
    QVERIFY(closest >= 0.25);
    QCOMPARE(m.wall_contacts, 0LL);
  }

  void twoAvatarsThroughADoor_data() {
    QTest::addColumn<bool>("opposite");
    QTest::newRow("side by side") << false;
    QTest::newRow("from either side") << true;
  }

  void twoAvatarsThroughADoor() {
    // A wall along x = 0 with a door 1.2 m wide at its middle; two walkers 6 m from it, each to
    // 1 m past the door (reached within the goal radius, 1 m: through it) and on to 6 m beyond:
    // both heading the same way side by side, or toward each other from either side.
    QFETCH(bool, opposite);
    Scenario s;
    s.duration_s = 40;
    s.walls = {{{0, -10}, {0, -0.6}}, {{0, 0.6}, {0, 10}}};
    ScenarioAvatar a0 = walker({-6, 0.5}, {1, 0}, 0), a1 = walker({-6, -0.5}, {1, 0}, 0.5);
    a0.goals_m.push_back({6, 0.5});
    a1.goals_m.push_back({6, -0.5});
    if (opposite) a1 = walker({6, -0.5}, {-1, 0}, 0.5), a1.goals_m.push_back({-6, -0.5});
    a1.group = 1;
    s.avatars = {a0, a1};
    const SimulationMetrics m = run_planner(s, s.duration_s);
    qInfo("closest %.3f m, %lld contacts, %lld wall contacts, %d of %d goals, home in %.1f s",
          m.min_distance_m.value_or(-1), m.collisions, m.wall_contacts, m.goals_reached, m.goals_total,
          m.home_95_s.value_or(-1));
    // As for two walkers in the open (twoAndFourAvatarsPassWithoutContact): roots 0.45 m apart.
    QVERIFY(!m.min_distance_m || *m.min_distance_m >= 0.45);
    QCOMPARE(m.close_events, 0LL);
    // What does not hold (docs/scenarios.md, Known limits): the door admits one disc of 0.4 m
    // at a time, centred within 0.2 m; the two reach it together, each stands where the other
    // and a jamb leave it no velocity, and legs that cannot step aside or turn on the spot stay
    // there. Side by side, one brushes a jamb on the way in.
    if (!opposite) QEXPECT_FAIL("", "side by side, one root comes within 0.25 m of a jamb", Continue);
    QCOMPARE(m.wall_contacts, 0LL);
    QEXPECT_FAIL("", "the pair stands at the door: neither gets through", Continue);
    QCOMPARE(m.goals_reached, m.goals_total);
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
    plan(s, g, nav, {}, {}, 100, 0, 1);
    const Eigen::Vector2d v = s.planned_velocity_m_s[0];
    const double theta = nav.max_turn_rate_rad_s * nav.planner.turn_horizon_s;
    qInfo("planned (%.3f, %.3f), cone %.1f deg", v.x(), v.y(), theta * 180 / kPi);
    // The goal is behind on the left: it turns left as far as the cone lets it, at full pace
    // (1e-9: rounding).
    QVERIFY(std::abs(std::atan2(v.y(), v.x()) - theta) < 1e-9);
    QVERIFY(std::abs(v.norm() - 1.2) < 1e-9);
    QCOMPARE(s.sensed.speed[0], std::clamp(v.norm() / 1.2, nav.min_speed, 1.0));
    // Walled in ahead (static obstacles 0.7 m off on every forward direction): it never walks
    // backward; it stands or nearly (PlannerParams::stand: the obstacles' half-planes leave only
    // the slowest velocities, under 0.1 of the pace), and without standing it keeps at least
    // min_speed forward within the cone.
    std::vector<Obstacle> wall;
    for (int k = -4; k <= 4; ++k) wall.push_back({{0.9 * std::cos(0.35 * k), 0.9 * std::sin(0.35 * k)}, 0.2});
    s.goals.current_m = {{10, 0}};
    plan(s, g, nav, wall, {}, 100, 0, 1);
    const Eigen::Vector2d w = s.planned_velocity_m_s[0];
    qInfo("walled in, standing allowed: planned (%.3f, %.3f)", w.x(), w.y());
    QVERIFY(w.x() >= -1e-9);
    QVERIFY(w.norm() < 0.1 * 1.2);
    QCOMPARE(s.sensed.speed[0], std::clamp(w.norm() / 1.2, 0.0, 1.0));
    nav.planner.stand = false;
    plan(s, g, nav, wall, {}, 100, 0, 1);
    const Eigen::Vector2d u = s.planned_velocity_m_s[0];
    qInfo("walled in, no standing: planned (%.3f, %.3f)", u.x(), u.y());
    QVERIFY(u.x() >= nav.min_speed * 1.2 - 1e-9);
    QVERIFY(std::abs(std::atan2(u.y(), u.x())) <= theta + 1e-9);
    QCOMPARE(s.sensed.speed[0], std::clamp(u.norm() / 1.2, nav.min_speed, 1.0));
  }

  void strideShortensDownToStanding() {
    // The legs below the slowest cadence (synthesize.h SynthesisContext::min_cadence): at two
    // thirds of it (0.2) the stride shortens to two thirds and the walk slows about as much; at 0
    // the figure stands in
    // its style's posture, the stance foot held, and nothing slides. The stages run by hand on
    // one avatar walking straight (no steering), each pace held for 6 s after 2 s to settle.
    Scenario sc;
    sc.avatars = {walker({0, 0}, {1000, 0}, 0)};
    SimulationOptions options;
    options.units_per_m = units_per_metre(*model_);
    const FootContacts feet = foot_contacts(*model_);
    CrowdState s = make_crowd_state({*model_, feet, *maps_, sc, options.drive}, options);
    OscillatorGuard guard;
    const SynthesisContext c{*model_, feet, *maps_, options.drive, options.units_per_m, guard, 0.3};
    SynthesisScratch scratch;
    scratch.fit(*model_, s.styles.mixes[0]);
    std::vector<Eigen::Vector3d> pelvis;
    std::array<FootTrack, 2> tracks;
    const FootContacts& fc = feet;
    const auto walk = [&](double pace) {
      s.speed_scale[0] = pace;
      pelvis.clear();
      tracks = {};
      Eigen::Vector2d from(0, 0);
      const int settle = 240, measured = 720;
      for (int k = 0; k < settle + measured; ++k) {
        synthesize(s, c, scratch, 0, 1);
        advance(s);
        if (k + 1 == settle) from = s.position_m[0];
        if (k + 1 > settle) {
          pelvis.push_back(s.poses[0].positions[static_cast<size_t>(model_->pelvis)]);
          for (int side = 0; side < 2; ++side) {
            FootTrack& t = tracks[static_cast<size_t>(side)];
            t.points = static_cast<int>(fc.points[static_cast<size_t>(side)].size());
            for (int q = 0; q < t.points; ++q) t.positions.push_back(contact_position(fc, s.poses[0], side, q));
          }
        }
      }
      const FootSkate skate = measure_foot_skate(tracks[0], tracks[1], pelvis, model_->hip_height, model_->up_axis, s.dt_s);
      return std::pair{(s.position_m[0] - from).norm() / 6.0, skate.skate_cm_s.value_or(-1)};
    };
    for (double p : {0.25, 0.15, 0.1, 0.05}) {
      const auto [v, k] = walk(p);
      // Held this long, strides this short shuffle (navigation.h PlannerParams::stand_below).
      qInfo("pace %.2f held: %.3f m/s, skate %.2f cm/s", p, v, k);
    }
    const auto [slowest, skate_slowest] = walk(0.3);
    const auto [half, skate_half] = walk(0.2);
    const auto [standing, skate_standing] = walk(0);
    qInfo("speed at pace 0.3 %.3f m/s (skate %.2f cm/s), 0.2 %.3f (%.2f), 0 %.4f (%.2f)", slowest, skate_slowest, half,
          skate_half, standing, skate_standing);
    // Two thirds of the stride at the same cadence: 0.5 .. 0.85 of the slowest walk's speed (the
    // stride is not exactly linear in the joint angles' amplitude).
    QVERIFY(half > 0.5 * slowest && half < 0.85 * slowest);
    // Standing: under 1 cm/s of drift (the sway of the mean posture settling).
    QVERIFY(standing < 0.01);
    // No sliding at any of them: the 2 cm/s target synergy evaluate holds walks to (a stance the
    // rule does not find reads -1 and fails too).
    for (double k : {skate_slowest, skate_half, skate_standing}) QVERIFY(k >= 0 && k <= 2);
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
    plan(s, g, nav, {}, {}, 100, 0, 3);
    const Eigen::Vector2d v0 = s.planned_velocity_m_s[0], v1 = s.planned_velocity_m_s[1];
    qInfo("planned (%.3f, %.3f) and (%.3f, %.3f)", v0.x(), v0.y(), v1.x(), v1.y());
    QVERIFY(closest_within({5, 0}, v0 - v1, nav.planner.horizon_s) >= 2 * nav.planner.radius_m - 1e-6);
    QVERIFY(v0.y() < 0);  // 0 heads east: its right is -y
    QVERIFY((v0 + v1).norm() < 1e-9);
    QVERIFY((s.planned_velocity_m_s[2] - Eigen::Vector2d(1.2, 0)).norm() < 1e-12);
    // A pillar on 2's way: it plans around it.
    const std::vector<Obstacle> pillar = {{{3, 50}, 0.5}};
    plan(s, g, nav, pillar, {}, 100, 2, 3);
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
