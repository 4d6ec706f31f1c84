// Learning from files: unusable clips skipped (or an error with strict), the gait cycles of every
// clip, and new styles fitted onto a learned model's sources and delays (learn_onto).
#include <QtTest>
#include <string>
#include <vector>

#include "mocap/error.h"
#include "synergy/learn.h"
#include "synergy/trials.h"
#include "synthesis/synthesis.h"
#include "test_support.h"
#include "util/error.h"
#include "util/file_io.h"

using namespace synergy;

namespace {

std::string bandai(const std::string& name) {
  return test::bandai_dir() + "/" + name + ".bvh";
}

// The README's clip with one step and no complete cycle.
std::string one_step() {
  return bandai("dataset-1_walk-back_normal_001");
}

// Cheap fits: the tests are about which clips are used, not about the optimum.
LearnOptions quick(int sources = 2) {
  LearnOptions o;
  o.parameters.sources = sources;
  o.parameters.restarts = 1;
  o.baseline_components = 2;
  return o;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

class TestLearn : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void rejectionKindsDropTheFigures() {
    QCOMPARE(rejection_kind("slower than the other cycles (a start or a stop)"),
             std::string("too slow"));
    QCOMPARE(rejection_kind("period 1.433333 s far from the median 0.966667 s"),
             std::string("period far from the median"));
    QCOMPARE(rejection_kind("period 3.100000 s outside 0.400000-3.000000 s"),
             std::string("period out of range"));
    QCOMPARE(rejection_kind("the other foot touched down 2 times instead of once"),
             std::string("other foot touched down 2 times"));
    QCOMPARE(rejection_kind("something new"), std::string("something new"));
    ClipUse c;
    c.cycles_found = 6;
    c.cycles_accepted = 4;
    c.rejected = {{"too slow", 1}, {"period far from the median", 1}};
    QCOMPARE(cycles_summary(c),
             std::string("4 of 6 accepted; 1 too slow, 1 period far from the median"));
    c.skipped_because = "why";
    QCOMPARE(cycles_summary(c), std::string("skipped: why"));
  }

  void unusableClipIsSkippedAndNamed() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const std::vector<std::string> files{one_step(), bandai("dataset-1_walk_normal_001"),
                                         bandai("dataset-1_walk-back_sad_001")};
    const LearnResult r = learn_from_files(files, quick());
    QCOMPARE(r.clips.size(), size_t(3));
    QCOMPARE(r.clips[0].path, files[0]);
    QVERIFY(!r.clips[0].used());
    QCOMPARE(r.clips[0].cycles_found, 0);
    QCOMPARE(r.clips[0].skipped_because,
             std::string("no accepted gait cycle to learn from (no complete cycle: 1 touch-down(s) "
                         "of the left foot)"));
    for (size_t k = 1; k < 3; ++k) {
      const ClipUse& c = r.clips[k];
      QVERIFY(c.used());
      QVERIFY(c.cycles_accepted > 0 && c.cycles_accepted <= c.cycles_found);
      int rejected = 0;
      for (const auto& [kind, n] : c.rejected) rejected += n;
      QCOMPARE(rejected, c.cycles_found - c.cycles_accepted);  // every rejection counted once
      qInfo("%s: %s", file_name_of(c.path).c_str(), cycles_summary(c).c_str());
    }
    // The model is learnt from the two others, and its provenance names only them.
    QCOMPARE(r.model.styles.size(), size_t(2));
    QCOMPARE(r.model.styles[0].name, std::string("normal"));
    QCOMPARE(r.model.styles[1].name, std::string("back-sad"));
    QCOMPARE(r.model.inputs.size(), size_t(2));
    QCOMPARE(r.model.inputs[0].name, std::string("dataset-1_walk_normal_001.bvh"));
    QCOMPARE(r.model.inputs[1].name, std::string("dataset-1_walk-back_sad_001.bvh"));
  }

