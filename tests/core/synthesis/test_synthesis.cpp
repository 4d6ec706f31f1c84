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
  void perturbedOscillatorsReturnSmoothly() {
    // Issue 4: oscillators pushed 30 % off their cycle return to it, and the joint angles stay
    // smooth on the way: no frame-to-frame change larger than the capture's largest, per signal,
    // at the capture's frame rate. The model's own cycle is not quite as smooth as the capture
    // everywhere (the bundled model's sad UpperLeg_R.rz steps 0.0424 rad a frame unperturbed, the
    // clip at most 0.0409), so the kick is checked against the larger of the two, and the
    // unperturbed walk against the capture within 5 %.
    SYNERGY_REQUIRE_SHARED_DATA();
    const Model& m = bundled();
    const int s = m.find_style("sad");
    const StyleMix mix = style_mix(m, s);
    const std::vector<PhaseMaps> maps = train_maps(m, mix);
    const Clip clip = load_clip(synergy::test::bandai_dir() + "/dataset-1_walk_sad_001.bvh");
    const Eigen::MatrixXd captured = analyse_clip(clip).signals.values;
    const Eigen::ArrayXd captured_step =
        (captured.bottomRows(captured.rows() - 1) - captured.topRows(captured.rows() - 1)).cwiseAbs().colwise().maxCoeff();
    const int sub = static_cast<int>(std::lround(clip.frame_time_s * 120));  // 120 Hz steps per frame
    const double dt = clip.frame_time_s / sub, period = 1 / m.styles[s].frequency_hz;
    const VdpParams p{2.0, 1.0, mix.omega0};
    const int frames = static_cast<int>(6 * period / clip.frame_time_s), kick = frames / 3;
    const double amplitude = limit_cycle(p).amplitude;
    // Walks `frames` frames from cycle sample 0, kicking the oscillators at frame `kick` if asked;
    // returns each signal's largest frame-to-frame change, and in `peak` the first oscillator's
    // amplitude over the cycle after the walk.
    const auto walk = [&](bool kicked, double& peak) {
      Triple st;
      for (int j = 0; j < 3; ++j) st[j] = maps[j].cycle_state(0, mix.omega0);
      Eigen::VectorXd x(m.signal_count()), last(m.signal_count());
      Eigen::MatrixXd scratch;
      Eigen::ArrayXd worst = Eigen::ArrayXd::Zero(m.signal_count());
      for (int f = 0; f < frames; ++f) {
        if (kicked && f == kick)
          for (auto& o : st) o = {1.3 * o.y, 1.3 * o.v};  // 30 % off the cycle, radially
        joint_signals(maps, mix, {st.begin(), st.end()}, x, scratch);
        if (f > 0) worst = worst.max((x - last).cwiseAbs().array());
        last = x;
        for (int k = 0; k < sub; ++k) st = step_triple(st, {p, p, p}, 0.5, dt);
      }
      peak = 0;
      for (int k = 0; k < static_cast<int>(period / dt); ++k) {
        st = step_triple(st, {p, p, p}, 0.5, dt);
        peak = std::max(peak, std::abs(st[0].y));
      }
      return worst;
    };
    double peak = 0, plain_peak = 0;
    const Eigen::ArrayXd worst = walk(true, peak), plain = walk(false, plain_peak);
    qInfo(
        "amplitude %.4f after the kick (limit cycle %.4f); largest jump %.4f rad against the "
        "capture's %.4f; unperturbed at most %.3f times the capture's step",
        peak, amplitude, worst.maxCoeff(), captured_step.maxCoeff(),
        (plain / captured_step).maxCoeff());
    // Back on the cycle: the amplitude after four cycles within 2 % of the limit cycle's.
    QVERIFY(std::abs(peak / amplitude - 1) < 0.02);
    for (int i = 0; i < m.signal_count(); ++i) {
      const QString name = QString::fromStdString(m.signal_names[i]);
      QVERIFY2(plain(i) <= 1.05 * captured_step(i),
               qPrintable(name + " unperturbed: " + QString::number(plain(i)) + " > 1.05 x " +
                          QString::number(captured_step(i))));
      QVERIFY2(worst(i) <= std::max(captured_step(i), 1.02 * plain(i)),
               qPrintable(name + ": " + QString::number(worst(i)) + " > " +
                          QString::number(captured_step(i)) + " (capture), " +
                          QString::number(plain(i)) + " (unperturbed)"));
    }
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
      QVERIFY2(v > 0.99, qPrintable(QString("%1: VAF %2 against the model").arg(name).arg(v)));
      // The means come through exactly (they are the style's posture).
      QVERIFY((synth.colwise().mean() - ref.colwise().mean()).cwiseAbs().maxCoeff() < 0.02);
    }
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
