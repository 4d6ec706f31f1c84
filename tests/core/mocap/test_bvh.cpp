// BVH reading, writing and forward kinematics, on small hand-written files, on every Bandai
// clip, and on the malformed fixtures in tests/data/bad/.
#include <QTemporaryDir>
#include <QtTest>
#include <sys/stat.h>

#include <filesystem>
#include <numbers>
#include <sstream>

#include "mocap/bvh.h"
#include "mocap/error.h"
#include "mocap/kinematics.h"
#include "mocap/load.h"
#include "mocap/rotation.h"
#include "mocap/signals.h"
#include "test_support.h"
#include "util/file_io.h"

using namespace synergy;

namespace {

// Two joints with different rotation orders, position channels on the child (they replace its
// OFFSET), an End Site, tabs and CRLF line ends.
const char* kSmall =
    "HIERARCHY\r\n"
    "ROOT Hips\r\n"
    "{\r\n"
    "\tOFFSET 1 2 3\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\r\n"
    "\tJOINT Leg\r\n"
    "\t{\r\n"
    "\t\tOFFSET 0 -10 0\r\n"
    "\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\r\n"
    "\t\tEnd Site\r\n"
    "\t\t{\r\n"
    "\t\t\tOFFSET 0 -5 0\r\n"
    "\t\t}\r\n"
    "\t}\r\n"
    "}\r\n"
    "MOTION\r\n"
    "Frames:\t2\r\n"
    "Frame Time:\t0.5\r\n"
    "10 20 30 90 0 0 0 -8 0 0 0 0\r\n"
    "0 0 0 0 0 90 0 -10 0 90 0 0  \r\n";

// The numbers of the MOTION rows of a BVH text.
std::vector<std::vector<double>> motion_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text.substr(text.find("Frame Time:")));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