  void strictMakesTheUnusableClipAnError() {
    SYNERGY_REQUIRE_SHARED_DATA();
    LearnOptions o = quick();
    o.strict = true;
    const std::vector<std::string> files{bandai("dataset-1_walk_normal_001"), one_step()};
    QCOMPARE(what_of([&] { learn_from_files(files, o); }),
             one_step() + ": no accepted gait cycle to learn from");
    QVERIFY_THROWS_EXCEPTION(AnalysisError, learn_model(files, o));
  }

  void noUsableClipIsAnErrorNamingThem() {
    SYNERGY_REQUIRE_SHARED_DATA();
    QCOMPARE(what_of([&] { learn_from_files({one_step()}, quick()); }),
             "no clip to learn from: " + one_step() +
                 ": no accepted gait cycle to learn from (no complete cycle: 1 touch-down(s) of "
                 "the left foot)");
  }

  void ontoFitsNewStylesOnTheModelsSourcesAndDelays() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const std::string sad = bandai("dataset-1_walk_sad_001"),
                      left = bandai("dataset-1_walk-left_normal_001");
    const Model m = learn_model(
        {bandai("dataset-1_walk_normal_001"), sad, bandai("dataset-1_walk_happy_001")}, quick(3));
    // The sad clip again, under another label, and a sideways walk.
    LearnOptions o;
    o.labels = {"sad-again", ""};
    const OntoResult r = learn_onto(m, {sad, left}, o, false);
    QCOMPARE(r.styles, (std::vector<std::string>{"sad-again", "left"}));
    QVERIFY(r.replaced.empty());
    const Model& n = r.model;
    QCOMPARE(n.styles.size(), size_t(5));
    QVERIFY(n.sources == m.sources && n.delays == m.delays &&
            n.reference_rotations == m.reference_rotations);
    QCOMPARE(n.vaf, m.vaf);
    for (size_t s = 0; s < m.styles.size(); ++s)
      QVERIFY(n.styles[s].weights == m.styles[s].weights);
    // Provenance: the sideways file is new, the sad one was there already (same name and bytes).
    QCOMPARE(n.inputs.size(), m.inputs.size() + 1);
    QCOMPARE(n.inputs.back().name, std::string("dataset-1_walk-left_normal_001.bvh"));

    // Against the model's reference rotations the sad clip gives the sad style's means and
    // measured fields exactly (the same cycles as when it was learnt); the clip's own mean
    // rotations as reference would give means of about zero instead.
    const StyleModel &was = m.styles[static_cast<size_t>(m.find_style("sad"))],
                     &again = n.styles[static_cast<size_t>(n.find_style("sad-again"))];
    QVERIFY((again.means - was.means).cwiseAbs().maxCoeff() < 1e-12);  // rounding of the same sums
    QVERIFY(was.means.cwiseAbs().maxCoeff() > 0.1);  // radians: a posture, not zero
    QCOMPARE(again.frequency_hz, was.frequency_hz);
    QCOMPARE(again.speed, was.speed);
    QCOMPARE(again.turn_deg_per_cycle, was.turn_deg_per_cycle);
    QCOMPARE(again.hip_height, was.hip_height);
    QCOMPARE(again.files, (std::vector<std::string>{"dataset-1_walk_sad_001.bvh"}));
    // Least squares over the weights with sources and delays held cannot explain the clip less
    // than the weights the demixing gave it (beyond rounding).
    QVERIFY2(again.vaf >= was.vaf - 1e-12,
             qPrintable(QString("%1 < %2").arg(again.vaf).arg(was.vaf)));
    qInfo("sad: learnt VAF %.4f, fitted onto the sources %.4f; left (sideways) %.4f", was.vaf,
          again.vaf, n.styles.back().vaf);

