// Posing avatars in groups (synthesis/pose_batch.h) gives the bits of posing them one at a time.
#include <QtTest>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "mocap/kinematics.h"
#include "model/model.h"
#include "synthesis/pose_batch.h"
#include "synthesis/synthesis.h"

using namespace synergy;

namespace {

const Model& bundled() {
  static const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
  return m;
}

Clip frames_of(const Model& m, int frames) {
  Clip c;
  c.skeleton = m.skeleton;
  c.up_axis = m.up_axis;
  c.resize(frames);
  return c;
}

// The same bits, or both NaN (which NaN an operation on two NaNs gives depends on the order of
// its operands, which the compiler may swap).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

template <class V>
bool same_bits(const V& a, const V& b) {
  for (Eigen::Index k = 0; k < a.size(); ++k)
    if (!same_bits(a.data()[k], b.data()[k])) return false;
  return true;
}

bool same_bits(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return same_bits(a.coeffs(), b.coeffs());
}

}  // namespace

class TestPoseBatch : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void groupsGiveTheBitsOfOneAtATime() {
    // Joint signals of every style's cycle, each perturbed a little, at random floor positions
    // and headings; a few avatars with joints turned beyond pi (quat_exp's other branch) and
    // one with a NaN signal. Every group size from 1 to 3 groups and a bit, so that partial
    // groups are posed too. The clips' frames start dirty (a translation off its offset).
    const Model& m = bundled();
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0, 0.05);
    std::uniform_real_distribution<double> where(-500, 500), heading(-4, 4);
    const int styles = static_cast<int>(m.styles.size());
    std::vector<Eigen::MatrixXd> cycles;
    for (int s = 0; s < styles; ++s) cycles.push_back(model_cycle(m, s));
    for (int count = 1; count <= 3 * kPoseLanes + 1; ++count) {
      std::vector<Eigen::VectorXd> x(static_cast<size_t>(count));
      std::vector<PoseRequest> requests(static_cast<size_t>(count));
      std::vector<Pose> batch(static_cast<size_t>(count)), single(static_cast<size_t>(count));
      for (int a = 0; a < count; ++a) {
        const Eigen::MatrixXd& c = cycles[static_cast<size_t>((a + count) % styles)];
        x[a] = c.row((a * 37 + count * 11) % c.rows()).transpose();
        for (Eigen::Index i = 0; i + 1 < x[a].size(); ++i) x[a](i) += noise(rng);
        if (a % 5 == 2) {  // one joint turned by 4 rad
          auto v = x[a].segment(3 * (a % static_cast<int>(m.joints.size())), 3);
          v *= 4 / std::max(1e-3, v.norm());
        }
        if (count == 3 * kPoseLanes + 1 && a == 6)
          x[a](4) = std::numeric_limits<double>::quiet_NaN();
        // The frames in reverse order: any frame may be any avatar's.
        requests[a] = {&x[a], {where(rng), where(rng)}, heading(rng), count - 1 - a, &batch[a]};
      }
      Clip grouped = frames_of(m, count), alone = frames_of(m, count);
      for (int f = 0; f < count; ++f) {
        grouped.translation(f, 1) += Eigen::Vector3d(1, 2, 3);
        alone.translation(f, 1) += Eigen::Vector3d(1, 2, 3);
      }
      pose_frames(m, requests, grouped);
      for (int a = 0; a < count; ++a) {
        const PoseRequest& r = requests[a];
        pose_frame(m, x[a], r.ground, r.heading_rad, alone, r.frame);
        forward_kinematics(alone, r.frame, single[a]);
      }
      for (int a = 0; a < count; ++a) {
        const int f = requests[a].frame;
        QCOMPARE(batch[a].positions.size(), m.skeleton.joints.size());
        for (int j = 0; j < grouped.joint_count(); ++j) {
          QVERIFY2(
              same_bits(grouped.rotation(f, j), alone.rotation(f, j)),
              qPrintable(QString("count %1 avatar %2 joint %3 rotation").arg(count).arg(a).arg(j)));
          QVERIFY2(
              same_bits(grouped.translation(f, j), alone.translation(f, j)),
              qPrintable(
                  QString("count %1 avatar %2 joint %3 translation").arg(count).arg(a).arg(j)));
          QVERIFY2(
              same_bits(batch[a].positions[j], single[a].positions[j]),
              qPrintable(QString("count %1 avatar %2 joint %3 position").arg(count).arg(a).arg(j)));
          QVERIFY2(
              same_bits(batch[a].orientations[j], single[a].orientations[j]),
              qPrintable(
                  QString("count %1 avatar %2 joint %3 orientation").arg(count).arg(a).arg(j)));
        }
      }
    }
  }

  void tooFewSignalsThrowBeforeWriting() {
    const Model& m = bundled();
    Eigen::VectorXd good = model_cycle(m, 0).row(0).transpose(),
                    short_one = good.head(good.size() - 2);
    Clip clip = frames_of(m, 2);
    const Clip before = clip;
    std::vector<Pose> poses(2);
    const std::vector<PoseRequest> requests{{&good, {0, 0}, 0, 0, &poses[0]},
                                            {&short_one, {0, 0}, 0, 1, &poses[1]}};
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, pose_frames(m, requests, clip));
    QVERIFY(clip.rotations == before.rotations);
    QVERIFY(clip.translations == before.translations);
    QVERIFY(poses[0].positions.empty());
  }
};

QTEST_APPLESS_MAIN(TestPoseBatch)
#include "test_pose_batch.moc"
