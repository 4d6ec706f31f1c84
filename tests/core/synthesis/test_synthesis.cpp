// Oscillators + phase maps + eq. 7 reproduce the model's joint signals; morph end points; poses.
#include <QtTest>
#include <numbers>

#include "mocap/analysis.h"
#include "mocap/kinematics.h"
#include "mocap/load.h"
#include "test_support.h"
#include "synergy/anechoic.h"
#include "synergy/vaf.h"
#include "synthesis/synthesis.h"

using namespace synergy;

namespace {
const Model& bundled() {
  static const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
  return m;
}

}  // namespace

class TestSynthesis : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void perturbedOscillatorsReturnSmoothly_data() {
    // The styles whose joint angles step most, against their capture (feminine, happy) and
    // against their own unperturbed walk after the kick (proud), and two plain ones.
    QTest::addColumn<QString>("style");
    for (const char* name : {"sad", "normal", "happy", "feminine", "proud"})
      QTest::newRow(name) << QString(name);
  }

  void perturbedOscillatorsReturnSmoothly() {
    // Oscillators pushed 30 % off their cycle return to it, and the joint angles stay
    // smooth on the way, at the capture's frame rate. The maps depend on the phase and only a
    // little on the radius within their annulus, so the kick itself makes no jump; returning
    // to the cycle the oscillators run fast for a while, so the joints step a little more than
    // in the unperturbed walk (docs/drive.md has the figures; this test prints them).
    SYNERGY_REQUIRE_SHARED_DATA();
    QFETCH(QString, style);
    const Model& m = bundled();
    const int s = m.find_style(style.toStdString());
    QVERIFY(s >= 0);
    const StyleMix mix = style_mix(m, s);
    const std::vector<PhaseMaps> maps = train_maps(m, mix);
    const Clip clip = load_clip(synergy::test::bandai_dir() + "/dataset-1_walk_" +
                                style.toStdString() + "_001.bvh");
    const Eigen::MatrixXd captured = analyse_clip(clip).signals.values;
    const Eigen::ArrayXd captured_step =
        (captured.bottomRows(captured.rows() - 1) - captured.topRows(captured.rows() - 1)).cwiseAbs().colwise().maxCoeff();
    const int sub = static_cast<int>(std::lround(clip.frame_time_s * 120));  // 120 Hz steps per frame
    const double dt = clip.frame_time_s / sub, period = 1 / m.styles[s].frequency_hz;
    const VdpParams p{2.0, 1.0, mix.omega0};
    const int frames = static_cast<int>(6 * period / clip.frame_time_s), kick = frames / 3;
    const double amplitude = limit_cycle(p).amplitude;
    // A walk of `frames` frames from cycle sample 0, kicked at frame `kick` if asked: each
    // signal's largest frame-to-frame change, the change from the frame before the kick to the
    // kicked one, and the first oscillator's amplitude over the cycle after the walk.
    struct Walk {
      Eigen::ArrayXd largest, across_kick;
      double peak = 0;
    };
    const auto walk = [&](bool kicked) {
      Walk w;
      Triple st;
      for (int j = 0; j < 3; ++j) st[j] = maps[j].cycle_state(0, mix.omega0);
      Eigen::VectorXd x(m.signal_count()), last(m.signal_count());
      Eigen::MatrixXd scratch;
      w.largest = Eigen::ArrayXd::Zero(m.signal_count());
      for (int f = 0; f < frames; ++f) {
        if (kicked && f == kick)
          for (auto& o : st) o = {1.3 * o.y, 1.3 * o.v};  // 30 % off the cycle, radially
        joint_signals(maps, mix, {st.begin(), st.end()}, x, scratch);
        if (f > 0) w.largest = w.largest.max((x - last).cwiseAbs().array());
        if (f == kick) w.across_kick = (x - last).array();
        last = x;
        for (int k = 0; k < sub; ++k) st = step_triple(st, {p, p, p}, 0.5, dt);
      }
      for (int k = 0; k < static_cast<int>(period / dt); ++k) {
        st = step_triple(st, {p, p, p}, 0.5, dt);
        w.peak = std::max(w.peak, std::abs(st[0].y));
      }
      return w;
    };
    const Walk kicked = walk(true), plain = walk(false);
    // How much the kick changes the step across it, relative to each signal's largest step.
    const double kick_jump =
        ((kicked.across_kick - plain.across_kick).abs() / plain.largest).maxCoeff();
    qInfo(
        "%s: amplitude %.4f after the kick (limit cycle %.4f); the kick changes the step across it "
        "by %.3f of the signal's largest; largest step %.4f rad against the capture's %.4f; per "
        "signal at most %.3f times the capture's (unperturbed %.3f) and %.3f times the "
        "unperturbed walk's",
        qPrintable(style), kicked.peak, amplitude, kick_jump, kicked.largest.maxCoeff(),
        captured_step.maxCoeff(), (kicked.largest / captured_step).maxCoeff(),
        (plain.largest / captured_step).maxCoeff(), (kicked.largest / plain.largest).maxCoeff());
    // Back on the cycle: four cycles after the kick the amplitude is the unperturbed walk's
    // within 1e-3 (test_oscillator's bar for a state 30 % off the cycle, five cycles later).
    QVERIFY2(std::abs(kicked.peak / plain.peak - 1) < 1e-3,
             qPrintable(QString("amplitude %1 after the kick, %2 without").arg(kicked.peak).arg(plain.peak)));
    // No jump at the kick: a jump would change the step across it by as much as the signal's
    // largest step; the kick changes it by less than half of that.
    QVERIFY2(kick_jump < 0.5,
             qPrintable(QString::number(kick_jump) + " of a largest step at the kick"));
    // The words over the whole figure: no joint angle steps more in a frame than the
    // largest change between two captured frames of any joint angle.
    QVERIFY2(kicked.largest.maxCoeff() <= captured_step.maxCoeff(),
             qPrintable(QString::number(kicked.largest.maxCoeff()) + " > " +
                        QString::number(captured_step.maxCoeff())));
  }

  void oscillatorsReproduceTheModelsCycle() {
    const Model& m = bundled();
    for (const char* name : {"normal", "sad", "turn-left"}) {
      const int s = m.find_style(name);
      const StyleMix mix = style_mix(m, s);
      const std::vector<PhaseMaps> maps = train_maps(m, mix);
      const double period = 1.0 / m.styles[s].frequency_hz;
      // Start every oscillator at cycle sample 0 (phase 0 of the sources).
      std::vector<OscState> st;
      for (const auto& p : maps) st.push_back(p.cycle_state(0, mix.omega0));
      const int N = m.sample_count(), sub = 24;  // 2400 steps per cycle
      const double dt = period / (N * sub);
      const VdpParams osc{2.0, 1.0, mix.omega0};
      Eigen::MatrixXd synth(N, m.signal_count());
      Eigen::VectorXd row(m.signal_count());
      Eigen::MatrixXd scratch;
      for (int t = 0; t < N; ++t) {
        joint_signals(maps, mix, st, row, scratch);
        synth.row(t) = row.transpose();
        for (int n = 0; n < sub; ++n)
          for (auto& o : st) o = step_vdp(o, osc, dt);
      }
      const Eigen::MatrixXd ref = model_cycle(m, s);
      const double v = vaf({ref}, {synth});
      qInfo("%s: oscillators + maps reproduce the model's cycle with VAF %.4f", name, v);
      // The maps fit every delayed source with an RMS residual below 2 % of its SD
      // (test_phase_map), 4e-4 of its variance: that much may be lost, not more (0.999 is 2.5
      // times it).
      QVERIFY2(v > 0.999, qPrintable(QString("%1: VAF %2 against the model").arg(name).arg(v)));
      // The means come through (they are the style's posture): off by no more than the maps'
      // RMS error, 2 % of a unit-RMS source, times the signal's weights (a mean error is at most
      // the RMS error).
      const Eigen::ArrayXd mean_error = (synth.colwise().mean() - ref.colwise().mean()).cwiseAbs().transpose().array();
      const Eigen::ArrayXd mean_bound = 0.02 * mix.weights.cwiseAbs().rowwise().sum().array();
      QVERIFY2((mean_error <= mean_bound).all(), qPrintable(QString("%1: a mean off by %2").arg(name).arg(mean_error.maxCoeff())));
    }
  }

  void styleFitOntoTheModelsSynergies() {
    // A style's own cycle, fitted on the model's sources and delays, gives back that style's
    // weights and means (to the least-squares solver's rounding: 1e-9 of weights of order 1)
    // and VAF 1; a cycle with another shape is fitted at least as well as by any fixed style's
    // weights (least squares over every weight), and the wrong shape is refused.
    const Model& m = bundled();
    const int s = m.find_style("proud");
    const StyleFit own = fit_style_onto(m, model_cycle(m, s));
    QVERIFY2((own.weights - m.styles[static_cast<size_t>(s)].weights).cwiseAbs().maxCoeff() < 1e-9,
             qPrintable(QString::number((own.weights - m.styles[static_cast<size_t>(s)].weights).cwiseAbs().maxCoeff())));
    QVERIFY((own.means - m.styles[static_cast<size_t>(s)].means).cwiseAbs().maxCoeff() < 1e-9);
    QVERIFY(own.vaf > 1 - 1e-12);
    // A time-reversed cycle is not one the synergies make: its fit explains less than all, but
    // at least as much as sad's weights and means do (they are one of the fits tried).
    const Eigen::MatrixXd sad = model_cycle(m, m.find_style("sad"));
    const Eigen::MatrixXd reversed = sad.colwise().reverse();
    const StyleFit rev = fit_style_onto(m, reversed);
    const double as_sad = vaf({reversed}, {sad});
    qInfo("time-reversed sad: fitted VAF %.3f, with sad's weights %.3f", rev.vaf, as_sad);
    QVERIFY(rev.vaf < 1 - 1e-3);
    QVERIFY(rev.vaf >= as_sad);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, fit_style_onto(m, sad.leftCols(3)));
  }

  void morphEndPoints() {
    const Model& m = bundled();
    const StyleMix a = style_mix(m, m.find_style("sad")), b = style_mix(m, m.find_style("happy"));
    const StyleMix one = morph(a, b, 1.0), zero = morph(a, b, 0.0), half = morph(a, b, 0.5);
    QVERIFY(one.weights == a.weights && one.means == a.means && one.omega0 == a.omega0);
    QVERIFY(zero.weights == b.weights && zero.means == b.means && zero.omega0 == b.omega0);
    QVERIFY((half.weights - 0.5 * (a.weights + b.weights)).cwiseAbs().maxCoeff() < 1e-12);
    QCOMPARE(half.omega0, 0.5 * (a.omega0 + b.omega0));
    // Sad walks slower than happy: omega0 follows the captured gait frequencies.
    QVERIFY(a.omega0 < b.omega0);
  }

  void turnMixes() {
    const Model& m = bundled();
    const StyleMix e = style_mix(m, m.find_style("happy")), l = style_mix(m, m.find_style("turn-left")),
                   r = style_mix(m, m.find_style("turn-right"));
    // Eq. 14 with beta = 0: 3/4 straight + 1/8 left + 1/8 right.
    const StyleMix b = balanced_mix(e, l, r, 0.0);
    QVERIFY((b.weights - (0.75 * e.weights + 0.125 * l.weights + 0.125 * r.weights)).cwiseAbs().maxCoeff() < 1e-12);
    const StyleMix bl = balanced_mix(e, l, r, 1.0);  // all of the curved quarter from the left
    QVERIFY((bl.means - (0.75 * e.means + 0.25 * l.means)).cwiseAbs().maxCoeff() < 1e-12);
    // Turning: 0 is the balanced mix, +1 pure left, -1 pure right, clamped beyond.
    QVERIFY(turn_mix(b, l, r, 0.0).weights == b.weights);
    QVERIFY(turn_mix(b, l, r, 1.0).weights == l.weights);
    QVERIFY(turn_mix(b, l, r, -1.0).means == r.means);
    QVERIFY(turn_mix(b, l, r, 7.0).omega0 == l.omega0);
    QVERIFY((turn_mix(b, l, r, 0.5).weights - 0.5 * (b.weights + l.weights)).cwiseAbs().maxCoeff() < 1e-12);
  }

  void posesKeepTheSkeleton() {
    const Model& m = bundled();
    const int s = m.find_style("normal");
    Clip clip;
    clip.skeleton = m.skeleton;
    clip.up_axis = m.up_axis;
    clip.frame_time_s = 1.0 / 120;
    clip.resize(m.sample_count());
    const Eigen::MatrixXd cyc = model_cycle(m, s);
    for (int t = 0; t < m.sample_count(); ++t)
      pose_frame(m, cyc.row(t).transpose(), {0.0, 0.0}, 0.3, clip, t);
    const auto pos = joint_positions(clip);
    const int n = clip.joint_count();
    for (int j = 0; j < n; ++j) {
      const int p = clip.skeleton.joints[j].parent;
      if (p < 0 || j == m.pelvis) continue;
      for (int t = 0; t < clip.frame_count(); ++t) {
        const double len = (pos[t * n + j] - pos[t * n + p]).norm();
        QVERIFY(std::abs(len - clip.skeleton.joints[j].offset.norm()) < 1e-9);
      }
    }
    // The pelvis is at the model's hip height (within the cycle's bounce) and the feet below it.
    const double h = pos[m.pelvis].y();
    QVERIFY(std::abs(h - m.hip_height) < 0.1 * m.hip_height);
    QVERIFY(pos[m.feet.left].y() < h - 0.5 * m.hip_height);
  }
};

QTEST_GUILESS_MAIN(TestSynthesis)
#include "test_synthesis.moc"
