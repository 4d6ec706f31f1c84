// Feet, contacts, gait cycles and the learned-from signals, on the Bandai clips.
#include <QtTest>
#include <numbers>

#include "mocap/analysis.h"
#include "mocap/asf_amc.h"
#include "mocap/bvh.h"
#include "mocap/error.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"
#include "test_support.h"

using namespace synergy;

namespace {

// Gait period from the autocorrelation of the left foot height: the first local maximum above
// half the zero-lag value, refined by a parabola. Independent of the contact/cycle code.
double autocorrelation_period_s(const Clip& c) {
  const auto pos = joint_positions(c);
  const int n = c.joint_count(), foot = c.skeleton.find("Foot_L");
  std::vector<double> h;
  for (int f = 0; f < c.frame_count(); ++f) h.push_back(pos[static_cast<size_t>(f) * n + foot].y());
  double mean = 0;
  for (double v : h) mean += v;
  mean /= static_cast<double>(h.size());
  for (double& v : h) v -= mean;
  auto ac = [&](int k) {
    double s = 0;
    for (size_t i = 0; i + k < h.size(); ++i) s += h[i] * h[i + k];
    return s / static_cast<double>(h.size() - k);
  };
  const double a0 = ac(0);
  for (int k = 10; k < static_cast<int>(h.size()) / 2; ++k) {
    const double a = ac(k - 1), b = ac(k), d = ac(k + 1);
    if (b > 0.5 * a0 && b >= a && b >= d) {
      const double shift = 0.5 * (a - d) / (a - 2 * b + d);
      return (k + shift) * c.frame_time_s;
    }
  }
  return 0;
}

}  // namespace

