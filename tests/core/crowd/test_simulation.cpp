// The interactive crowd: each steering term alone, coupling, following, emotion, export,
// determinism. Short runs with few avatars (the bundled scenarios run in `synergy simulate`).
#include <QTemporaryDir>
#include <QtTest>
#include <limits>
#include <memory>

#include "crowd/crowd_skate.h"
#include "crowd/export.h"
#include "crowd/simulation.h"
#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "synergy/learn.h"
#include "test_support.h"

using namespace synergy;

namespace {

ScenarioAvatar walker(Eigen::Vector2d start, double heading, std::vector<Eigen::Vector2d> goals, int group) {
  ScenarioAvatar a;
  a.start_m = start;
  a.heading_rad = heading;
  a.goals_m = std::move(goals);
  a.group = group;
  a.phase_cycles = 0.0;
  return a;
}

}  // namespace

class TestSimulation : public QObject {
  Q_OBJECT
  std::unique_ptr<Model> model_;
  std::unique_ptr<std::vector<PhaseMaps>> maps_;

  void run(Simulation& sim, double seconds, const std::function<void()>& each = {}) {
    const long long steps = std::llround(seconds / sim.dt_s());
    for (long long k = 0; k < steps; ++k) {
      sim.step(1);
      if (each) each();
    }
  }

 private Q_SLOTS:
  void initTestCase() {
    model_ = std::make_unique<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    maps_ = std::make_unique<std::vector<PhaseMaps>>(train_maps(*model_, style_mix(*model_, model_->find_style("normal"))));
  }

  void singleAvatarTurnsTowardItsGoal() {
    // Heading east, goal 12 m to the north: the legs turn it left and it gets there.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{0, 12}}, 0)};
    Simulation sim(*model_, s, *maps_);
    run(sim, 2);
    // After 2 s (about two gait cycles) the turn morph leans well to the left (a third of the
    // full turn: more than the steady swing of a straight walk, straightWalkerNeedsNoStandingTurn)
    // and the heading has come round by more than 0.3 of the 1.57 rad it needs.
    QVERIFY2(sim.turn(0) > 0.3, qPrintable(QString::number(sim.turn(0))));
    QVERIFY(sim.heading_rad(0) > 0.3);
    run(sim, 18);
    QVERIFY(sim.goal_reached(0));
    QCOMPARE(sim.metrics().goals_reached, 1);
  }

  void goalInsideTheTurningCircleIsReached() {
    // Heading east with the goal 1.5 m to its left: inside the circle the legs walk at the full
    // left turn (radius about 1.7 m), so turning toward it only circles it. After a full
    // revolution near it the avatar walks straight on and comes back from farther out.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{0, 1.5}}, 0)};
    Simulation sim(*model_, s, *maps_);
    double closest = 1e9, reached_at = -1;
    run(sim, 60, [&] {
      closest = std::min(closest, (sim.root_m(0) - Eigen::Vector2d(0, 1.5)).norm());
      if (reached_at < 0 && sim.goal_reached(0)) reached_at = sim.time_s();
    });
    qInfo("reached after %.1f s (closest %.2f m)", reached_at, closest);
    QVERIFY(sim.goal_reached(0));
  }

