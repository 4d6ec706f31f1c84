// Euler conversions in every axis order, log/exp, sign continuity and means.
#include <QtTest>
#include <numbers>
#include <random>

#include "mocap/rotation.h"

using namespace synergy;

class TestRotation : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void eulerRoundTripAllOrders() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3.1, 3.1), ub(-1.5, 1.5);
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& axes : orders) {
      for (int n = 0; n < 200; ++n) {
        const double a[3] = {u(rng), ub(rng), u(rng)};
        const Eigen::Quaterniond q = euler_to_quat(axes, a, 3);
        const Eigen::Vector3d back = quat_to_euler(q, axes);
        const Eigen::Quaterniond q2 = euler_to_quat(axes, back.data(), 3);
        QVERIFY(q.angularDistance(q2) < 1e-9);
        QVERIFY((back - Eigen::Vector3d(a[0], a[1], a[2])).norm() < 1e-9);
      }
    }
  }

  void eulerMatchesBvhConvention() {
    // BVH "Zrotation Xrotation Yrotation": R = Rz * Rx * Ry (first channel outermost).
    const int axes[3] = {2, 0, 1};
    const double a[3] = {0.3, -0.7, 1.1};
    const Eigen::Matrix3d expect = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix();
    QVERIFY((euler_to_quat(axes, a, 3).toRotationMatrix() - expect).norm() < 1e-12);
  }

  void eulerContinuityPicksNearestSolution() {
    // A track that passes through 180 degrees must not jump by 360.
    const int axes[3] = {2, 0, 1};
    Eigen::Vector3d prev(0, 0, 0);
    bool first = true;
    for (int f = 0; f <= 100; ++f) {
      const double a[3] = {2.0 + 0.03 * f, 0.1, -0.2};
      const Eigen::Vector3d e = quat_to_euler(euler_to_quat(axes, a, 3), axes, first ? nullptr : &prev);
      if (!first) QVERIFY((e - prev).norm() < 0.1);
      QVERIFY(std::abs(e(0) - a[0]) < 1e-9);
      prev = e;
      first = false;
    }
  }

  void logExpInverse() {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0, 1);
    for (int n = 0; n < 500; ++n) {
      Eigen::Vector3d v(g(rng), g(rng), g(rng));
      if (v.norm() > 3.1) v *= 3.1 / v.norm();
      QVERIFY((quat_log(quat_exp(v)) - v).norm() < 1e-9);
    }
    QVERIFY(quat_log(Eigen::Quaterniond::Identity()).norm() == 0.0);
    // -q is the same rotation: the log must agree.
    Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.2, -0.4, 0.1));
    Eigen::Quaterniond nq;
    nq.coeffs() = -q.coeffs();
    QVERIFY((quat_log(q) - quat_log(nq)).norm() < 1e-12);
  }

  // quat_exp's series (angles up to pi) agrees with Eigen's AngleAxis (sin and cos) to rounding,
  // near zero, near pi and beyond it, and gives unit quaternions.
  void expMatchesAngleAxis() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0, worst_norm = 0;
    for (int n = 0; n < 20000; ++n) {
      Eigen::Vector3d axis(u(rng), u(rng), u(rng));
      if (axis.norm() < 1e-3) continue;
      axis.normalize();
      // Angles 0 .. 4 (past pi, where the other branch takes over), some tiny.
      const double angle = n % 10 == 0 ? 1e-9 * (u(rng) + 1) : 2 * (u(rng) + 1);
      const Eigen::Quaterniond q = quat_exp(angle * axis);
      const Eigen::Quaterniond ref(Eigen::AngleAxisd(angle, axis));
      worst = std::max(worst, (q.coeffs() - ref.coeffs()).cwiseAbs().maxCoeff());
      worst_norm = std::max(worst_norm, std::abs(q.norm() - 1));
    }
    QVERIFY2(worst < 5e-16, qPrintable(QString::number(worst)));
    QVERIFY2(worst_norm < 5e-16, qPrintable(QString::number(worst_norm)));
    QCOMPARE(quat_exp(Eigen::Vector3d::Zero()).coeffs(), Eigen::Quaterniond::Identity().coeffs());
    const double pi = std::numbers::pi;
    QVERIFY((quat_exp(Eigen::Vector3d(0, 0, pi)).coeffs() - Eigen::Quaterniond(0, 0, 0, 1).coeffs()).norm() < 1e-15);
  }

  void signContinuityAndMean() {
    std::vector<Eigen::Quaterniond> track;
    for (int f = 0; f < 50; ++f) {
      Eigen::Quaterniond q = quat_exp(Eigen::Vector3d(0.1 * std::sin(f * 2 * std::numbers::pi / 50), 0.5, 0));
      if (f % 3 == 0) q.coeffs() = -q.coeffs();
      track.push_back(q);
    }
    make_sign_continuous(track);
    for (size_t f = 1; f < track.size(); ++f) QVERIFY(track[f].coeffs().dot(track[f - 1].coeffs()) > 0);
    const Eigen::Quaterniond m = quat_mean(track);
    QVERIFY(m.angularDistance(quat_exp(Eigen::Vector3d(0, 0.5, 0))) < 1e-3);
    std::vector<Eigen::Quaterniond> constant(10, quat_exp(Eigen::Vector3d(0.3, 0.2, 0.1)));
    QVERIFY(quat_mean(constant).angularDistance(constant[0]) < 1e-12);
  }
};

QTEST_GUILESS_MAIN(TestRotation)
#include "test_rotation.moc"