double max_abs_diff(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

class TestBvh : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void parsesSmallFile() {
    const Clip c = parse_bvh(kSmall, "small.bvh");
    QCOMPARE(c.joint_count(), 2);
    QCOMPARE(c.frame_count(), 2);
    QCOMPARE(c.frame_time_s, 0.5);
    QCOMPARE(c.skeleton.joints[1].name, std::string("Leg"));
    QCOMPARE(c.skeleton.joints[1].parent, 0);
    QVERIFY(c.skeleton.joints[1].end_site.has_value());
    QCOMPARE(c.skeleton.channel_count(), 12);
    // Frame 0: root at (10,20,30), rotated 90 deg about Z; the leg's position channels give
    // (0,-8,0) instead of its OFFSET (0,-10,0).
    Pose pose;
    forward_kinematics(c, 0, pose);
    QVERIFY(max_abs_diff(pose.positions[0], {10, 20, 30}) < 1e-12);
    QVERIFY(max_abs_diff(pose.positions[1], {18, 20, 30}) < 1e-12);  // Rz(90) * (0,-8,0) = (8,0,0)
    QVERIFY(max_abs_diff(end_site_position(c, pose, 1), {23, 20, 30}) < 1e-12);
    // Frame 1: root rotated 90 deg about Y, leg rotated 90 deg about X (channel order XYZ).
    forward_kinematics(c, 1, pose);
    QVERIFY(max_abs_diff(pose.positions[1], {0, -10, 0}) < 1e-12);
    // Leg end site: Ry(90) * Rx(90) * (0,-5,0) = Ry(90) * (0,0,-5) = (-5,0,0).
    QVERIFY(max_abs_diff(end_site_position(c, pose, 1), {-5, -10, 0}) < 1e-12);
  }

  void everyBandaiClipParses() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const auto clips = test::bandai_clips();
    QVERIFY(clips.size() >= 66);  // 15 + 12 x 3 dataset-1 walks (straight, sideways, backward), 15 of dataset 2
    for (const auto& path : clips) {
      const Clip c = read_bvh(path);
      QCOMPARE(c.joint_count(), 22);  // joint_Root + 21 rotating joints
      QCOMPARE(c.skeleton.channel_count(), 22 * 6);
      QVERIFY2(c.frame_count() >= 31, path.c_str());  // the shortest, walk-back_normal_001: one step
      QVERIFY(std::abs(c.fps() - 30.0) < 0.01);
    }
  }

  void roundTripKeepsHierarchyAndValues() {
    std::vector<std::string> inputs = {"small.bvh"};
    if (test::have_shared_data()) {
      inputs = test::bandai_clips();
    }
    for (const auto& path : inputs) {
      const Clip a = path == "small.bvh" ? parse_bvh(kSmall, path) : read_bvh(path);
      const std::string text = format_bvh(a);
      const Clip b = parse_bvh(text, "written.bvh");
      QCOMPARE(b.joint_count(), a.joint_count());
      QCOMPARE(b.frame_count(), a.frame_count());
      QVERIFY(std::abs(b.frame_time_s - a.frame_time_s) < 1e-9);
      for (int j = 0; j < a.joint_count(); ++j) {
        const Joint &ja = a.skeleton.joints[j], &jb = b.skeleton.joints[j];
        QCOMPARE(jb.name, ja.name);
        QCOMPARE(jb.parent, ja.parent);
        QVERIFY(jb.channels == ja.channels);
        QVERIFY(max_abs_diff(jb.offset, ja.offset) < 1e-4);
        QCOMPARE(jb.end_site.has_value(), ja.end_site.has_value());
      }
      double worst_t = 0, worst_r = 0;
      for (int f = 0; f < a.frame_count(); ++f)
        for (int j = 0; j < a.joint_count(); ++j) {
          worst_t = std::max(worst_t, max_abs_diff(a.translation(f, j), b.translation(f, j)));
          worst_r = std::max(worst_r, a.rotation(f, j).angularDistance(b.rotation(f, j)));
        }
      QVERIFY2(worst_t < 1e-4, path.c_str());
      QVERIFY2(worst_r * 180 / std::numbers::pi < 1e-4, path.c_str());
      // Written Euler angles are as continuous as the file's own: no joint's angles jump from
      // frame to frame more than the file's did (the writer picks the nearest solution). Judged
      // per joint, over its three rotation channels together: near gimbal lock (a middle angle
      // near 90 degrees) the nearest triple may step a middle angle slightly past 90 to save
      // the outer two a jump of 180 or more (walk-back_feminine_001, Hips, frame 270).
      if (path != "small.bvh") {
        const auto original = motion_rows(read_text_file(path));
        const auto written = motion_rows(text);
        QCOMPARE(written.size(), original.size());
        size_t ch = 0;
        for (const Joint& joint : a.skeleton.joints) {
          double jump_o = 0, jump_w = 0;  // of the joint's rotation channels
          for (const Channel c : joint.channels) {
            const bool rotation = is_rotation(c);
            double channel_o = 0, channel_w = 0;
            for (size_t f = 1; f < original.size(); ++f) {
              channel_o = std::max(channel_o, std::abs(original[f][ch] - original[f - 1][ch]));
              channel_w = std::max(channel_w, std::abs(written[f][ch] - written[f - 1][ch]));
            }
            if (rotation) {
              jump_o = std::max(jump_o, channel_o), jump_w = std::max(jump_w, channel_w);
            } else {  // a position channel on its own; 1e-3: the files' 4 decimals and ours
              QVERIFY2(channel_w <= channel_o + 1e-3, (path + ": " + joint.name).c_str());
            }
            ++ch;
          }
          QVERIFY2(jump_w <= jump_o + 1e-3,  // degrees: far above the rounding of 9 digits
                   qPrintable(QString("%1: %2's rotation jumps %3 written, %4 in the file")
                                  .arg(path.c_str(), joint.name.c_str()).arg(jump_w).arg(jump_o)));
        }
        QCOMPARE(ch, original[0].size());
      }
    }
  }

  // The standard form (standard_bvh_clip): position channels on the root only, three rotation
  // channels elsewhere, a T-pose rest pose, End Sites of real length; every frame's world
  // joint positions those of the capture, read back from the written text.
  void standardFormKeepsEveryWorldPosition() {
    SYNERGY_REQUIRE_SHARED_DATA();
    for (const auto& path : test::bandai_clips("dataset-1_walk_")) {
      const Clip a = read_bvh(path);
      // The standing pose: every joint's mean rotation over the clip (a model's reference).
      StandardBvhOptions o;
      o.scale = 0.01;  // cm to m
      for (int j = 0; j < a.joint_count(); ++j) {
        std::vector<Eigen::Quaterniond> track;
        for (int f = 0; f < a.frame_count(); ++f) track.push_back(a.rotation(f, j));
        o.standing.push_back(quat_mean(track));
      }
      const Clip s = standard_bvh_clip(a, o);
      const Clip b = parse_bvh(format_bvh(s), "standard.bvh");
      // joint_Root (static, one child) is left out; Hips is the root.
      QCOMPARE(b.joint_count(), a.joint_count() - 1);
      QCOMPARE(b.skeleton.joints[0].name, std::string("Hips"));
      QVERIFY(b.skeleton.joints[0].offset.isZero());
      QCOMPARE(static_cast<int>(b.skeleton.joints[0].channels.size()), 6);
      for (int j = 1; j < b.joint_count(); ++j) {
        QCOMPARE(static_cast<int>(b.skeleton.joints[j].channels.size()), 3);
        for (Channel c : b.skeleton.joints[j].channels) QVERIFY(is_rotation(c));
        const auto& end = b.skeleton.joints[j].end_site;
        if (end) QVERIFY2(end->norm() > 0.02, b.skeleton.joints[j].name.c_str());  // 2 cm at least
      }
      double worst = 0;
      Pose pa, pb;
      for (int f = 0; f < a.frame_count(); ++f) {
        forward_kinematics(a, f, pa);
        forward_kinematics(b, f, pb);
        for (int j = 1; j < a.joint_count(); ++j)
          worst = std::max(worst, (pb.positions[j - 1] - 0.01 * pa.positions[j]).norm());
      }
      qInfo("%s: world joint positions within %.2g m of the capture's", path.c_str(), worst);
      // 1e-6 m: the text's 9 significant digits of angles (1e-8 rad) over chains of a metre or
      // two, and of positions of a few metres.
      QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
      // The rest pose: spine up, legs down, arms out (left along +X), each to 1e-9 of a unit
      // vector (the rounding of the rotations); the figure faces +Z (toes ahead of the ankles).
      const auto dir = [&](const char* name) {
        return b.skeleton.joints[b.skeleton.find(name)].offset.normalized().eval();
      };
      const Eigen::Vector3d up(0, 1, 0), left(1, 0, 0);
      for (const char* n : {"Chest", "Neck", "Head"}) QVERIFY2((dir(n) - up).norm() < 1e-9, n);
      for (const char* n : {"LowerLeg_L", "Foot_L", "LowerLeg_R", "Foot_R"}) QVERIFY2((dir(n) + up).norm() < 1e-9, n);
      for (const char* n : {"UpperArm_L", "LowerArm_L", "Hand_L"}) QVERIFY2((dir(n) - left).norm() < 1e-9, n);
      for (const char* n : {"UpperArm_R", "LowerArm_R", "Hand_R"}) QVERIFY2((dir(n) + left).norm() < 1e-9, n);
      QVERIFY(dir("Toes_L").z() > 0.2 && dir("Toes_R").z() > 0.2);
    }
  }

  // The same on another skeleton (the shared ASF/AMC walk, NaturalMotion's: a root with three
  // children, so no joint is left out; dummy bones): every world position kept, the neck
  // straight up in the rest pose, one channel set per joint as the standard form has it.
  void standardFormOfAnAsfAmcClip() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Clip a = load_clip(std::string(SYNERGY_SHARED_DATA_DIR) + "/asf-amc/walking.amc");
    StandardBvhOptions o;
    o.scale = 1;  // the reader's units are metres already (ASF length 0.01; hip height 0.90)
    const Clip b = parse_bvh(format_bvh(standard_bvh_clip(a, o)), "standard.bvh");
    QCOMPARE(b.joint_count(), a.joint_count());
    QCOMPARE(static_cast<int>(b.skeleton.joints[0].channels.size()), 6);
    for (int j = 1; j < b.joint_count(); ++j) QCOMPARE(static_cast<int>(b.skeleton.joints[j].channels.size()), 3);
    double worst = 0;
    Pose pa, pb;
    for (int f = 0; f < a.frame_count(); ++f) {
      forward_kinematics(a, f, pa);
      forward_kinematics(b, f, pb);
      for (int j = 0; j < a.joint_count(); ++j) worst = std::max(worst, (pb.positions[j] - o.scale * pa.positions[j]).norm());
    }
    qInfo("walking.amc: world joint positions within %.2g m of the capture's", worst);
    QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));  // as standardFormKeepsEveryWorldPosition
    const int neck = b.skeleton.find("UpperNeckJoint");
    QVERIFY(neck > 0);
    QVERIFY((b.skeleton.joints[neck].offset.normalized() - Eigen::Vector3d::UnitY()).norm() < 1e-9);
    const auto dir = [&](const char* name) {
      return b.skeleton.joints[b.skeleton.find(name)].offset.normalized().eval();
    };
    QVERIFY((dir("LeftElbowJoint") - Eigen::Vector3d::UnitX()).norm() < 1e-9);
    QVERIFY((dir("RightElbowJoint") + Eigen::Vector3d::UnitX()).norm() < 1e-9);
    QVERIFY((dir("LeftKneeJoint") + Eigen::Vector3d::UnitY()).norm() < 1e-9);
    QVERIFY((dir("RightAnkleJoint") + Eigen::Vector3d::UnitY()).norm() < 1e-9);
    // The hips stay apart: the bones from the root to the hips (under the "_dum" joints that sit
    // on the root) keep their sideways direction, the left hip at +X, the right at -X; and the
    // foot below the ankle is not straightened down (its bone keeps a forward part).
    Pose rest;
    Clip still = b;
    for (int j = 0; j < still.joint_count(); ++j) still.rotation(0, j) = Eigen::Quaterniond::Identity();
    forward_kinematics(still, 0, rest);
    const double left = rest.positions[b.skeleton.find("LeftHipJoint")].x() - rest.positions[0].x();
    const double right = rest.positions[b.skeleton.find("RightHipJoint")].x() - rest.positions[0].x();
    qInfo("T-pose hips at x %+.3f (left) and %+.3f m (right) of the root", left, right);
    QVERIFY(left > 0.05 && right < -0.05);
    QVERIFY(std::abs(dir("LeftMidFootJoint").z()) > 0.3);
  }

  void forwardKinematicsKeepsBoneLengths() {
    SYNERGY_REQUIRE_SHARED_DATA();
    for (const auto& path : test::bandai_clips("dataset-1_walk_normal")) {
      const Clip c = read_bvh(path);
      const auto pos = joint_positions(c);
      const int n = c.joint_count();
      const int pelvis = find_pelvis(c);
      QCOMPARE(c.skeleton.joints[pelvis].name, std::string("Hips"));
      for (int j = 1; j < n; ++j) {
        if (j == pelvis) continue;  // its position channels carry the walk
        const int p = c.skeleton.joints[j].parent;
        const double l0 = (pos[j] - pos[p]).norm();
        for (int f = 1; f < c.frame_count(); ++f) {
          const double l = (pos[static_cast<size_t>(f) * n + j] - pos[static_cast<size_t>(f) * n + p]).norm();
          QVERIFY2(std::abs(l - l0) < 1e-3, c.skeleton.joints[j].name.c_str());
        }
      }
      // The walk travels: the hips move more than a metre (units are cm).
      const int hips = c.skeleton.find("Hips");
      QVERIFY(hips >= 0);
      const auto& first = pos[hips];
      const auto& last = pos[static_cast<size_t>(c.frame_count() - 1) * n + hips];
      QVERIFY((last - first).norm() > 100);
    }
  }

  void writeIsAtomicAndReadable() {
    const QTemporaryDir temp;  // unique per run: checkouts running this test at once do not meet
    QVERIFY(temp.isValid());
    const std::string dir = temp.path().toStdString();
    const std::string path = dir + "/out.bvh";
    const Clip a = parse_bvh(kSmall, "small.bvh");
    write_bvh(a, path);
    const Clip b = read_bvh(path);
    QCOMPARE(b.frame_count(), 2);
    // Writing into a missing directory fails with the path named and leaves nothing behind.
    bool threw = false;
    try {
      write_bvh(a, dir + "/missing/out.bvh");
    } catch (const std::runtime_error& e) {
      threw = true;
      QVERIFY(std::string(e.what()).find("missing/out.bvh") != std::string::npos);
    }
    QVERIFY(threw);
    QCOMPARE(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  }

  void badFilesGiveTheirMessage_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("message");
    const std::pair<const char*, const char*> cases[] = {
        {"empty.bvh", "empty.bvh:1: empty file"},
        {"truncated_hierarchy.bvh", ":12: unbalanced braces: joint 'Head' is not closed"},
        {"no_motion.bvh", ":21: no MOTION section"},
        {"short_row.bvh", ":25: frame 2 has 11 values, expected 12"},
        {"long_row.bvh", ":25: frame 2 has 13 values, expected 12"},
        {"nan_value.bvh", ":25: frame 2 value 5 'nan' is not a finite number"},
        {"inf_value.bvh", ":25: frame 2 value 6 'inf' is not a finite number"},
        {"letters_in_number.bvh", ":25: frame 2 value 7 '1.5abc' is not a finite number"},
        {"huge_value.bvh", ":25: frame 2 value 7 '1e400' is not a finite number"},
        {"negative_frames.bvh", ":22: negative frame count -5"},
        {"absurd_frames.bvh", ":22: frame count 2000000000 exceeds the limit of 10000000"},
        {"frames_exceed_data.bvh", ":22: Frames: 5000000 with 12 channels needs more data"},
        {"missing_rows.bvh", ":27: file ends after 3 of the 5 frames declared"},
        {"extra_rows.bvh", ":26: more data rows than the 2 frames declared"},
        {"unbalanced_braces.bvh", ":21: unbalanced braces: '}' after the ROOT joint was closed"},
        {"duplicate_joint.bvh", ":10: duplicate joint name 'Spine'"},
        {"zero_frame_time.bvh", ":23: frame time must be positive, found 0"},
        {"unknown_channel.bvh", ":9: unknown channel 'Wrotation' in joint 'Spine'"},
        {"channel_count_mismatch.bvh", ":9: CHANNELS 6 lists only 3 channel names in joint 'Spine'"},
        {"bad_offset.bvh", ":8: expected OFFSET value, found 'abc'"},
        {"not_bvh.bvh", ":1: expected 'HIERARCHY' at the start of a BVH file, found 'This'"},
        {"crlf_short_row.bvh", ":25: frame 2 has 9 values, expected 12"},
        {"unclosed_end_site.bvh", ":20: unbalanced braces: joint 'Hips' is not closed"},
        {"two_roots.bvh", ":21: more than one ROOT"},
        {"binary_garbage.bvh", ":2: binary data (control byte 0x00)"},
        {"invalid_utf8_name.bvh", ":10: joint name is not valid UTF-8"},
        {"deep_nesting.bvh", "joints nested deeper than 256 levels"},
    };
    for (const auto& [file, message] : cases) QTest::newRow(file) << file << message;
  }

  void badFilesGiveTheirMessage() {
    QFETCH(QString, file);
    QFETCH(QString, message);
    const std::string path = test::test_data_dir() + "/bad/" + file.toStdString();
    try {
      read_bvh(path);
      QFAIL("no error");
    } catch (const MocapError& e) {
      const std::string what = e.what();
      QVERIFY2(what.rfind(path, 0) == 0, what.c_str());  // names the file first
      QVERIFY2(what.find(message.toStdString()) != std::string::npos, what.c_str());
    }
  }

  void everyBadFixtureIsCovered() {
    // A fixture added to tests/data/bad without an expected message fails here.
    int bvh = 0;
    for (const auto& e : std::filesystem::directory_iterator(test::test_data_dir() + "/bad"))
      if (e.path().extension() == ".bvh") ++bvh;
    QCOMPARE(bvh, 27);
  }

  void missingAndDirectoryPaths() {
    try {
      read_bvh("/nonexistent/walk.bvh");
      QFAIL("no error");
    } catch (const MocapError& e) {
      QVERIFY(std::string(e.what()).find("/nonexistent/walk.bvh: cannot open") == 0);
    }
    try {
      read_bvh(test::test_data_dir());
      QFAIL("no error");
    } catch (const MocapError& e) {
      QVERIFY(std::string(e.what()).find("is a directory") != std::string::npos);
    }
    // A named pipe nobody writes to: refused at once, not waited on (open() on a FIFO would
    // block every loader).
    QTemporaryDir dir;
    const std::string fifo = dir.filePath("pipe.bvh").toStdString();
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    try {
      read_bvh(fifo);
      QFAIL("no error");
    } catch (const MocapError& e) {
      QCOMPARE(std::string(e.what()), fifo + ": is not a regular file");
    }
    try {
      read_bvh("/dev/zero");  // endless: refused, not read
      QFAIL("no error");
    } catch (const MocapError& e) {
      QCOMPARE(std::string(e.what()), std::string("/dev/zero: is not a regular file"));
    }
  }
};

QTEST_GUILESS_MAIN(TestBvh)
#include "test_bvh.moc"