  void straightWalkerNeedsNoStandingTurn() {
    // Eq. 14's beta (straight_beta on the cycle the maps play) makes the balanced mix walk
    // straight, so a walker toward a far goal straight ahead holds a turn morph near 0: on
    // average within 5 % of the full turn (about 1.6 deg a cycle of the bundled model's 32).
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{40, 0}}, 0)};
    Simulation sim(*model_, s, *maps_);
    double sum = 0;
    int n = 0;
    run(sim, 20, [&] {
      if (sim.time_s() > 5) {
        sum += sim.turn(0);
        ++n;
      }
    });
    qInfo("turn morph held over 5-20 s: %.3f (mean)", sum / n);
    QVERIFY2(std::abs(sum / n) < 0.05, qPrintable(QString::number(sum / n)));
  }

  void staticObstacleIsPassedOnTheFavouredSide() {
    // Straight at a pillar slightly right of the line: passed on the left; slightly left: on the
    // right.
    for (double side : {-1.0, 1.0}) {
      Scenario s;
      s.avatars = {walker({0, 0}, 0, {{16, 0}}, 0)};
      s.obstacles = {{{8, 0.4 * side}, 0.4}};
      Simulation sim(*model_, s, *maps_);
      double y_at_pillar = 0, closest = 1e9;
      run(sim, 20, [&] {
        const Eigen::Vector2d p = sim.root_m(0);
        closest = std::min(closest, (p - Eigen::Vector2d(8, 0.4 * side)).norm());
        if (std::abs(p.x() - 8) < 0.1) y_at_pillar = p.y();
      });
      qInfo("pillar on %s: y %.2f m at the pillar, closest %.2f m", side < 0 ? "right" : "left", y_at_pillar, closest);
      QVERIFY(y_at_pillar * side < 0);  // on the other side of the line than the pillar
      // The root stays 0.15 m clear of the surface (about the pelvis's half-width: the body does
      // not touch the pillar). The distance depends on rounding in a sensitive closed loop, so
      // builds differ (the -O1 sanitizer build passes closer than the release build).
      QVERIFY(closest > 0.4 + 0.15);
      QVERIFY(sim.goal_reached(0));
    }
  }

  void pillarDeadAheadIsPassed() {
    // The same pillar exactly on the line: eq. 12 alone vanishes there (the avatar would walk
    // into it); the clearance floor makes it pass. It may pass close, the gait's sway breaking
    // the tie (docs/scenarios.md, known limits): the root at least 0.1 m outside the pillar.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{16, 0}}, 0)};
    s.obstacles = {{{8, 0}, 0.4}};
    Simulation sim(*model_, s, *maps_);
    double closest = 1e9;
    run(sim, 20, [&] { closest = std::min(closest, (sim.root_m(0) - Eigen::Vector2d(8, 0)).norm()); });
    qInfo("pillar dead ahead: closest %.2f m to the centre of a 0.4 m pillar", closest);
    QVERIFY(closest > 0.4 + 0.1);
    QVERIFY(sim.goal_reached(0));
  }

  void headOnPairBothDeviate() {
    // Exactly head-on and 0.3 m apart. Exactly head-on the gait's sway decides the side, the
    // same for both (mirror images): they pass each other. 0.3 m apart, too: eq. 13 starts
    // acting 8 m before the predicted meeting, where the sway left in the low-passed velocities
    // moves the predicted position sideways by more than 0.3 m, so which side each takes depends
    // on the last bits of the gait (the release build keeps right, the -O1 sanitizer build
    // left); either way they turn opposite ways and pass clear of each other.
    for (double offset : {0.0, 0.3}) {
      Scenario s;
      s.avatars = {walker({0, 0}, 0, {{18, 0}}, 0), walker({18, offset}, std::numbers::pi, {{0, offset}}, 1)};
      Simulation sim(*model_, s, *maps_);
      double dev0 = 0, dev1 = 0, y0 = 0, y1 = 0;
      run(sim, 12, [&] {
        const double e0 = sim.root_m(0).y(), e1 = sim.root_m(1).y() - offset;
        if (std::abs(e0) > dev0) dev0 = std::abs(y0 = e0);
        if (std::abs(e1) > dev1) dev1 = std::abs(y1 = e1);
      });
      const SimulationMetrics m = sim.metrics();
      qInfo("offset %.1f m: lateral deviations %+.2f m and %+.2f m, closest %.2f m", offset, y0, y1, *m.min_distance_m);
      // Each steps at least half a metre aside (more than a body's width), opposite ways, and
      // they pass with room: roots 0.8 m apart, 0.3 m more than a contact (collision_m 0.5).
      QVERIFY(dev0 > 0.5 && dev1 > 0.5);
      QVERIFY(y0 * y1 < 0);
      QCOMPARE(m.collisions, 0LL);
      QVERIFY(*m.min_distance_m > 0.8);
    }
  }

  void sensingAtThirtyHertzPassesLikeEveryStep() {
    // Each avatar senses the others at 30 Hz by default (a quarter of the crowd each 120 Hz
    // step) and holds what it sensed in between. A head-on pair 0.3 m apart passes as it does
    // sensing at every step: both deviate by about as much and come about as close.
    auto pass = [&](double hz) {
      Scenario s;
      s.avatars = {walker({0, 0}, 0, {{18, 0}}, 0), walker({18, 0.3}, std::numbers::pi, {{0, 0.3}}, 1)};
      SimulationOptions o;
      o.navigation.sensing_hz = hz;
      Simulation sim(*model_, s, *maps_, o);
      double dev = 0;
      run(sim, 12, [&] { dev = std::max({dev, std::abs(sim.root_m(0).y()), std::abs(sim.root_m(1).y() - 0.3)}); });
      return std::tuple{sim.sensing_hz(), dev, *sim.metrics().min_distance_m, sim.metrics().collisions};
    };
    const auto [hz30, dev30, min30, coll30] = pass(30);
    const auto [hz0, dev0, min0, coll0] = pass(0);
    qInfo("30 Hz: largest deviation %.2f m, closest %.2f m; every step: %.2f m, %.2f m", dev30, min30, dev0, min0);
    QCOMPARE(hz30, 30.0);
    QCOMPARE(hz0, 120.0);
    QCOMPARE(coll30, 0LL);
    QCOMPARE(coll0, 0LL);
    // "About as much": within 0.15 m, a tenth of the distance walked between two senses of
    // one avatar and less than a fifth of either deviation.
    QVERIFY(std::abs(dev30 - dev0) < 0.15);
    QVERIFY(std::abs(min30 - min0) < 0.15);
  }

  void fasterWalkerSlowsBehindASlowerOne() {
    // Same lane, the one behind three times as fast: heading avoidance alone swerves late and
    // passes close; with the speed modulation it slows (by at least 10 %) while the other is in
    // its path ahead, stays clear (0.8 m, as the head-on pair) and keeps at least 0.1 m more room.
    auto queue = [](bool speed_control) {
      Scenario s;
      s.avatars = {walker({3, 0}, 0, {{30, 0}}, 0), walker({0, 0}, 0, {{30, 0}}, 1)};
      s.avatars[0].speed = 0.5;
      s.avatars[1].speed = 1.5;
      s.speed_control = speed_control;
      return s;
    };
    Simulation with(*model_, queue(true), *maps_), without(*model_, queue(false), *maps_);
    double slowest = 1;
    run(with, 25, [&] { slowest = std::min(slowest, with.speed_scale(1)); });
    run(without, 25);
    const double dw = *with.metrics().min_distance_m, dwo = *without.metrics().min_distance_m;
    qInfo("closest %.2f m with speed modulation (slowest scale %.2f), %.2f m without", dw, slowest, dwo);
    QVERIFY(slowest < 0.9);
    QVERIFY(dw > 0.8);
    QVERIFY(dw > dwo + 0.1);
    QCOMPARE(with.speed_scale(0), 1.0);  // the one ahead never slows (nobody in front)
  }

  void lockStepSynchronisesAndOffDoesNot() {
    Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/lockstep-crowd.json");
    s.avatars.resize(6);
    s.couplings[0].start_s = 1;
    Simulation on(*model_, s, *maps_), off(*model_, s, *maps_);
    off.set_coupling(false);
    run(on, 10);
    run(off, 10);
    const SimulationMetrics m = on.metrics();
    qInfo("spread %.3f rad with coupling, %.3f without; sync after %.2f cycles", on.phase_spread(0), off.phase_spread(0),
          m.sync_cycles.value_or(-1));
    // Locked: below the simulation's sync threshold (0.1 rad); uncoupled, the random start
    // phases stay apart (more than five times that).
    QVERIFY(on.phase_spread(0) < 0.1);
    QVERIFY(off.phase_spread(0) > 0.5);
    QVERIFY(m.sync_cycles && *m.sync_cycles <= 6);
    QVERIFY(!off.metrics().sync_cycles);
  }

  void followerCatchesUpAndKeepsItsDistance() {
    // The bundled Figure 5 scenario, whole (40 s, the leader turns a corner at 23 s): after
    // catching up the distance stays within +-20 % of the set 2.5 m (docs/scenarios.md's target
    // for Figure 5). While far behind, the follower runs at least 30 % faster than the leader.
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json");
    Simulation sim(*model_, s, *maps_);
    run(sim, 4);
    QVERIFY(sim.omega0(1) > 1.3 * sim.omega0(0));
    run(sim, 36);
    const double d = (sim.root_m(0) - sim.root_m(1)).norm();
    const SimulationMetrics m = sim.metrics();
    qInfo("distance %.2f m (set 2.5), largest error after catching up %.3f", d, m.follow_distance_error.value_or(-1));
    QVERIFY(m.follow_distance_error && *m.follow_distance_error <= 0.2);
    QVERIFY(std::abs(d - 2.5) < 0.5);
    QCOMPARE(m.collisions, 0LL);
  }

  void lockStepCrowdSynchronisesWithinThreeCycles() {
    // The bundled lock-step crowd (20 avatars, coupling on at 5 s): the Oc1 phases lock within
    // three gait cycles, no collisions, and every avatar keeps walking forward through the
    // transition: every avatar covers more than 0.3 m in each second (a quarter of the walking
    // pace; an avatar stepping back or stopping would not). The phase term moves the whole gait;
    // eq. 8's velocity pull on Oc1 alone, strong enough to lock that fast, sets Oc1 against
    // Oc2/Oc3.
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/lockstep-crowd.json");
    Simulation sim(*model_, s, *maps_);
    run(sim, 5);
    std::vector<double> x0(static_cast<size_t>(sim.size()));
    double slowest = 1e9;
    for (int second = 0; second < 7; ++second) {
      for (int a = 0; a < sim.size(); ++a) x0[static_cast<size_t>(a)] = sim.root_m(a).x();
      run(sim, 1);
      for (int a = 0; a < sim.size(); ++a) slowest = std::min(slowest, sim.root_m(a).x() - x0[static_cast<size_t>(a)]);
    }
    const SimulationMetrics m = sim.metrics();
    qInfo("sync after %.2f cycles, spread now %.3f rad, slowest avatar %.2f m in a second, %lld collisions",
          m.sync_cycles.value_or(-1), sim.phase_spread(0), slowest, m.collisions);
    QVERIFY(m.sync_cycles && *m.sync_cycles <= 3);
    QCOMPARE(m.collisions, 0LL);
    QVERIFY(slowest > 0.3);
    // The velocity coupling alone (6/s, no phase term) takes longer than the 3 cycles above, or
    // does not synchronise within the 12 s at all.
    Scenario v = s;
    v.couplings[0].strength = 6;
    v.couplings[0].phase_gain = 0;
    Simulation velocity_only(*model_, v, *maps_);
    run(velocity_only, 12);
    qInfo("velocity coupling only: sync after %.2f cycles", velocity_only.metrics().sync_cycles.value_or(-1));
    QVERIFY(!velocity_only.metrics().sync_cycles || *velocity_only.metrics().sync_cycles > 3);
  }

  void bundledMeetingAndCrossingMeetTheirTargets() {
    // Figures 6 and 7 as bundled, whole: no collision, every goal reached, and every avatar with
    // an emotion rule has switched by the end (meeting-emotions latches sad -> happy on meeting
    // another group; in crossing-groups happy and sad swap while the groups pass, and switch back
    // once apart, so there the switch is looked for during the run: mu above 0.9 at some time).
    // perturbedStartsStillAvoid checks that this is not luck of the last bits.
    for (const char* name : {"meeting-emotions", "crossing-groups"}) {
      const Scenario s = load_scenario(std::string(SYNERGY_RESOURCES_DIR "/scenarios/") + name + ".json");
      Simulation sim(*model_, s, *maps_);
      std::vector<double> most(static_cast<size_t>(sim.size()), 0);
      run(sim, s.duration_s, [&] {
        for (int a = 0; a < sim.size(); ++a) most[static_cast<size_t>(a)] = std::max(most[static_cast<size_t>(a)], sim.emotion(a));
      });
      const SimulationMetrics m = sim.metrics();
      qInfo("%s: %lld collisions, closest %.2f m, %d of %d goals", name, m.collisions, m.min_distance_m.value_or(-1),
            m.goals_reached, m.goals_total);
      QCOMPARE(m.collisions, 0LL);
      QCOMPARE(m.goals_reached, m.goals_total);
      QCOMPARE(m.goals_total, sim.size());
      for (int a = 0; a < sim.size(); ++a) QVERIFY2(most[static_cast<size_t>(a)] > 0.9, qPrintable(QString::number(a)));
    }
  }

  void aModelInMetresWalksTheSamePaths() {
    // The crowd places figures in metres by the model's own unit (units_per_metre): the bundled
    // model rescaled to metres (skeleton, hip heights, speeds) walks meeting-emotions along the
    // same root paths, its poses 1/100 of the centimetre model's.
    Model metres = *model_;
    metres.units = "m";
    metres.hip_height /= 100;
    for (Joint& j : metres.skeleton.joints) {
      j.offset /= 100;
      if (j.end_site) *j.end_site /= 100;
    }
    for (StyleModel& st : metres.styles) {
      st.hip_height /= 100;
      st.speed /= 100;
    }
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    Simulation cm(*model_, s, *maps_), m(metres, s, *maps_);
    QCOMPARE(cm.units_per_m(), 100.0);
    QCOMPARE(m.units_per_m(), 1.0);
    run(cm, 10);
    run(m, 10);
    double worst_root = 0, worst_joint = 0;
    for (int a = 0; a < cm.size(); ++a) {
      worst_root = std::max(worst_root, (cm.root_m(a) - m.root_m(a)).norm());
      for (size_t j = 0; j < cm.pose(a).positions.size(); ++j)
        worst_joint = std::max(worst_joint, (cm.pose(a).positions[j] / 100 - m.pose(a).positions[j]).norm());
    }
    qInfo("after 10 s: roots within %.2g m, joints within %.2g m", worst_root, worst_joint);
    QVERIFY2(cm.root_m(0).norm() > 1, "the avatars walked");
    QVERIFY(worst_root < 1e-6);
    QVERIFY(worst_joint < 1e-6);
    // A hip height that fits no unit is an error, not a figure a hundred times off.
    Model odd = metres;
    odd.hip_height = 5;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, Simulation(odd, s, *maps_));
  }

  void aModelWithoutCurvedWalksTurnsByPivoting() {
    // A model with no styles of the turn roles (here the bundled one with its curved walks
    // marked straight) turns its avatars by yawing the held stance foot: goals 90 degrees to
    // the left, 90 to the right and 180 behind are reached, and the recorded walks' foot skate
    // (the captures' rule) stays within the 2 cm/s target.
    Model flat = *model_;
    for (StyleModel& st : flat.styles) st.role = StyleRole::straight;
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{0, 6}}, 0), walker({20, 0}, 0, {{20, -6}}, 1), walker({40, 0}, 0, {{34, 0}}, 2)};
    Simulation sim(flat, s, *maps_);
    QVERIFY(sim.state().styles.pivots());
    CrowdRecorder rec(sim, 30, 1000);
    rec.record(sim);
    run(sim, 30, [&] { rec.record(sim); });
    const CrowdSkate skate = crowd_foot_skate(rec, sim);
    qInfo("pivoting: %d of 3 goals in 30 s, foot skate worst %.2f cm/s (avatar %d), mean %.2f",
          sim.metrics().goals_reached, skate.worst_cm_s.value_or(-1), skate.worst_avatar, skate.mean_cm_s.value_or(-1));
    QCOMPARE(sim.metrics().goals_reached, 3);
    QCOMPARE(skate.measured, 3);
    QVERIFY(*skate.worst_cm_s <= 2.0);
    // The avatar sent back turned round: its heading is near pi.
    QVERIFY2(std::abs(std::remainder(sim.heading_rad(2), 2 * M_PI)) > 2.5, qPrintable(QString::number(sim.heading_rad(2))));
    // With the roles the same model morphs toward its curved walks instead.
    const Simulation curved(*model_, s, *maps_);
    QVERIFY(!curved.state().styles.pivots());
    QCOMPARE(curved.state().styles.names[static_cast<size_t>(curved.state().styles.left)], std::string("turn-left"));
    // A scenario naming one curved walk needs the other: a model with only one says which.
    Model left_only = *model_;
    left_only.styles[static_cast<size_t>(left_only.find_style("turn-right"))].role = StyleRole::straight;
    Scenario named = s;
    named.left_style = "turn-left";
    try {
      Simulation bad(left_only, named, *maps_);
      QFAIL("expected a ScenarioError");
    } catch (const ScenarioError& e) {
      QCOMPARE(e.field(), std::string("turn_right_style"));
      QVERIFY2(std::string(e.what()).find("turn-right") != std::string::npos, e.what());
    }
    // Without names the model's lone turn-left is not used: the avatars pivot.
    QVERIFY(Simulation(left_only, s, *maps_).state().styles.pivots());
  }

  void ownCapturesWalkToTheirGoals_data() {
    QTest::addColumn<QString>("clip");
    QTest::addColumn<QString>("style");
    QTest::newRow("asf-amc") << "asf-amc/walking.amc" << "walking";                  // CMU, metres, curves 15 deg a cycle
    QTest::newRow("one bvh") << "bandai/dataset-1_walk_happy_001.bvh" << "happy";   // one clip, centimetres
  }

  void ownCapturesWalkToTheirGoals() {
    // A model learnt from one clip, without curved walks: four walkers crossing as in
    // meeting-emotions, and three sent 90 degrees left, 90 right and 180 behind, all reach their
    // goals without a collision, pivoting with foot skate within 2 cm/s; the showcase runs it.
    SYNERGY_REQUIRE_SHARED_DATA();
    QFETCH(QString, clip);
    QFETCH(QString, style);
    LearnOptions o;
    const Model m = learn_from_files({test::shared_data_dir() + "/" + clip.toStdString()}, o).model;
    QCOMPARE(m.styles.size(), size_t{1});
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, 0));
    // Smooth sources (the harmonic limit) give maps that fit: the largest residual within 1 % of
    // a source's standard deviation.
    double worst = 0;
    for (const PhaseMaps& p : maps) worst = std::max(worst, p.residual_rms().maxCoeff());
    qInfo("%s: sources kept to %d, %d, %d harmonics; maps' largest residual %.2f %% of a source's SD", qPrintable(clip),
          m.source_harmonics[0], m.source_harmonics[1], m.source_harmonics[2], 100 * worst);
    QVERIFY(worst <= 0.01);
    const auto walk = [&](std::vector<ScenarioAvatar> avatars, const char* what) {
      Scenario s;
      s.avatars = std::move(avatars);
      for (ScenarioAvatar& a : s.avatars) a.style = style.toStdString();
      Simulation sim(m, s, maps);
      QVERIFY(sim.state().styles.pivots());
      CrowdRecorder rec(sim, 30, 1000);
      rec.record(sim);
      run(sim, 30, [&] { rec.record(sim); });
      const CrowdSkate skate = crowd_foot_skate(rec, sim);
      const SimulationMetrics mt = sim.metrics();
      qInfo("%s, %s: %d of %d goals, %lld collisions, foot skate worst %.2f cm/s", qPrintable(clip), what,
            mt.goals_reached, sim.size(), mt.collisions, skate.worst_cm_s.value_or(-1));
      QCOMPARE(mt.goals_reached, sim.size());
      QCOMPARE(mt.collisions, 0LL);
      QCOMPARE(skate.measured, sim.size());
      QVERIFY(*skate.worst_cm_s <= 2.0);
    };
    walk({walker({9, 0}, M_PI, {{-9, 0}}, 0), walker({0, 9}, -M_PI / 2, {{0, -9}}, 1),
          walker({-9, 0}, 0, {{9, 0}}, 2), walker({0, -9}, M_PI / 2, {{0, 9}}, 3)},
         "crossing");
    walk({walker({0, 0}, 0, {{0, 6}}, 0), walker({20, 0}, 0, {{20, -6}}, 1), walker({40, 0}, 0, {{34, 0}}, 2)},
         "90 left, 90 right, 180 behind");
    Simulation show(m, load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/showcase.json"), maps);
    QCOMPARE(show.size(), 1);
  }

  void showcaseWalksEveryStraightStyle() {
    // The bundled showcase: one avatar per straight style that walks forwards, each on its own
    // circle, lap after lap; 40 s (more than the inner circle's lap) without a collision.
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/showcase.json");
    QVERIFY(s.avatars.empty());
    Simulation sim(*model_, s, *maps_);
    int straight = 0;
    for (const StyleModel& st : model_->styles) straight += st.role == StyleRole::straight && st.travel_deg == 0;
    QCOMPARE(sim.size(), straight);
    QCOMPARE(sim.style_from(0), model_->styles[0].name);
    const Eigen::Vector2d start = sim.root_m(0);
    run(sim, 5);
    QVERIFY((sim.root_m(0) - start).norm() > 3);
    run(sim, 35);
    const SimulationMetrics m = sim.metrics();
    QCOMPARE(m.goals_total, 0);  // laps have no last goal
    qInfo("showcase of %d styles, 40 s: %lld collisions, closest %.2f m", sim.size(), m.collisions, m.min_distance_m.value_or(-1));
    QCOMPARE(m.collisions, 0LL);
    // Each stays on its own circle (within a metre).
    for (int a = 0; a < sim.size(); ++a) {
      const double r = s.generator->size_m + a * s.generator->spacing_m;
      QVERIFY2(std::abs(sim.root_m(a).norm() - r) < 1.0, qPrintable(QString::number(a)));
    }
    // A model without a straight style cannot run it, and says so.
    Model curves_only = *model_;
    std::erase_if(curves_only.styles, [](const StyleModel& st) { return st.role == StyleRole::straight; });
    QVERIFY_THROWS_EXCEPTION(ScenarioError, Simulation(curves_only, s, *maps_));
  }

  void perturbedStartsStillAvoid() {
    // The same two scenarios started slightly differently (synergy bench avoidance: new random
    // start phases, every start moved by up to 0.3 m along x and y): still no collision and
    // every goal (docs/scenarios.md has synergy bench avoidance's figures with and without the
    // give-way and reciprocal-side rules).
    for (const char* name : {"meeting-emotions", "crossing-groups"}) {
      const Scenario base = load_scenario(std::string(SYNERGY_RESOURCES_DIR "/scenarios/") + name + ".json");
      double worst = 1e9;
      for (int r = 1; r <= 8; ++r) {
        const Scenario s = perturbed_scenario(base, r, 0.3);
        QCOMPARE(s.seed, base.seed + static_cast<std::uint64_t>(r));
        Simulation sim(*model_, s, *maps_);
        run(sim, s.duration_s);
        const SimulationMetrics m = sim.metrics();
        worst = std::min(worst, m.min_distance_m.value_or(-1));
        QVERIFY2(m.collisions == 0, qPrintable(QString("%1 run %2: %3 collisions").arg(name).arg(r).arg(m.collisions)));
        QCOMPARE(m.goals_reached, m.goals_total);
      }
      qInfo("%s, 8 perturbed runs: closest %.2f m", name, worst);
    }
    // Run 0 is the scenario itself; the perturbation moves every start by at most the jitter.
    const Scenario base = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    const Scenario same = perturbed_scenario(base, 0, 0.3), moved = perturbed_scenario(base, 5, 0.3);
    QCOMPARE(same.seed, base.seed);
    double largest = 0;
    for (size_t a = 0; a < base.avatars.size(); ++a) {
      QCOMPARE(same.avatars[a].start_m, base.avatars[a].start_m);
      const Eigen::Vector2d d = moved.avatars[a].start_m - base.avatars[a].start_m;
      QVERIFY(d.cwiseAbs().maxCoeff() <= 0.3);
      largest = std::max(largest, d.cwiseAbs().maxCoeff());
    }
    QVERIFY(largest > 0.01);  // and does move them (draws up to 0.3 m: some exceed 1 cm)
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, perturbed_scenario(base, 1, -0.1));
  }

  void pairingRulesCanBeSwitchedOff() {
    // "give_way": false and "reciprocal_sides": false in the scenario file do what the
    // NavigationParams flags do: the same run either way, and one that differs from the run
    // with the rules (the closest distance by more than 5 cm, so the rules did act).
    Scenario file = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    const Scenario with_rules = file;
    file.give_way = false;
    file.reciprocal_sides = false;
    SimulationOptions off;
    off.navigation.give_way = false;
    off.navigation.reciprocal_sides = false;
    Simulation by_file(*model_, file, *maps_), by_options(*model_, with_rules, *maps_, off),
        on(*model_, with_rules, *maps_);
    run(by_file, file.duration_s);
    run(by_options, file.duration_s);
    run(on, file.duration_s);
    const double a = *by_file.metrics().min_distance_m, b = *by_options.metrics().min_distance_m;
    qInfo("closest %.3f m without the rules (file), %.3f m (options), %.3f m with them", a, b,
          *on.metrics().min_distance_m);
    QCOMPARE(a, b);
    QVERIFY(std::abs(a - *on.metrics().min_distance_m) > 0.05);
  }

  void circleSwapOfAHundredArrives() {
    // The bundled circle-swap with 100 avatars (synergy simulate circle-swap.json --avatars 100:
    // 1.5 m apart on the circle, the generated duration): at least 95 % reach the opposite
    // point within it (circle_swap_duration_s sizes it for that).
    const std::string file = SYNERGY_RESOURCES_DIR "/scenarios/circle-swap.json";
    const Scenario s = with_avatar_count(load_scenario(file), 100, file);
    Simulation sim(*model_, s, *maps_);
    run(sim, s.duration_s);
    const SimulationMetrics m = sim.metrics();
    qInfo("%d of 100 in %.0f s, %lld collision events", m.goals_reached, s.duration_s, m.collisions);
    QVERIFY(m.goals_reached >= 95);
  }

  void emotionSwitchesOnMeetingAndCanBeOverridden() {
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{14, 0}}, 0), walker({14, 1.5}, std::numbers::pi, {{0, 1.5}}, 1)};
    for (auto& a : s.avatars) a.style = "sad";
    s.emotions = {{"sad", "happy", 3.0, 2.0, true, true}};
    Simulation sim(*model_, s, *maps_);
    QCOMPARE(sim.emotion(0), 0.0);
    QCOMPARE(sim.style_from(0), std::string("sad"));
    QCOMPARE(sim.style_to(0), std::string("happy"));
    run(sim, 14);
    // mu follows g(d) through a low-pass of a few gait cycles: within 10 % of the switched style
    // after 14 s, and within 5 % of the override 6 s after it.
    QVERIFY2(sim.emotion(0) > 0.9 && sim.emotion(1) > 0.9, qPrintable(QString::number(sim.emotion(0))));
    sim.set_emotion_override(0, 0.0);
    run(sim, 6);
    QVERIFY(sim.emotion(0) < 0.05);
    QVERIFY(sim.emotion(1) > 0.9);
  }

  void stylesCanBeChosenWhileRunning() {
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{30, 0}}, 0), walker({0, 3}, 0, {{30, 3}}, 0)};
    Simulation sim(*model_, s, *maps_);
    run(sim, 2);
    sim.set_styles(0, "happy", "sad");
    QCOMPARE(sim.style_from(0), std::string("happy"));
    QCOMPARE(sim.style_to(0), std::string("sad"));
    QCOMPARE(sim.style_from(1), std::string("normal"));  // the other avatar keeps its styles
    sim.set_emotion_override(0, 0.0);
    run(sim, 4);
    const double happy_cycle = sim.cycle_s(0);
    sim.set_emotion_override(0, 1.0);
    run(sim, 6);
    QVERIFY(sim.emotion(0) > 0.95);
    // The gait period follows the morph: sad's captured cycle is longer than happy's (by more
    // than 0.1 s in the bundled model).
    QVERIFY2(sim.cycle_s(0) > happy_cycle + 0.1, qPrintable(QString("%1 vs %2").arg(sim.cycle_s(0)).arg(happy_cycle)));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, sim.set_styles(0, "happy", "no-such-style"));
    QCOMPARE(sim.style_to(0), std::string("sad"));
  }

  void bitIdenticalForAnyThreadCount() {
    Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/plaza.json");
    s = with_avatar_count(s, 70, "plaza.json");
    Simulation one(*model_, s, *maps_), two(*model_, s, *maps_);
    for (int k = 0; k < 240; ++k) {
      one.step(1);
      two.step(3);
    }
    for (int a = 0; a < one.size(); ++a) {
      QVERIFY(one.root_m(a) == two.root_m(a));
      QCOMPARE(one.turn(a), two.turn(a));
      QVERIFY(one.pose(a).positions == two.pose(a).positions);
    }
    QCOMPARE(one.metrics().collisions, two.metrics().collisions);
  }

  void exportedBvhReimports() {
    // synergy simulate --out: frame 0 is the start state (the pose the constructor sets), then
    // 30 frames a second (every 4th step at 120 Hz). Each file, read back, puts every joint
    // where the simulation had it: in metres, the floor's x along X and its y along -Z.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{10, 0}}, 0), walker({0, 3}, 0, {{10, 3}}, 1)};
    s.avatars[1].scale = 0.8;
    Simulation sim(*model_, s, *maps_);
    CrowdRecorder rec(sim, 30, 100);
    std::vector<std::vector<Pose>> poses;  // per recorded frame, per avatar: the world pose
    const auto keep = [&] { poses.push_back({sim.pose(0), sim.pose(1)}); };
    rec.record(sim);
    keep();
    for (int k = 1; k <= 120; ++k) {
      sim.step(1);
      rec.record(sim);
      if (k % 4 == 0) keep();
    }
    QCOMPARE(rec.frames(), 31);
    QTemporaryDir dir;
    rec.write(sim, dir.path().toStdString() + "/out");
    const int joints = static_cast<int>(model_->skeleton.joints.size());
    for (int a = 0; a < 2; ++a) {
      const Clip c = read_bvh(dir.path().toStdString() + "/out/avatar_" + std::to_string(a) + ".bvh");
      QCOMPARE(c.frame_count(), 31);
      QVERIFY(std::abs(c.frame_time_s - 1.0 / 30) < 1e-9);
      QCOMPARE(c.joint_count(), joints - 1);  // joint_Root left out, Hips the root
      double worst = 0;
      Pose p;
      for (int f = 0; f < c.frame_count(); ++f) {
        forward_kinematics(c, f, p);
        for (int j = 1; j < joints; ++j) {
          const Eigen::Vector3d& q = poses[static_cast<size_t>(f)][static_cast<size_t>(a)].positions[static_cast<size_t>(j)];
          // The runtime's floor is (Z, X) of the model's axes (propagation.h), in centimetres.
          const Eigen::Vector3d expected = Eigen::Vector3d(q.z(), q.y(), -q.x()) / 100;
          worst = std::max(worst, (p.positions[static_cast<size_t>(j - 1)] - expected).norm());
        }
      }
      qInfo("avatar %d: every joint of every frame within %.2g m of the simulation's", a, worst);
      // 1e-6 m: the text's 9 significant digits (standardFormKeepsEveryWorldPosition).
      QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
    }
    const QString csv = QString::fromStdString(dir.path().toStdString() + "/out/paths.csv");
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString(f.readAll()).trimmed().split('\n');
    QCOMPARE(lines.size(), 1 + 31 * 2);
    QVERIFY2(lines[1].startsWith("0.0000,0,0.0000,0.0000,"), qPrintable(lines[1]));
    QVERIFY2(lines.last().startsWith("1.0000,1,"), qPrintable(lines.last()));
  }

  void exportResamplesAnyRate() {
    // 25 frames a second from 120 Hz steps: frame k at 0.04 k s is 4.8 k steps in, between two
    // steps: rotations slerped, the root moved linearly; frame 5 is step 24 itself.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{10, 2}}, 0)};
    Simulation sim(*model_, s, *maps_);
    CrowdRecorder r25(sim, 25, 40), r120(sim, 120, 200);
    r25.record(sim);
    r120.record(sim);
    for (int k = 0; k < 120; ++k) {
      sim.step(1);
      r25.record(sim);
      r120.record(sim);
    }
    QCOMPARE(r25.frames(), 26);
    QCOMPARE(r120.frames(), 121);
    const Clip c = r25.clip(sim, 0), steps = r120.clip(sim, 0);
    const int pelvis = model_->pelvis;
    double worst_rad = 0, worst_units = 0;
    for (int k = 0; k < c.frame_count(); ++k) {
      const double u = 4.8 * k;
      const int s0 = std::min(static_cast<int>(std::floor(u + 1e-9)), 119);
      const double w = u - s0;
      for (int j = 0; j < c.joint_count(); ++j)
        worst_rad = std::max(worst_rad, c.rotation(k, j).angularDistance(steps.rotation(s0, j).slerp(w, steps.rotation(s0 + 1, j))));
      const Eigen::Vector3d t = (1 - w) * steps.translation(s0, pelvis) + w * steps.translation(s0 + 1, pelvis);
      worst_units = std::max(worst_units, (c.translation(k, pelvis) - t).norm());
    }
    qInfo("25 fps frames within %.2g rad and %.2g units of the steps interpolated", worst_rad, worst_units);
    // 1e-9: the interpolation weights computed two ways (4.8 k here, k / (25 dt) there).
    QVERIFY2(worst_rad < 1e-9, qPrintable(QString::number(worst_rad)));
    QVERIFY2(worst_units < 1e-9, qPrintable(QString::number(worst_units)));
    for (int j = 0; j < c.joint_count(); ++j) QVERIFY(c.rotation(5, j).coeffs() == steps.rotation(24, j).coeffs());
    QVERIFY(c.translation(5, pelvis) == steps.translation(24, pelvis));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, CrowdRecorder(sim, 0, 10));
  }

  void stiffSettingsKeepTheOscillatorsFinite() {
    // dt 0.1 s, alpha 100 and a strong Oc1 coupling are all valid scenario values; plain RK4
    // turns every oscillator into NaN within 3 steps there. The guard sub-steps (and would
    // reset), so the oscillators stay on their cycles and the run says what it did.
    const Scenario s = load_scenario(SYNERGY_TEST_DATA_DIR "/bad/scenarios/stiff.json");
    Simulation sim(*model_, s, *maps_);
    double worst = 0;
    run(sim, s.duration_s, [&] {
      for (int a = 0; a < sim.size(); ++a)
        for (const OscState& o : sim.oscillators(a)) worst = std::max({worst, std::abs(o.y), std::isfinite(o.y + o.v) ? 0.0 : 1e300});
    });
    // Finite and bounded. Oc1 is driven toward the group's mean velocity at 100/s while the two
    // avatars' omega0 differ fivefold, so its amplitude exceeds the free cycle's 2 (12.6 here),
    // but never reaches the guard's runaway bound of 50 (no resets below).
    qInfo("largest |y| %.3g", worst);
    QVERIFY2(worst < 20, qPrintable(QString::number(worst)));
    for (int a = 0; a < sim.size(); ++a) {
      QVERIFY(sim.root_m(a).allFinite());
      for (const Eigen::Vector3d& q : sim.pose(a).positions) QVERIFY(q.allFinite());
    }
    const GuardCounts g = sim.metrics().guard;
    QCOMPARE(g.substepped_steps, 2LL * 60);  // every step of both avatars
    QCOMPARE(g.resets(), 0LL);
  }

  void alphaIsClampedToTheScenarioRange() {
    // The live control accepts what a scenario file accepts, 0 .. 100 (docs/robustness.md);
    // beyond it the clamp keeps the guard's work bounded, NaN would poison every oscillator.
    Scenario s;
    s.avatars = {walker({0, 0}, 0, {{8, 0}}, 0), walker({0, 2}, 0, {{8, 2}}, 0)};
    Simulation sim(*model_, s, *maps_);
    sim.set_alpha(2.5);
    QCOMPARE(sim.alpha(0), 2.5);
    QCOMPARE(sim.alpha(1), 2.5);
    sim.set_alpha(1e9);
    QCOMPARE(sim.alpha(0), 100.0);
    sim.set_alpha(-3);
    QCOMPARE(sim.alpha(1), 0.0);
    sim.set_alpha(1, std::numeric_limits<double>::infinity());
    QCOMPARE(sim.alpha(1), 100.0);
    sim.set_alpha(0, std::numeric_limits<double>::quiet_NaN());
    QCOMPARE(sim.alpha(0), 0.0);
    QCOMPARE(sim.alpha(1), 100.0);
    run(sim, 1);
    for (int a = 0; a < sim.size(); ++a)
      for (const OscState& o : sim.oscillators(a)) QVERIFY(std::isfinite(o.y) && std::isfinite(o.v));
  }
};

QTEST_GUILESS_MAIN(TestSimulation)
#include "test_simulation.moc"
