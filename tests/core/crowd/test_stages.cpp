// The stages of a crowd step, each on a state built by hand (crowd_state.h resize): sense,
// steer, social, measure, and the low-pass they share. The synthesis stage is tested through
// the whole runtime in test_crowd.cpp (each avatar walks as one figure stepped alone).
#include <QtTest>
#include <cmath>
#include <numbers>

#include "crowd/measure.h"
#include "crowd/sense.h"
#include "crowd/social.h"
#include "crowd/steer.h"
#include "util/filters.h"

using namespace synergy;

namespace {

constexpr double kDt = 1.0 / 120;

CrowdState crowd(int n) {
  CrowdState s;
  s.dt_s = kDt;
  resize(s, n);
  return s;
}

}  // namespace

class TestStages : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void lowPass() {
    // Forward Euler with the gain dt / tau capped at 1.
    QCOMPARE(low_pass(0.0, 1.0, 1.0, 0.1), 0.1);
    QCOMPARE(low_pass(2.0, 1.0, 0.5, 0.1), 2.0 + (1.0 - 2.0) * 0.2);
    // A time constant at or below the step lands on the target, never beyond it.
    QCOMPARE(low_pass(0.0, 1.0, 0.05, 0.1), 1.0);
    QCOMPARE(low_pass(0.0, 1.0, 0.0, 0.1), 1.0);
    QCOMPARE(low_pass(0.0, 1.0, std::nan(""), 0.1), 1.0);
    const Eigen::Vector2d v = low_pass<Eigen::Vector2d>({0, 4}, {1, 2}, 1.0, 0.25);
    QCOMPARE(v.x(), 0.25);
    QCOMPARE(v.y(), 3.5);
  }

  void senseNeighboursAndSpeed() {
    NavigationParams nav;
    nav.reciprocal_sides = false;  // eq. 12-13 as the paper has them, plus the clearance floor
    CrowdState s = crowd(3);
    // Avatar 0 at the origin heading +x; 1 coming toward it 3 m ahead and 0.2 m to its left;
    // 2 right beside it, 0.3 m to the left.
    s.position_m = {{0, 0}, {3, 0.2}, {0, 0.3}};
    s.velocity_m_s = {{1.2, 0}, {-1.2, 0}, {1.2, 0}};
    s.heading[1].desired_rad = std::numbers::pi;
    NeighbourGrid g;
    build_neighbour_grid(s, nav.neighbour_radius_m, g);
    sense(s, g, nav, {}, 0, 3);
    QCOMPARE(s.sensed.emotion_m[0], 0.3);
    // Avatar 1 is ahead on the left and approaching: the heading rate turns 0 right (away,
    // negative). 0 and 1 would pass 0.2 m apart, a tie for who goes first (within
    // give_way_tie_m): the higher index gives way (slows), the lower walks on.
    QVERIFY2(s.sensed.rate_rad_s[0] < -0.1, qPrintable(QString::number(s.sensed.rate_rad_s[0])));
    QCOMPARE(s.sensed.speed[0], 1.0);
    QVERIFY2(s.sensed.speed[1] < 1, qPrintable(QString::number(s.sensed.speed[1])));
    // With the planner, sensing keeps only the emotion's distance.
    nav.mode = Navigation::planner;
    s.sensed.rate_rad_s[0] = 42;
    s.sensed.emotion_m[0] = 42;
    sense(s, g, nav, {}, 0, 3);
    QCOMPARE(s.sensed.rate_rad_s[0], 42.0);
    QCOMPARE(s.sensed.emotion_m[0], 0.3);
  }

  void contactsAreCountedAtEveryStep() {
    CrowdState s = crowd(3);
    // 0 and 2 are 0.3 m apart (a contact, also closer than 0.45 m); 1 is 3 m away.
    s.position_m = {{0, 0}, {3, 0.2}, {0, 0.3}};
    s.sensing_every = 4;  // the metrics do not wait for an avatar's turn to sense
    s.steps = 1;
    UniformGrid g;
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, {}, 0, 3);
    QCOMPARE(s.contacts.nearest_m[0], 0.3);
    QCOMPARE(s.contacts.nearest_m[1], 1e300);  // nobody within 2.5 m
    QCOMPARE(s.contacts.new_collisions[0], 1);  // counted once, by the lower index
    QCOMPARE(s.contacts.new_close[0], 1);
    QCOMPARE(s.contacts.partners[0][0], 2 * 2 + 1);  // avatar 2, closer than close_m
    QCOMPARE(s.contacts.new_collisions[2], 0);
    // Still in contact at the next step: not a new event.
    measure_contacts(s, g, 2.5, {}, 0, 3);
    QCOMPARE(s.contacts.new_collisions[0], 0);
    QCOMPARE(s.contacts.new_close[0], 0);
    // 0.47 m apart: still a contact, no longer close; back to 0.3 m: a new close event only.
    s.position_m[2] = {0, 0.47};
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, {}, 0, 3);
    QCOMPARE(s.contacts.new_collisions[0], 0);
    QCOMPARE(s.contacts.partners[0][0], 2 * 2);
    s.position_m[2] = {0, 0.3};
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, {}, 0, 3);
    QCOMPARE(s.contacts.new_collisions[0], 0);
    QCOMPARE(s.contacts.new_close[0], 1);
  }

  void wallContactsAreCountedAtEveryStep() {
    CrowdState s = crowd(3);
    // A wall along y = 0 from x = 0 to 10: 0 is 0.2 m off it (a contact), 1 is 0.3 m off
    // (none), 2 is 0.1 m beyond its end (a contact, with the end point).
    s.position_m = {{5, 0.2}, {3, -0.3}, {10.1, 0}};
    const std::vector<Wall> walls = {{{0, 0}, {10, 0}}};
    UniformGrid g;
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, walls, 0, 3);
    QCOMPARE(s.contacts.at_wall, (std::vector<char>{2, 0, 2}));  // two contacts began
    measure(s, 0.1);
    QCOMPARE(s.metrics.wall_contacts, 2LL);
    // Still there: not new. 0 leaves and comes back: a new one.
    measure_contacts(s, g, 2.5, walls, 0, 3);
    QCOMPARE(s.contacts.at_wall, (std::vector<char>{1, 0, 1}));
    measure(s, 0.1);
    QCOMPARE(s.metrics.wall_contacts, 2LL);
    s.position_m[0] = {5, 0.3};
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, walls, 0, 3);
    QCOMPARE(s.contacts.at_wall[0], char(0));
    s.position_m[0] = {5, -0.2};
    g.build(s.position_m, 2.5);
    measure_contacts(s, g, 2.5, walls, 0, 3);
    measure(s, 0.1);
    QCOMPARE(metrics(s, 0.1, {}).wall_contacts, 3LL);
    QCOMPARE(metrics(s, 0.1, {}).collisions, 0LL);  // the pair metrics do not see walls
  }

  void steerTurnsAwayFromAWall() {
    // Heading mode: a walker heading east with a wall ahead slightly to its left (a segment
    // from (3, 0.2) to (3, 10), its nearest point (3, 0.2)) turns right, away from it; without
    // the wall it keeps straight on to its goal straight ahead.
    NavigationParams nav;
    CrowdState s = crowd(2);
    s.goals.points_m = {{{10, 0}}, {{10, 0}}};
    s.goals.current_m = {{10, 0}, {10, 0}};
    s.goals.count = {1, 1};
    s.position_m = {{0, 0}, {0, 0}};
    s.velocity_m_s = {{1.2, 0}, {1.2, 0}};
    steer(s, nav, {}, {}, 0, 1);
    const std::vector<Wall> walls = {{{3, 0.2}, {3, 10}}};
    steer(s, nav, {}, walls, 1, 2);
    qInfo("desired heading without the wall %.4f rad, with it %.4f rad", s.heading[0].desired_rad,
          s.heading[1].desired_rad);
    QCOMPARE(s.heading[0].desired_rad, 0.0);
    QVERIFY(s.heading[1].desired_rad < 0);
  }

  void senseIsStaggered() {
    // Sensing every 4 steps: on step 1 only the avatar with (1 + a) % 4 == 0 senses; the
    // others hold what they had.
    NavigationParams nav;
    CrowdState s = crowd(8);
    for (int a = 0; a < 8; ++a) s.position_m[static_cast<size_t>(a)] = {0.1 * a, 0};
    std::fill(s.sensed.emotion_m.begin(), s.sensed.emotion_m.end(), 42.0);
    s.sensing_every = 4;
    s.steps = 1;
    NeighbourGrid g;
    build_neighbour_grid(s, nav.neighbour_radius_m, g);
    sense(s, g, nav, {}, 0, 8);
    for (int a = 0; a < 8; ++a) {
      const bool due = (1 + a) % 4 == 0;
      QCOMPARE(s.sensed.emotion_m[static_cast<size_t>(a)] == 42.0, !due);
      QCOMPARE(senses_now(s, a), due);
    }
    QCOMPARE(s.sensed.emotion_m[3], 0.1);  // 3 sensed: 2 and 4 are 0.1 m away
  }

  void steerTowardGoalAndAroundObstacle() {
    NavigationParams nav;
    CrowdState s = crowd(2);
    // 0: a goal ahead on the left; 1: a goal straight ahead behind an obstacle slightly right.
    s.goals.points_m = {{{10, 10}}, {{10, 5}}};
    s.goals.current_m = {{10, 10}, {10, 5}};
    s.goals.count = {1, 1};
    s.position_m = {{0, 0}, {0, 5}};
    s.velocity_m_s = {{1.2, 0}, {1.2, 0}};
    steer(s, nav, {}, {}, 0, 1);
    QVERIFY(s.heading[0].desired_rad > 0);  // eq. 11's goal term: sin(pi/4) > 0, turn left
    QVERIFY(s.turn[0] > 0);
    const std::vector<Obstacle> obstacles = {{{3, 4.9}, 0.5}};
    steer(s, nav, obstacles, {}, 1, 2);
    QVERIFY2(s.heading[1].desired_rad > 0, qPrintable(QString::number(s.heading[1].desired_rad)));
  }

  void steerReachesGoalsInOrder() {
    NavigationParams nav;
    CrowdState s = crowd(1);
    s.goals.points_m = {{{0.5, 0}, {10, 0}}};
    s.goals.current_m = {{0.5, 0}};
    s.goals.count = {2};
    steer(s, nav, {}, {}, 0, 1);  // within goal_radius_m of the first goal
    QCOMPARE(s.goals.index[0], 1);
    QCOMPARE(s.goals.current_m[0], Eigen::Vector2d(10, 0));
    QVERIFY(!s.goals.reached[0]);
    s.position_m[0] = {9.5, 0};
    steer(s, nav, {}, {}, 0, 1);
    QCOMPARE(s.goals.index[0], 2);
    QVERIFY(s.goals.reached[0]);
  }

  void steerSpeedScale() {
    // Slows down with a time constant of slow_down_cycles gait cycles, speeds up with
    // speed_up_cycles (the low-pass's exact step).
    NavigationParams nav;
    CrowdState s = crowd(1);
    s.sensed.speed[0] = 0.3;
    steer(s, nav, {}, {}, 0, 1);
    QCOMPARE(s.speed_scale[0], low_pass(1.0, 0.3, nav.slow_down_cycles * 1.0, kDt));
    const double slowed = s.speed_scale[0];
    s.sensed.speed[0] = 1;
    steer(s, nav, {}, {}, 0, 1);
    QCOMPARE(s.speed_scale[0], low_pass(slowed, 1.0, nav.speed_up_cycles * 1.0, kDt));
  }

  void socialEmotion() {
    const std::vector<EmotionRule> rules = {{"normal", "happy", 2.5, 1.5, true, true},
                                            {"normal", "sad", 2.5, 1.5, false, true}};
    const FollowerParams follower;
    const SocialParams p{rules, follower, 1.0};
    CrowdState s = crowd(3);
    s.social.rule = {0, 1, -1};
    s.sensed.emotion_m = {1.0, 1.0, 1.0};  // within the threshold: g = 1
    social(s, p, 0, 3);
    QCOMPARE(s.social.mu_target[0], 1.0);
    QCOMPARE(s.mu[0], low_pass(0.0, 1.0, 1.0, kDt));  // one gait cycle's low-pass
    QCOMPARE(s.mu[2], 0.0);                          // no rule: stays
    s.sensed.emotion_m = {10.0, 10.0, 10.0};          // far again: g = 0
    social(s, p, 0, 3);
    QCOMPARE(s.social.mu_target[0], 1.0);  // latched
    QCOMPARE(s.social.mu_target[1], 0.0);  // not latched
    // A forced mu wins over g(d).
    s.social.mu_override[2] = 0.25;
    const double before = s.mu[2];
    social(s, p, 0, 3);
    QCOMPARE(s.mu[2], low_pass(before, 0.25, 1.0, kDt));
  }

  void socialFollowerCatchesUp() {
    const FollowerParams follower;
    const SocialParams p{{}, follower, 1.0};
    CrowdState s = crowd(2);
    // 1 follows 0 at 2 m but is 5 m behind, both walking at 1.2 m/s: it speeds up.
    s.social.leader = {-1, 0};
    s.position_m = {{5, 0}, {0, 0}};
    s.velocity_m_s = {{1.2, 0}, {1.2, 0}};
    social(s, p, 0, 2);
    QVERIFY2(s.social.follow_scale[1] > 1.5, qPrintable(QString::number(s.social.follow_scale[1])));
    QCOMPARE(s.social.follow_scale[0], 1.0);  // the leader is nobody's follower
    QCOMPARE(s.social.follow_error[1], -1.0);  // not yet within 10 % of the set distance
  }

  void couplingForces() {
    CrowdState s = crowd(3);
    s.social.group = {0, 0, 1};
    s.oscillators[0][0] = {1.0, 1.0};
    s.oscillators[1][0] = {1.0, 3.0};
    s.oscillators[2][0] = {1.0, 5.0};
    Coupling k;  // symmetric, group 0, strength 2
    s.coupling.couplings = {k};
    s.coupling.target_v = {0};
    s.coupling.phase_rad = {0};
    s.coupling.order = {0};
    s.coupling.members = {2};
    couple_groups(s);
    QCOMPARE(s.coupling.target_v[0], 2.0);  // the group's mean Oc1 velocity
    QCOMPARE(*s.coupling.since_s, 0.0);
    social(s, {{}, FollowerParams{}, 1.0}, 0, 3);
    QCOMPARE(s.social.oc1_force[0], k.strength * (2.0 - 1.0));
    QCOMPARE(s.social.oc1_force[1], k.strength * (2.0 - 3.0));
    QCOMPARE(s.social.oc1_force[2], 0.0);  // another group
    // Leader mode: toward the leader's velocity; the leader itself is not pulled.
    s.coupling.couplings[0].mode = Coupling::Mode::leader;
    s.coupling.couplings[0].leader = 1;
    couple_groups(s);
    social(s, {{}, FollowerParams{}, 1.0}, 0, 3);
    QCOMPARE(s.social.oc1_force[0], k.strength * (3.0 - 1.0));
    QCOMPARE(s.social.oc1_force[1], 0.0);
    // Switched off (or before its start): no target, no force, no active coupling.
    s.coupling.on = false;
    couple_groups(s);
    QVERIFY(std::isnan(s.coupling.target_v[0]));
    QVERIFY(!s.coupling.since_s);
    social(s, {{}, FollowerParams{}, 1.0}, 0, 3);
    QCOMPARE(s.social.oc1_force[0], 0.0);
  }

  void measureEndsTheStep() {
    CrowdState s = crowd(3);
    s.position_m = {{0, 0}, {0, 0}, {0, 0}};
    s.next_position_m = {{1, 0}, {3, 4}, {0, 2}};
    s.contacts.straight_m = {2, 0, 4};  // avatar 1 has no goals
    s.contacts.new_collisions = {1, 2, 0};
    s.contacts.new_close = {0, 1, 0};
    s.contacts.nearest_m = {0.4, 0.7, 0.9};
    s.social.follow_error = {-1, 0.05, -1};
    s.goals.points_m = {{{5, 5}}, {}, {{6, 6}}};
    s.goals.reached = {0, 0, 0};
    advance(s);
    QCOMPARE(s.position_m[1], Eigen::Vector2d(3, 4));
    QCOMPARE(s.next_position_m[1], Eigen::Vector2d(0, 0));  // the step's start
    QCOMPARE(s.steps, 1LL);
    QCOMPARE(s.time_s, kDt);
    measure(s, 0.1);
    QVERIFY(s.metrics.home_95_s < 0);  // none of the two is home
    // Avatar 0 reaches its goal; the path stops growing once it has.
    s.goals.reached[0] = 1;
    s.next_position_m = {{3, 0}, {3, 4}, {0, 3}};
    advance(s);
    measure(s, 0.1);
    QVERIFY(s.metrics.home_95_s < 0);  // 1 of 2: 50 %
    s.goals.reached[2] = 1;
    advance(s);  // next_position_m holds the step before's start: both walk back, home already
    measure(s, 0.1);
    QCOMPARE(s.metrics.home_95_s, 3 * kDt);
    const SimulationMetrics m = metrics(s, 0.1, {});
    QCOMPARE(m.collisions, 9LL);  // three steps' new contacts
    QCOMPARE(m.close_events, 3LL);
    QCOMPARE(*m.min_distance_m, 0.4);
    QCOMPARE(*m.deepest_penetration_m, 0.5 - 0.4);
    QCOMPARE(*m.follow_distance_error, 0.05);
    QCOMPARE(m.goals_total, 2);
    QCOMPARE(m.goals_reached, 2);
    // Avatar 0 walked 1 m of its 2 m, then reached its goal; avatar 2 walked 2 + 1 m (the third
    // step goes back over 1 m after it was home: not counted) of 4 m.
    QCOMPARE(*m.path_ratio, (1.0 / 2 + 3.0 / 4) / 2);
    QCOMPARE(*m.home_95_s, 3 * kDt);
    QVERIFY(!m.sync_cycles);  // no coupling
  }

  void straightLineOfAWalk() {
    QCOMPARE(straight_line_m({0, 0}, {}, 1), 0.0);
    QCOMPARE(straight_line_m({0, 0}, {{3, 4}}, 1), 4.0);
    QCOMPARE(straight_line_m({0, 0}, {{3, 4}, {3, 0}}, 1), 8.0);
    QCOMPARE(straight_line_m({0, 0}, {{0.5, 0}}, 1), 0.0);  // starts within reach of its goal
  }
};

QTEST_GUILESS_MAIN(TestStages)
#include "test_stages.moc"
