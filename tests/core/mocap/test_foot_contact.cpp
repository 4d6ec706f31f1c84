// Stance from the foot's own state and foot skate (mocap/foot_contact.h): on hand-made tracks,
// and on a real walk made to slide by a drift added to its pelvis in memory.
#include <QtTest>
#include <cmath>
#include <numbers>

#include "mocap/analysis.h"
#include "mocap/bvh.h"
#include "mocap/foot_contact.h"
#include "test_support.h"

using namespace synergy;

namespace {

// A foot of one point, Y up, from per-frame heights and forward positions (units).
FootTrack track(const std::vector<double>& height, const std::vector<double>& forward) {
  FootTrack t;
  t.points = 1;
  for (size_t f = 0; f < height.size(); ++f) t.positions.emplace_back(0, height[f], forward[f]);
  return t;
}

// The normal walk of dataset 1 (centimetres, Y up, walking along +Z).
Clip normal_walk() {
  return read_bvh(test::bandai_dir() + "/dataset-1_walk_normal_001.bvh");
}

// The walk with the pelvis (and so the whole figure, the feet in stance too) drifting sideways
// (+X) at `cm_s`.
Clip with_drift(Clip c, double cm_s) {
  const int hips = c.skeleton.find("Hips");
  for (int f = 0; f < c.frame_count(); ++f) c.translation(f, hips).x() += cm_s * f * c.frame_time_s;
  return c;
}

// The clip scaled by `k` in every length (offsets, End Sites, translations).
Clip scaled(Clip c, double k) {
  for (Joint& j : c.skeleton.joints) {
    j.offset *= k;
    if (j.end_site) *j.end_site *= k;
  }
  for (Eigen::Vector3d& t : c.translations) t *= k;
  return c;
}

}  // namespace