    // The same fit as fit_style_onto's (core/synthesis: with an intercept per signal), which
    // the Data tab's preview shows; the sources are mean-free, so the two agree to rounding.
    LearnOptions lo;
    lo.labels = {"left"};
    lo.left_foot = m.skeleton.joints[static_cast<size_t>(m.feet.left)].name;
    lo.right_foot = m.skeleton.joints[static_cast<size_t>(m.feet.right)].name;
    const TrialSet set = build_trials(load_clips({left}, lo), &m.reference_rotations);
    const StyleFit f = fit_style_onto(m, set.trials[0].cycle);
    const StyleModel& l = n.styles.back();
    QVERIFY((f.weights - l.weights).cwiseAbs().maxCoeff() < 1e-9);  // two QR solves of one problem
    QVERIFY((f.means - l.means).cwiseAbs().maxCoeff() < 1e-9);
    QVERIFY(std::abs(f.vaf - l.vaf) < 1e-9);
  }

  void ontoStyleOfTheSameName() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const std::string normal = bandai("dataset-1_walk_normal_001");
    const Model m = learn_model({normal, bandai("dataset-1_walk_sad_001")}, quick());
    const std::string other = bandai("dataset-2_walk_normal_001");
    QCOMPARE(what_of([&] { learn_onto(m, {other}, {}, false); }),
             std::string("style \"normal\" is already in the model (learned from "
                         "dataset-1_walk_normal_001.bvh): give "
                         "the new clips another label, or replace it"));
    QVERIFY_THROWS_EXCEPTION(StyleExistsError, learn_onto(m, {other}, {}, false));
    const OntoResult r = learn_onto(m, {other}, {}, true);
    QCOMPARE(r.replaced, (std::vector<std::string>{"normal"}));
    QCOMPARE(r.model.styles.size(), m.styles.size());
    QCOMPARE(r.model.styles[0].files, (std::vector<std::string>{"dataset-2_walk_normal_001.bvh"}));
  }

  void ontoSkipsAndRefusesAsLearnDoes() {
    SYNERGY_REQUIRE_SHARED_DATA();
    const Model m = learn_model(
        {bandai("dataset-1_walk_normal_001"), bandai("dataset-1_walk_sad_001")}, quick());
    // The one-step clip (whose rotating joints differ too) is skipped before anything else.
    const OntoResult r =
        learn_onto(m, {one_step(), bandai("dataset-1_walk-back_sad_001")}, {}, false);
    QCOMPARE(r.styles, (std::vector<std::string>{"back-sad"}));
    QVERIFY(!r.clips[0].used());
    // Progress before every file; false cancels before the next is read.
    std::vector<double> seen;
    auto stop_at_second = [&](double f) {
      seen.push_back(f);
      return seen.size() < 2;
    };
    QVERIFY_THROWS_EXCEPTION(Cancelled, learn_onto(m, {one_step(), bandai("dataset-1_walk-back_sad_001")}, {}, false,
                                                   stop_at_second));
    QCOMPARE(seen.size(), size_t(2));
    QCOMPARE(seen[0], 0.0);
    QCOMPARE(seen[1], 0.45);  // half the files, in the first 0.9 of the work
    LearnOptions strict;
    strict.strict = true;
    QCOMPARE(what_of([&] { learn_onto(m, {one_step()}, strict, false); }),
             one_step() + ": no accepted gait cycle to learn from");
    const std::string amc = test::shared_data_dir() + "/asf-amc/walking.amc";
    if (!QFile::exists(QString::fromStdString(amc)))
      QSKIP("shared ASF/AMC capture not found beside the project");
    QCOMPARE(what_of([&] { learn_onto(m, {amc}, {}, false); }),
             amc + ": skeleton has 34 joints, the model's 22");
    // The same skeleton with another up axis, or in another length unit, is refused too.
    Model z_up = m;
    z_up.up_axis = 2;
    const std::string sad = bandai("dataset-1_walk-back_sad_001");
    QCOMPARE(what_of([&] { learn_onto(z_up, {sad}, {}, false); }), sad + ": up axis is Y, the model's Z");
    Model metres = m;
    metres.hip_height /= 100;
    const std::string unit = what_of([&] { learn_onto(metres, {sad}, {}, false); });
    QVERIFY2(unit.rfind(sad + ": hip height ", 0) == 0 && unit.find("(another length unit?)") != std::string::npos,
             unit.c_str());
  }
};

QTEST_GUILESS_MAIN(TestLearn)
#include "test_learn.moc"
