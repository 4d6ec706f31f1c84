// Navigation maths (eq. 11-13, section 4.3) as pure functions, and the grid against brute force.
#include <QtTest>
#include <numbers>
#include <random>

#include "crowd/grid.h"
#include "crowd/navigation.h"
#include "crowd/simulation.h"
#include "synthesis/synthesis.h"
#include "util/fast_math.h"

using namespace synergy;

class TestNavigation : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void goalTermTurnsTowardTheGoal() {
    // Heading east, goal to the north-east: positive rate (left turn); to the south-east: negative.
    QVERIFY(h_goal(0, {0, 0}, {5, 5}) > 0.7);
    QVERIFY(h_goal(0, {0, 0}, {5, -5}) < -0.7);
    QCOMPARE(h_goal(0, {0, 0}, {5, 0}), 0.0);
    QVERIFY(std::abs(h_goal(0.3, {1, 1}, {1 + std::cos(0.8), 1 + std::sin(0.8)}) - std::sin(0.5)) < 1e-12);
  }

  void fastArctangentAgreesWithTheLibrary() {
    // The whole circle (the axes and the diagonals included) at several radii, against
    // std::atan2: within 2e-8 rad (A&S 4.4.49), and in [-pi, pi].
    double worst = 0;
    for (int k = -4000; k <= 4000; ++k) {
      const double a = k * std::numbers::pi / 4000;
      for (double r : {1e-9, 0.37, 1.0, 250.0}) {
        const double y = r * std::sin(a), x = r * std::cos(a);
        const double f = fast_atan2(y, x);
        QVERIFY(f >= -std::numbers::pi && f <= std::numbers::pi);
        worst = std::max(worst, std::abs(wrap_angle(f - std::atan2(y, x))));
        if (x > 0) QVERIFY(std::abs(atan2_right_half(y, x) - std::atan2(y, x)) < 2e-8);
      }
    }
    QVERIFY2(worst < 2e-8, qPrintable(QString::number(worst)));
    QCOMPARE(fast_atan2(0, 0), 0.0);
    QCOMPARE(fast_atan2(0, -1), std::numbers::pi);
    QCOMPARE(fast_atan2(1, 0), std::numbers::pi / 2);
    QCOMPARE(fast_atan2(-1, 0), -std::numbers::pi / 2);
  }

  void avoidanceTermMatchesEq12AndItsCutOffs() {
    const NavigationParams n;
    // Obstacle slightly to the right of the heading (phi_ij < phi_i): turn left, eq. 12's value.
    const double dphi = 0.2, d = 2.0;
    const Eigen::Vector2d dir(std::cos(-dphi), std::sin(-dphi));
    const double expected = std::sin(dphi) * std::exp(-dphi * dphi / (2 * n.sigma_phi_rad * n.sigma_phi_rad)) *
                            std::exp(-d * d / (2 * n.sigma_d_m * n.sigma_d_m));
    // Delta phi comes from a polynomial arctangent (error <= 2e-8 rad; sweep below).
    QVERIFY(std::abs(h_avoid(0, dir, d, n) - expected) < 1e-9);
    QVERIFY(h_avoid(0, Eigen::Vector2d(std::cos(dphi), std::sin(dphi)), d, n) < 0);  // on the left: turn right
    // Every direction in front, both sides, against eq. 12 with std::atan2.
    double worst = 0;
    for (int k = -999; k <= 999; ++k) {
      const double a = k * (std::numbers::pi / 2) / 1000;  // -pi/2 < a < pi/2
      const Eigen::Vector2d u(std::cos(a), std::sin(a));
      const double e = std::sin(-a) * std::exp(-a * a / (2 * n.sigma_phi_rad * n.sigma_phi_rad)) *
                       std::exp(-d * d / (2 * n.sigma_d_m * n.sigma_d_m));
      worst = std::max(worst, std::abs(h_avoid(0, 3 * u, d, n) - e));
    }
    QVERIFY2(worst < 1e-8, qPrintable(QString::number(worst)));
    QCOMPARE(h_avoid(0, dir, 4.01, n), 0.0);                                       // beyond 4 m
    QCOMPARE(h_avoid(0, Eigen::Vector2d(-1, 0.1), 1.0, n), 0.0);                      // behind
  }

  void clearanceRepelsWhatIsDeadAhead() {
    // Eq. 12 as written is zero for an obstacle straight ahead; with the clearance its sine is
    // raised to clearance / distance, keeping its sign, and exactly ahead it turns right.
    const NavigationParams n;
    const double d = 2.0, c = 0.8, g = std::exp(-d * d / (2 * n.sigma_d_m * n.sigma_d_m));
    QCOMPARE(h_avoid(0, Eigen::Vector2d(d, 0), d, n), 0.0);
    QVERIFY(std::abs(h_avoid(0, Eigen::Vector2d(d, 0), d, n, c) - (-c / d * g)) < 1e-12);
    const Eigen::Vector2d slightly_right(std::cos(-0.01), std::sin(-0.01));  // sin 0.01 < 0.4
    const double r = h_avoid(0, slightly_right * d, d, n, c);
    QVERIFY2(r > 0.39 * g && r < 0.4 * g, qPrintable(QString::number(r / g)));  // left, about 0.4
    // Far off the line the clearance changes nothing.
    const Eigen::Vector2d wide(std::cos(-0.8), std::sin(-0.8));
    QCOMPARE(h_avoid(0, wide * d, d, n, c), h_avoid(0, wide * d, d, n));
    // Eq. 13 the same way: exactly head-on, both keep right.
    QCOMPARE(h_pcoll(0, {0, 0}, {1, 0}, {6, 0}, {-1, 0}, n), 0.0);
    QVERIFY(h_pcoll(0, {0, 0}, {1, 0}, {6, 0}, {-1, 0}, n, c) < 0);
    QVERIFY(h_pcoll(std::numbers::pi, {6, 0}, {-1, 0}, {0, 0}, {1, 0}, n, c) < 0);
  }

  void predictedCollisionOnlyWhenApproaching() {
    const NavigationParams n;
    // Head-on, j slightly to the right (y < 0): i turns left.
    const double h = h_pcoll(0, {0, 0}, {1, 0}, {10, -0.5}, {-1, 0}, n);
    QVERIFY2(h > 0, qPrintable(QString::number(h)));
    // Moving apart: nothing.
    QCOMPARE(h_pcoll(0, {0, 0}, {1, 0}, {-10, -0.5}, {-1, 0}, n), 0.0);
    // Predicted point farther than 8 m: nothing.
    QCOMPARE(h_pcoll(0, {0, 0}, {1, 0}, {40, -0.5}, {-1, 0}, n), 0.0);
  }

  void speedModulationForOthersAhead() {
    NavigationParams n;
    const Eigen::Vector2d east(1, 0), still(0, 0);
    QCOMPARE(speed_for_obstacle_ahead(east, {-1.0, 0}, still, n), 1.0);  // behind
    QCOMPARE(speed_for_obstacle_ahead(east, {0.5, 1.0}, still, n), 1.0);  // beside, outside the corridor
    QCOMPARE(speed_for_obstacle_ahead(east, {2.0, 0.2}, still, n), 1.0);  // ahead, beyond the free gap
    QCOMPARE(speed_for_obstacle_ahead(east, {0.5, 0.2}, still, n), n.min_speed);  // right in front
    const double mid = speed_for_obstacle_ahead(east, {0.5 * (n.stop_gap_m + n.free_gap_m), -0.3}, still, n);
    QVERIFY(std::abs(mid - 0.5 * (1 + n.min_speed)) < 1e-12);
    // Predicted collision: head-on 4 m ahead, closing at 2 m/s (tau 2 s) -> slower; moving away
    // or passing wide -> nothing.
    const double head_on = speed_for_obstacle_ahead(east, {4.0, 0.3}, {-2.0, 0}, n);
    const double expected = n.min_speed + (1 - n.min_speed) * (2.0 - n.stop_time_s) / (n.horizon_s - n.stop_time_s);
    QVERIFY(std::abs(head_on - expected) < 1e-12);
    QCOMPARE(speed_for_obstacle_ahead(east, {4.0, 0.3}, {2.0, 0}, n), 1.0);
    QCOMPARE(speed_for_obstacle_ahead(east, {4.0, 1.5}, {-2.0, 0}, n), 1.0);
    // Only another ahead counts: side by side and converging, the one slightly behind gives way.
    QVERIFY(speed_for_obstacle_ahead(east, {0.3, -0.9}, {0, 0.5}, n) < 1.0);
    QCOMPARE(speed_for_obstacle_ahead(east, {-0.3, 0.9}, {0, -0.5}, n), 1.0);
  }

  void onlyTheOnePassedInFrontOfGivesWay() {
    NavigationParams n;
    const Eigen::Vector2d east(1, 0), north(0, 1);
    // Crossing at right angles: i walks east from the origin at 1 m/s, j north from (2, -2.4):
    // i reaches the crossing 0.4 s before j, so j (the one i passes in front of) slows, i not.
    const Eigen::Vector2d offset(2, -2.4), vrel = north - east;
    QCOMPARE(speed_for_obstacle_ahead(east, offset, vrel, n), 1.0);
    QVERIFY(speed_for_obstacle_ahead(north, -offset, -vrel, n) < 0.95);
    // Both at once: a tie, the avatar with the lower index (other_first_on_tie false) walks on.
    const Eigen::Vector2d tie(2, -2);
    QVERIFY(speed_for_obstacle_ahead(east, tie, vrel, n, true) < 0.9);
    QCOMPARE(speed_for_obstacle_ahead(east, tie, vrel, n, false), 1.0);
    // Without giving way both slow.
    n.give_way = false;
    QVERIFY(speed_for_obstacle_ahead(east, offset, vrel, n) < 0.95);
    QVERIFY(speed_for_obstacle_ahead(north, -offset, -vrel, n) < 0.95);
  }

  void bothOfAPairPassOnTheSameSides() {
    NavigationParams n;
    const Eigen::Vector2d east(1, 0), west(-1, 0);
    // Head-on, exactly: both keep right.
    QCOMPARE(passing_side(east, {6, 0}, {-2, 0}, n), -1);
    QCOMPARE(passing_side(west, {-6, 0}, {2, 0}, n), -1);
    // The other 0.3 m to the right, 3 s away: still both keep right (time to swap sides) ...
    QCOMPARE(passing_side(east, {6, -0.3}, {-2, 0}, n), -1);
    QCOMPARE(passing_side(west, {-6, 0.3}, {2, 0}, n), -1);
    // ... but 0.5 s away they pass as they come: both swerve left.
    QCOMPARE(passing_side(east, {1, -0.3}, {-2, 0}, n), 1);
    QCOMPARE(passing_side(west, {-1, 0.3}, {2, 0}, n), 1);
    // Overtaking in one lane: the one behind swerves right, the one ahead left (not both right,
    // which would take them the same way).
    QCOMPARE(passing_side(east, {3, 0}, {-1, 0}, n), -1);
    QCOMPARE(passing_side(east, {-3, 0}, {1, 0}, n), 1);
    // No relative motion: no side.
    QCOMPARE(passing_side(east, {3, 0}, {0, 0}, n), 0);
    // Any pair clearly off a tie: each swerves away from where the other will be at the closest
    // approach (m, i's offset to j then), i along -m and j along +m.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    int checked = 0;
    for (int k = 0; k < 2000; ++k) {
      const double a = 3.2 * u(rng), b = 3.2 * u(rng);
      const Eigen::Vector2d hi(std::cos(a), std::sin(a)), hj(std::cos(b), std::sin(b));
      const Eigen::Vector2d offset(6 * u(rng), 6 * u(rng)), vrel = hj - hi;
      if (vrel.norm() < 0.1) continue;
      const Eigen::Vector2d m = offset - offset.dot(vrel) / vrel.squaredNorm() * vrel;
      if (m.norm() < n.pass_tie_m + 0.05) continue;
      const Eigen::Vector2d left_i(-hi.y(), hi.x()), left_j(-hj.y(), hj.x());
      if (std::abs(left_i.dot(m)) < 1e-6 || std::abs(left_j.dot(m)) < 1e-6) continue;
      QVERIFY(passing_side(hi, offset, vrel, n) * left_i.dot(m) < 0);
      QVERIFY(passing_side(hj, -offset, -vrel, n) * left_j.dot(m) > 0);
      ++checked;
    }
    QVERIFY(checked > 500);
  }

  void headingControlLowPassAndFeedback() {
    NavigationParams n;
    // A constant desired rate: the filtered heading lags by about rate x cycle, the command turns
    // the same way; an actual heading to the left of the filtered one commands a right turn.
    HeadingState s{0, 0, 0};
    HeadingStep st{};
    for (int k = 0; k < 1200; ++k) st = heading_control(st.state, 0.2, st.state.filtered_rad, 1.0, 0.01, n);
    QVERIFY(std::abs(st.state.desired_rad - 2.4) < 1e-9);
    QVERIFY(std::abs(st.state.desired_rad - st.state.filtered_rad - 0.2) < 0.01);
    QVERIFY(std::abs(st.turn - 0.2 / n.max_turn_rate_rad_s) < 0.02);
    const HeadingStep r = heading_control(s, 0, 0.3, 1.0, 0.01, n);
    QVERIFY(r.turn < -0.5);
    QVERIFY(std::abs(heading_control(s, 100, -3, 0.01, 1, n).turn) <= 1.0);
  }

  void emotionAndFollowerControls() {
    QCOMPARE(emotion_of_distance(1.0, 2.0, 1.0), 1.0);
    QCOMPARE(emotion_of_distance(3.5, 2.0, 1.0), 0.0);
    QVERIFY(std::abs(emotion_of_distance(2.5, 2.0, 1.0) - 0.5) < 1e-12);
    // follower_control(integral, d, dd/dt, d_set, feedforward, dt)
    QCOMPARE(follower_control(0, 6, 0, 2, 1.0, 0.01).omega_scale, FollowerParams{}.hi);  // far behind: fastest
    QVERIFY(follower_control(0, 1, 0, 2, 1.0, 0.01).omega_scale < 1.0);                // too close: slower
    QCOMPARE(follower_control(0, 2, 0, 2, 1.3, 0.01).omega_scale, 1.3);  // at the distance: the feed-forward
    // The rate term brakes while closing in (PD): at the set distance but approaching at
    // 0.3 m/s the scale is below the feed-forward by kd * 0.3 / 2.
    const FollowerStep closing = follower_control(0, 2, -0.3, 2, 1.3, 0.01);
    QVERIFY(std::abs(closing.omega_scale - (1.3 - FollowerParams{}.kd * 0.15)) < 1e-12);
    // No wind-up: while saturated the integral does not grow; unsaturated it does.
    QCOMPARE(follower_control(0.1, 8, 0, 2, 1.0, 0.5).integral, 0.1);
    QVERIFY(follower_control(0.1, 2.1, 0, 2, 1.0, 0.5).integral > 0.1);
    // Feed-forward: the scale at which the follower walks as fast as its leader.
    QVERIFY(std::abs(follower_feedforward(1.2, 1.2, 0.8, 1.0) - 1.8) < 1e-12);
    QCOMPARE(follower_feedforward(1.2, 1.2, 0.01, 1.4), 1.4);  // standing: the fallback
  }

  void mixCoefficientsEqualTheComposedMorphs() {
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const StyleMix a = style_mix(m, m.find_style("sad")), b = style_mix(m, m.find_style("happy")),
                   l = style_mix(m, m.find_style("turn-left")), r = style_mix(m, m.find_style("turn-right"));
    for (double mu : {0.0, 0.3, 1.0})
      for (double beta : {-0.5, 0.0, 0.4})
        for (double turn : {-1.0, -0.4, 0.0, 0.7, 1.0}) {
          const StyleMix ref = turn_mix(balanced_mix(morph(b, a, mu), l, r, beta), l, r, turn);
          const auto c = mix_coefficients(mu, beta, turn);
          const Eigen::MatrixXd w = c[0] * a.weights + c[1] * b.weights + c[2] * l.weights + c[3] * r.weights;
          QVERIFY((w - ref.weights).cwiseAbs().maxCoeff() < 1e-12);
          QVERIFY(std::abs(c[0] * a.omega0 + c[1] * b.omega0 + c[2] * l.omega0 + c[3] * r.omega0 - ref.omega0) < 1e-12);
        }
  }

  void gridEqualsBruteForce() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-60, 60);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<Eigen::Vector2d> p(trial == 2 ? 1 : 800);
      for (auto& q : p) q = {u(rng), u(rng) * (trial == 1 ? 10 : 1)};  // trial 1: a sparse, long crowd
      if (trial == 0) p[5] = p[6];                                     // two at the same place
      UniformGrid g;
      g.build(p, 8);
      for (int i = 0; i < static_cast<int>(p.size()); ++i) {
        std::vector<int> got;
        g.for_each_neighbour(i, 8, [&](int j) { got.push_back(j); });
        std::sort(got.begin(), got.end());
        QCOMPARE(got, brute_force_neighbours(p, i, 8));
        got.clear();
        g.for_each_neighbour(i, 3.5, [&](int j) { got.push_back(j); });
        std::sort(got.begin(), got.end());
        QCOMPARE(got, brute_force_neighbours(p, i, 3.5));
      }
    }
  }
};

QTEST_GUILESS_MAIN(TestNavigation)
#include "test_navigation.moc"