class TestFootContact : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void slidingFootIsInStanceAndItsSlideMeasured() {
    // 2 s at 100 Hz, hip height 1 m: the left foot rests on the floor (height 0) for 1 s, then
    // swings (up to 0.2 m and back, every 0.5 s), sliding forward at 0.5 m/s all along; the
    // right one stands still.
    const int n = 200;
    const double dt = 0.01;
    std::vector<double> hl(n), zl(n), hr(n, 0.0), zr(n, 0.0);
    for (int f = 0; f < n; ++f) {
      const double t = f * dt;
      zl[f] = 0.5 * t;
      hl[f] = t < 1 ? 0 : 0.1 * (1 - std::cos(2 * std::numbers::pi * (t - 1) / 0.5));
    }
    // The pelvis walks forward at 1 m/s: the sliding foot moves backward relative to it.
    std::vector<Eigen::Vector3d> pelvis;
    for (int f = 0; f < n; ++f) pelvis.emplace_back(0, 1, 1.0 * f * dt);
    const FootSkate s = measure_foot_skate(track(hl, zl), track(hr, zr), pelvis, 1.0, 1, dt);
    // The slide does not take the foot out of stance: all of the first second is stance.
    for (int f = 0; f < 100; ++f) QVERIFY2(s.stance[0][f], qPrintable(QString::number(f)));
    QCOMPARE(s.stance_fraction[1], 1.0);
    // In the swings it rises and sinks faster than 0.3 hip heights/s but for an instant at the
    // top and at the bottom (shorter than 0.15 s, or above the floor band): no stance there.
    for (int f = 110; f < n; ++f) QVERIFY2(!s.stance[0][f], qPrintable(QString::number(f)));
    // Skate: 0.5 m/s over the left foot's stance steps, 0 over the right's (hip height 1 unit:
    // metres), exact but for rounding.
    int left_steps = 0;
    for (int f = 1; f < n; ++f) left_steps += s.stance[0][f] && s.stance[0][f - 1];
    QCOMPARE(s.stance_steps, left_steps + (n - 1));
    QVERIFY(s.skate_cm_s.has_value());
    QVERIFY(std::abs(*s.skate_cm_s - 50.0 * left_steps / s.stance_steps) < 1e-9);
    QVERIFY(s.reason.empty());
    // A foot skimming the floor faster than the pelvis walks (1.5 m/s) swings forward relative
    // to it: no stance, however flat its path. Without a pelvis track nothing tells it apart.
    std::vector<double> skim(n);
    for (int f = 0; f < n; ++f) skim[f] = 1.5 * f * dt;
    const FootSkate skimming =
        measure_foot_skate(track(hr, skim), track(hr, zr), pelvis, 1.0, 1, dt);
    QCOMPARE(skimming.stance_fraction[0], 0.0);
    QCOMPARE(skimming.stance_fraction[1], 1.0);
    QCOMPARE(measure_foot_skate(track(hr, skim), track(hr, zr), {}, 1.0, 1, dt).stance_fraction[0],
             1.0);
  }

  void shortGapsFilledShortRunsDroppedLiftedFootCapped() {
    // 3 s at 120 Hz, hip height 1. The left foot: on the floor for 1 s but for a blip of one
    // frame 0.03 high (rising and sinking through it: 3 frames, 0.025 s < 0.06 s: filled); then
    // held 0.5 up, but for a touch of 10 frames (8 of them at rest: 0.067 s < 0.15 s: dropped).
    // Held still up there it rests on a "floor" of its own at 0.5, but never above the other
    // foot's (0, standing) + the band: not in stance.
    const int n = 360;
    const double dt = 1.0 / 120;
    std::vector<double> h(n, 0.0), zero(n, 0.0);
    h[40] = 0.03;
    for (int f = 120; f < n; ++f) h[f] = f >= 240 && f < 250 ? 0 : 0.5;
    const FootSkate s = measure_foot_skate(track(h, zero), track(zero, zero), {}, 1.0, 1, dt);
    for (int f = 0; f < 119; ++f) QVERIFY2(s.stance[0][f], qPrintable(QString::number(f)));
    for (int f = 121; f < n; ++f) QVERIFY2(!s.stance[0][f], qPrintable(QString::number(f)));
  }

  void noStanceOrNoScaleIsNotZero() {
    // A foot that never rests (always moving up at 1 hip height/s) has no stance; the figure has
    // no skate, not a skate of 0.
    const double dt = 0.01;
    std::vector<double> h(300), z(300, 0.0);
    for (int f = 0; f < 300; ++f) h[f] = f * dt;  // rising at 1 hip height per second
    const FootSkate rising = measure_foot_skate(track(h, z), track(h, z), {}, 1.0, 1, dt);
    QVERIFY(!rising.skate_units_s && !rising.skate_cm_s);
    QCOMPARE(rising.stance_steps, 0);
    QCOMPARE(rising.reason,
             std::string("no stance: neither foot's lowest point rests within 0.02 hip heights "
                         "(0.02 units) of its floor for 0.15 s"));
    // Standing still with a hip height of 3 units: no common unit makes that 0.6-1.3 m. The
    // skate is known in units/s (0), not in cm/s.
    std::vector<double> flat(100, 0.0);
    const FootSkate unscaled =
        measure_foot_skate(track(flat, flat), track(flat, flat), {}, 3, 1, dt);
    QVERIFY(unscaled.skate_units_s.has_value());
    QCOMPARE(*unscaled.skate_units_s, 0.0);
    QVERIFY(!unscaled.skate_cm_s);
    QCOMPARE(unscaled.reason,
             std::string("no unit scale: a hip height of 3 units is 0.6-1.3 m in none of m, dm, "
                         "cm, mm, inches, 0.45 inches"));
    const FootSkate no_hip = measure_foot_skate(track(flat, flat), track(flat, flat), {}, 0, 1, dt);
    QVERIFY(!no_hip.skate_units_s);
    QCOMPARE(no_hip.reason,
             std::string("no hip height to scale the contact thresholds by (found 0)"));
    // Tracks of different lengths are a caller's error.
    std::vector<double> shorter(99, 0.0);
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        measure_foot_skate(track(flat, flat), track(shorter, shorter), {}, 1, 1, dt));
    QVERIFY_THROWS_EXCEPTION(
        std::invalid_argument,
        measure_foot_skate(track(flat, flat), track(flat, flat),
                           std::vector<Eigen::Vector3d>(1, Eigen::Vector3d(0, 1, 0)), 1, 1, dt));
  }

  void slidingWalksReadBackTheirDrift_data() {
    QTest::addColumn<double>("drift_cm_s");
    QTest::newRow("20 cm/s") << 20.0;
    QTest::newRow("80 cm/s") << 80.0;
    QTest::newRow("150 cm/s") << 150.0;
  }

  void slidingWalksReadBackTheirDrift() {
    SYNERGY_REQUIRE_SHARED_DATA();
    QFETCH(double, drift_cm_s);
    const Clip clip = normal_walk();
    const ClipAnalysis own = analyse_clip(clip), slid = analyse_clip(with_drift(clip, drift_cm_s));
    QVERIFY(own.foot_skate.skate_cm_s && slid.foot_skate.skate_cm_s);
    const double own_skate = *own.foot_skate.skate_cm_s, skate = *slid.foot_skate.skate_cm_s;
    qInfo(
        "drift %.0f cm/s: skate %.2f cm/s (the clip's own %.2f); contact left %.0f %%, right %.0f "
        "%%; "
        "%d cycles accepted, period %.3f s (own %d, %.3f s), cut from the %s",
        drift_cm_s, skate, own_skate, 100 * slid.contact_fraction_left,
        100 * slid.contact_fraction_right, slid.accepted_cycles(), slid.period_mean_s,
        own.accepted_cycles(), own.period_mean_s,
        slid.cycles_from_stance ? "stance" : "ankle's contacts");
    // The rule sees no horizontal motion: the same stance frames with the drift as without.
    QVERIFY(slid.foot_skate.stance == own.foot_skate.stance);
    // The target: the drift within 10 %, plus the clip's own skate (on the same frames
    // the drift adds to the feet's own slide vectorially, so it is off by at most that).
    QVERIFY2(std::abs(skate - drift_cm_s) <= 0.1 * drift_cm_s + own_skate,
             qPrintable(QString("%1 cm/s for a drift of %2").arg(skate).arg(drift_cm_s)));
    // Still cut into the gait cycles the clip has, at its period.
    QVERIFY2(slid.accepted_cycles() >= own.accepted_cycles() - 1,
             qPrintable(QString::number(slid.accepted_cycles())));
    QVERIFY(std::abs(slid.period_mean_s - own.period_mean_s) < 0.05 * own.period_mean_s);
  }

  void straightWalksKeepTheirTouchdowns() {
    SYNERGY_REQUIRE_SHARED_DATA();
    // The bundled model was learnt from the cycles between the ankle's touch-downs; every clip
    // that has such cycles keeps them (the stance cuts only where they are none). Every walk of
    // dataset 1 has them, and its feet rest a plausible part of the time and barely slide.
    for (const auto& path : test::bandai_clips("dataset-1_walk_")) {
      const ClipAnalysis a = analyse_clip(read_bvh(path));
      QVERIFY2(!a.cycles_from_stance, path.c_str());
      QVERIFY2(a.foot_skate.skate_cm_s, path.c_str());
      qInfo("%s: contact left %.0f %%, right %.0f %%, skate %.2f cm/s",
            path.c_str() + test::bandai_dir().size() + 1, 100 * a.contact_fraction_left,
            100 * a.contact_fraction_right, *a.foot_skate.skate_cm_s);
    }
  }

  void noContactOrNoUnitScaleOnAClip() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Clip clip = normal_walk();
    const ClipAnalysis own = analyse_clip(clip);
    // The figure sinking through the floor at 2 hip heights per second, faster than a foot ever
    // rises relative to the pelvis in this walk (about 1 hip height/s at most), so no foot ever
    // rests. (Sinking, not rising: the clip's static joint_Root stays at the floor, and the hip
    // height is measured down to the lowest joint, so a rising figure would raise it with the
    // thresholds.)
    Clip sinking = clip;
    const int hips = sinking.skeleton.find("Hips");
    for (int f = 0; f < sinking.frame_count(); ++f)
      sinking.translation(f, hips).y() -= 2 * own.hip_height * f * clip.frame_time_s;
    const ClipAnalysis r = analyse_clip(sinking);
    QVERIFY(!r.foot_skate.skate_cm_s);
    QCOMPARE(r.contact_fraction_left, 0.0);
    QVERIFY2(r.foot_skate.reason.rfind("no stance:", 0) == 0, r.foot_skate.reason.c_str());
    // Scaled to a hip height of about 3.6 units (no common unit): the same stance (every
    // threshold is in hip heights), the skate in units/s scaled, no cm/s, and the reason.
    const ClipAnalysis s = analyse_clip(scaled(clip, 0.04));
    QVERIFY(s.foot_skate.stance == own.foot_skate.stance);
    QVERIFY(!s.foot_skate.skate_cm_s);
    QVERIFY(s.foot_skate.skate_units_s);
    // Relative: the scaled positions round differently in the last bits only.
    QVERIFY(std::abs(*s.foot_skate.skate_units_s - 0.04 * *own.foot_skate.skate_units_s) <
            1e-9 * *own.foot_skate.skate_units_s);
    QVERIFY2(s.foot_skate.reason.rfind("no unit scale: a hip height of 3.", 0) == 0,
             s.foot_skate.reason.c_str());
  }
};

QTEST_APPLESS_MAIN(TestFootContact)
#include "test_foot_contact.moc"