class TestGait : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void footNames() {
    QCOMPARE(foot_side("Foot_L"), 0);
    QCOMPARE(foot_side("Foot_R"), 1);
    QCOMPARE(foot_side("LeftAnkleJoint"), 0);
    QCOMPARE(foot_side("RIGHTTOE"), 1);
    QCOMPARE(foot_side("lfoot"), 0);
    QCOMPARE(foot_side("rankle"), 1);
    QCOMPARE(foot_side("l.foot"), 0);
    QCOMPARE(foot_side("R_Foot"), 1);
    QCOMPARE(foot_side("Spine"), -1);
    QCOMPARE(foot_side("Toes"), -1);
  }

  void findFeetPrefersTheShallowestFootJoint() {
    Skeleton sk;
    for (const char* name : {"root", "LeftHip", "LeftAnkleJoint", "LeftMidFootJoint", "LeftToes",
                             "RightHip", "RightAnkleJoint", "RightMidFootJoint"}) {
      Joint j;
      j.name = name;
      j.parent = sk.joints.empty() ? -1 : (std::string(name) == "RightHip" ? 0 : int(sk.joints.size()) - 1);
      sk.joints.push_back(j);
    }
    const Feet feet = find_feet(sk);
    QCOMPARE(sk.joints[feet.left].name, std::string("LeftAnkleJoint"));
    QCOMPARE(sk.joints[feet.right].name, std::string("RightAnkleJoint"));
    const Feet given = find_feet(sk, "LeftToes", "RightMidFootJoint");
    QCOMPARE(sk.joints[given.left].name, std::string("LeftToes"));
    try {
      find_feet(sk, "NoSuchJoint", "");
      QFAIL("no error");
    } catch (const AnalysisError& e) {
      QCOMPARE(std::string(e.what()), std::string("left foot joint 'NoSuchJoint' not found"));
    }
    sk.joints.resize(5);  // no right side left
    try {
      find_feet(sk);
      QFAIL("no error");
    } catch (const AnalysisError& e) {
      QVERIFY(std::string(e.what()).find("no right foot joint found") == 0);
    }
  }

  void styleLabels() {
    StyleLabel a = style_label_from_path("/data/dataset-1_walk_sad_001.bvh");
    QCOMPARE(a.dataset, std::string("dataset-1"));
    QCOMPARE(a.content, std::string("walk"));
    QCOMPARE(a.style, std::string("sad"));
    QCOMPARE(a.id, std::string("001"));
    QCOMPARE(a.label, std::string("sad"));
    QCOMPARE(style_label_from_path("dataset-2_walk-turn-left_normal_002.bvh").label,
             std::string("turn-left"));
    QCOMPARE(style_label_from_path("x/dataset-2_walk-turn-right_happy_001.bvh").label,
             std::string("turn-right-happy"));
    QCOMPARE(style_label_from_path("my capture.bvh").label, std::string("my capture"));
    QCOMPARE(style_label_from_path("my capture.bvh").style, std::string());
  }

  void straightWalksGiveCycles() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const auto clips = test::bandai_clips("dataset-1_walk_");
    QCOMPARE(clips.size(), size_t(15));
    for (const auto& path : clips) {
      const Clip c = read_bvh(path);
      const ClipAnalysis a = analyse_clip(c);
      const QByteArray what = QByteArray::fromStdString(path);
      QVERIFY2(a.accepted_cycles() >= 3, what);
      // The captured styles range from angry (0.8 s) to sad (1.65 s) per cycle.
      QVERIFY2(a.period_mean_s > 0.7 && a.period_mean_s < 1.8, what);
      QVERIFY2(a.period_sd_s < 0.1 * a.period_mean_s, what);
      const double reference = autocorrelation_period_s(c);
      QVERIFY2(std::abs(a.period_mean_s - reference) < 0.05 * reference,
               qPrintable(QString("%1: %2 s vs autocorrelation %3 s")
                              .arg(what.data())
                              .arg(a.period_mean_s)
                              .arg(reference)));
      QVERIFY2(std::abs(a.turn_deg_per_cycle) < 5, what);
      // In walking a foot is in stance for about 60 % of the cycle (its own support and both
      // double supports); the range leaves room for the partial cycles at a clip's ends and for
      // a shuffle's flat landings, which are contact from the foot's own state.
      for (double fraction : {a.contact_fraction_left, a.contact_fraction_right})
        QVERIFY2(fraction > 0.35 && fraction < 0.85, qPrintable(QString("%1: %2").arg(what.data()).arg(fraction)));
      QCOMPARE(c.skeleton.joints[a.feet.left].name, std::string("Foot_L"));
      QCOMPARE(a.average_cycle.rows(), 100);
      QCOMPARE(a.average_cycle.cols(), 64);  // 21 rotating joints x 3 + hips height
      QVERIFY(std::abs(a.hip_height - 90) < 5);
    }
  }

  void everyClipAnalyses() {
    SYNERGY_REQUIRE_SHARED_DATA();
    // The shared data's README names two short backward clips: walk-back_normal_001 is one
    // step (31 frames, no complete cycle), walk-back_happy_001 yields few clean cycles.
    for (const auto& path : test::bandai_clips()) {
      const ClipAnalysis a = analyse_clip(read_bvh(path));
      if (path.find("walk-back_normal_001") != std::string::npos) {
        QCOMPARE(a.accepted_cycles(), 0);
        continue;
      }
      const int least = path.find("walk-back_happy_001") != std::string::npos ? 1 : 2;
      QVERIFY2(a.accepted_cycles() >= least, path.c_str());
      QVERIFY2(a.frequency_hz > 0.5 && a.frequency_hz < 1.4, path.c_str());
    }
  }

  void turningWalksTurn() {
    SYNERGY_REQUIRE_SHARED_DATA();
    // Y is up and the actor faces +Z: a left turn is a positive rotation about +Y.
    for (const auto& path : test::bandai_clips("dataset-2_walk-turn-left"))
      QVERIFY2(analyse_clip(read_bvh(path)).turn_deg_per_cycle > 15, path.c_str());
    for (const auto& path : test::bandai_clips("dataset-2_walk-turn-right"))
      QVERIFY2(analyse_clip(read_bvh(path)).turn_deg_per_cycle < -15, path.c_str());
  }

  void signalsAreSmallAndContinuous() {
    SYNERGY_REQUIRE_SHARED_DATA();
    double worst_euler_jump_deg = 0;
    for (const auto& path : test::bandai_clips()) {
      const Clip c = read_bvh(path);
      const ClipAnalysis a = analyse_clip(c);
      const Eigen::MatrixXd& v = a.signals.values;
      const int rot = v.cols() - 1;  // the last signal is the pelvis height
      // No jumps: from frame to frame a joint's signal moves no further than the joint itself
      // rotates (the rotation vector changes about as fast as the rotation; a wrapped angle or
      // a flipped sign would move it by much more).
      for (size_t k = 0; k < a.signals.joints.size(); ++k) {
        const int j = a.signals.joints[k];
        if (j == a.signals.pelvis) continue;  // relative to the heading; checked below
        for (int f = 1; f < c.frame_count(); ++f) {
          const double moved = (v.block<1, 3>(f, 3 * int(k)) - v.block<1, 3>(f - 1, 3 * int(k))).norm();
          const double rotated = c.rotation(f, j).angularDistance(c.rotation(f - 1, j));
          QVERIFY2(moved <= 1.5 * rotated + 1e-6,
                   qPrintable(QString("%1: %2 frame %3 moved %4 rad, rotated %5")
                                  .arg(path.c_str())
                                  .arg(a.signals.names[3 * k].c_str())
                                  .arg(f)
                                  .arg(moved)
                                  .arg(rotated)));
        }
      }
      const double step = (v.bottomRows(v.rows() - 1) - v.topRows(v.rows() - 1))
                              .leftCols(rot).cwiseAbs().maxCoeff();
      QVERIFY2(step < 0.8, qPrintable(QString("%1: step %2 rad").arg(path.c_str()).arg(step)));
      QVERIFY2(v.leftCols(rot).cwiseAbs().maxCoeff() < 2.0, path.c_str());
      // The same clips written as Euler angles jump (this is why the signals exist).
      const int spine = c.skeleton.find("Spine");
      const int axes[3] = {2, 0, 1};
      Eigen::Vector3d prev = quat_to_euler(c.rotation(0, spine), axes);
      for (int f = 1; f < c.frame_count(); ++f) {
        const Eigen::Vector3d e = quat_to_euler(c.rotation(f, spine), axes);
        worst_euler_jump_deg = std::max(worst_euler_jump_deg, (e - prev).cwiseAbs().maxCoeff() * 180 / std::numbers::pi);
        prev = e;
      }
    }
    QVERIFY(worst_euler_jump_deg > 180);
  }

  void signalsReconstructTheRotations() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Clip c = read_bvh(test::bandai_dir() + "/dataset-2_walk-turn-left_normal_001.bvh");
    const ClipAnalysis a = analyse_clip(c);
    const Signals& s = a.signals;
    QCOMPARE(c.skeleton.joints[s.pelvis].name, std::string("Hips"));
    Pose pose;
    for (int f = 0; f < c.frame_count(); ++f) {
      forward_kinematics(c, f, pose);
      for (size_t k = 0; k < s.joints.size(); ++k) {
        const int j = s.joints[k];
        const Eigen::Vector3d v = s.values.block<1, 3>(f, 3 * static_cast<int>(k)).transpose();
        Eigen::Quaterniond q = s.mean_rotations[k] * quat_exp(v);
        if (j == s.pelvis) {
          q = rotation_about(c.up_axis, s.heading_rad[f]) * q;
          QVERIFY(q.angularDistance(pose.orientations[j]) < 1e-9);
        } else {
          QVERIFY(q.angularDistance(c.rotation(f, j)) < 1e-9);
        }
      }
      QCOMPARE(s.values(f, s.height_signal()), pose.positions[s.pelvis].y());
    }
  }

  void slowCycleIsRejected() {
    SYNERGY_REQUIRE_SHARED_DATA();
    // Stretch the first 60 frames of a walk to 150: its first cycles become a slow outlier.
    const Clip c = read_bvh(test::bandai_dir() + "/dataset-2_walk_elderly_001.bvh");
    Clip s = c;
    const int head = 60, stretched = 150, rest = c.frame_count() - head;
    s.resize(stretched + rest);
    for (int f = 0; f < s.frame_count(); ++f) {
      const double src = f < stretched ? f * double(head) / stretched : f - stretched + head;
      const int f0 = std::min(static_cast<int>(src), c.frame_count() - 2);
      const double u = src - f0;
      for (int j = 0; j < c.joint_count(); ++j) {
        s.rotation(f, j) = c.rotation(f0, j).slerp(u, c.rotation(f0 + 1, j));
        s.translation(f, j) = (1 - u) * c.translation(f0, j) + u * c.translation(f0 + 1, j);
      }
    }
    const ClipAnalysis a = analyse_clip(s);
    const ClipAnalysis original = analyse_clip(c);
    int rejected = 0;
    for (const auto& cy : a.cycles)
      if (!cy.accepted) {
        ++rejected;
        QVERIFY(cy.start < stretched);
        QVERIFY(cy.rejected_because.find("far from the median") != std::string::npos ||
                cy.rejected_because.find("slower") != std::string::npos);
      }
    QVERIFY(rejected >= 1);
    QVERIFY(std::abs(a.period_mean_s - original.period_mean_s) < 0.05 * original.period_mean_s);
  }

  void resampledCyclesAreClosed() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const ClipAnalysis a = analyse_clip(read_bvh(test::bandai_dir() + "/dataset-1_walk_normal_001.bvh"));
    for (const auto& cyc : a.cycle_samples) {
      QCOMPARE(cyc.rows(), 100);
      // Closing the loop: the step from the last sample to the first is like any other step.
      const double wrap = (cyc.row(0) - cyc.row(99)).cwiseAbs().maxCoeff();
      const double typical = (cyc.bottomRows(99) - cyc.topRows(99)).cwiseAbs().maxCoeff();
      QVERIFY(wrap <= 1.5 * typical);
    }
  }

  // Which way a figure faces comes from its hips: the joints where the legs leave the pelvis
  // (Bandai's UpperLeg_L/R; in the shared ASF/AMC capture the hip joints, below "_dum" joints that sit on the root).
  void hipsAndFacing() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Clip bandai = read_bvh(test::bandai_dir() + "/dataset-1_walk_normal_001.bvh");
    const ClipAnalysis a = analyse_clip(bandai);
    QCOMPARE(bandai.skeleton.joints[static_cast<size_t>(a.signals.hips[0])].name, std::string("UpperLeg_L"));
    QCOMPARE(bandai.skeleton.joints[static_cast<size_t>(a.signals.hips[1])].name, std::string("UpperLeg_R"));
    const std::string cmu = test::shared_data_dir() + "/asf-amc/walking";
    const Clip c = read_asf_amc(cmu + ".asf", cmu + ".amc");
    const ClipAnalysis ca = analyse_clip(c);
    QCOMPARE(c.skeleton.joints[static_cast<size_t>(ca.signals.hips[0])].name, std::string("LeftHipJoint"));
    QCOMPARE(c.skeleton.joints[static_cast<size_t>(ca.signals.hips[1])].name, std::string("RightHipJoint"));
    // Facing +Z (Y up: heading 0) with the left hip at +X.
    QCOMPARE(facing_heading({10, 0, 0}, {-10, 0, 0}, 1), 0.0);
    QVERIFY(std::abs(facing_heading({0, 0, -10}, {0, 0, 10}, 1) - std::numbers::pi / 2) < 1e-12);
  }

  // The heading is the direction of travel, turned half a turn for backward walks, so that the
  // pelvis faces along it in every gait (signals.h): the backward clips travel at pi to it, the
  // forward and sideways ones along it, and in all of them the pelvis's mean yaw against the
  // heading stays within a quarter turn.
  void backwardWalksTravelAgainstTheHeading() {
    SYNERGY_REQUIRE_SHARED_DATA();
    int backward = 0, others = 0;
    for (const std::string& path : test::bandai_clips("dataset-1_walk")) {
      const bool back = path.find("walk-back_") != std::string::npos;
      if (path.find("walk-back_normal") != std::string::npos) continue;  // one step: no heading to speak of
      const Clip clip = read_bvh(path);
      const ClipAnalysis a = analyse_clip(clip);
      QVERIFY2(a.signals.travel_rad == (back ? std::numbers::pi : 0.0), path.c_str());
      const std::array<int, 2> hips = a.signals.hips;
      QVERIFY(hips[0] >= 0 && hips[1] >= 0);
      double along = 0;  // mean cosine between the heading and the way the hips face
      Pose pose;
      for (int f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(clip, f, pose);
        along += std::cos(a.signals.heading_rad[static_cast<size_t>(f)] -
                          facing_heading(pose.positions[static_cast<size_t>(hips[0])],
                                         pose.positions[static_cast<size_t>(hips[1])], clip.up_axis));
      }
      along /= clip.frame_count();
      // Forward walks face within a few degrees of the heading; the sideways clips' pelvis turns
      // up to about 45 degrees from the direction of travel (cos 0.7).
      QVERIFY2(along > 0.6, (path + ": mean cos " + std::to_string(along)).c_str());
      (back ? backward : others) += 1;
    }
    QCOMPARE(backward, 11);
    QVERIFY(others >= 39);
  }

  void tooShortClip() {
    Clip c;
    c.source = "tiny.bvh";
    c.frame_time_s = 0.1;
    c.skeleton.joints.push_back(Joint{"Hips", -1, {0, 0, 0}, {}, {}});
    c.resize(2);
    try {
      analyse_clip(c);
      QFAIL("no error");
    } catch (const AnalysisError& e) {
      QVERIFY(std::string(e.what()).find("tiny.bvh: 2 frames") == 0);
    }
  }
};

QTEST_GUILESS_MAIN(TestGait)
#include "test_gait.moc"
