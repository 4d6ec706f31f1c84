// The crowd runtime: avatars walk, as one figure does alone, and results are bit-identical for
// any thread count.
#include <QtTest>
#include <atomic>
#include <stdexcept>

#include "crowd/crowd.h"
#include "synthesis/propagation.h"
#include "synthesis/synthesis.h"
#include "util/worker_pool.h"

using namespace synergy;

class TestCrowd : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void workerPoolRunsEveryBlockOnceAndRethrows() {
    WorkerPool pool;
    for (int round = 0; round < 200; ++round) {
      const int blocks = 1 + round % 5;  // the pool keeps its workers when fewer are needed
      std::atomic<int> runs[5] = {0, 0, 0, 0, 0};
      pool.run(blocks, [&](int b) { runs[b].fetch_add(1); });
      for (int b = 0; b < 5; ++b) QCOMPARE(runs[b].load(), b < blocks ? 1 : 0);
    }
    QCOMPARE(pool.workers(), 4);
    // An exception in a worker's block reaches the caller after every block has finished; the
    // pool still works afterwards.
    std::atomic<int> done{0};
    bool thrown = false;
    try {
      pool.run(3, [&](int b) {
        if (b == 2) throw std::runtime_error("block 2");
        done.fetch_add(1);
      });
    } catch (const std::runtime_error& e) {
      thrown = std::string(e.what()) == "block 2";
    }
    QVERIFY(thrown);
    QCOMPARE(done.load(), 2);
    std::atomic<int> again{0};
    pool.run(3, [&](int) { again.fetch_add(1); });
    QCOMPARE(again.load(), 3);
  }

  void bitIdenticalForAnyThreadCount() {
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const std::vector<StyleMix> mixes = {style_mix(m, m.find_style("normal")), style_mix(m, m.find_style("sad"))};
    const std::vector<PhaseMaps> maps = train_maps(m, mixes[0]);
    // 300 avatars: the threads take chunks of 128 in turn (two whole, one of 44).
    const int n = 300;
    Crowd one(m, mixes, maps, n, 7, 200), two(m, mixes, maps, n, 7, 200),
        three(m, mixes, maps, n, 7, 200);
    for (int s = 0; s < 240; ++s) {  // 2 s at 120 Hz
      one.step(1);
      two.step(2);
      three.step(3);
    }
    for (const Crowd* other : {&two, &three})
      for (int a = 0; a < one.size(); ++a) {
        QVERIFY(one.propagation(a).ground == other->propagation(a).ground);
        QCOMPARE(one.propagation(a).heading_rad, other->propagation(a).heading_rad);
        for (size_t j = 0; j < one.pose(a).positions.size(); ++j)
          QVERIFY(one.pose(a).positions[j] == other->pose(a).positions[j]);
      }
    // Everyone walked (about 1 m/s for 2 s; units are cm), starting at different phases.
    Crowd start(m, mixes, maps, n, 7, 200);
    int different_phase = 0;
    for (int a = 0; a < one.size(); ++a) {
      QVERIFY2((one.propagation(a).ground - start.propagation(a).ground).norm() > 50, qPrintable(QString::number(a)));
      if (a > 0 && std::abs(start.oscillators(a)[0].y - start.oscillators(0)[0].y) > 1e-3) ++different_phase;
    }
    QVERIFY(different_phase > 200);
  }

  void avatarsWalkAsOneFigureStepsAlone() {
    // The crowd poses avatars four at a time (synthesis/pose_batch.h); each must still walk
    // exactly as one figure stepped alone through propagate_frame. 7 avatars: a whole group
    // and a partial one.
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const std::vector<StyleMix> mixes = {style_mix(m, m.find_style("happy")),
                                         style_mix(m, m.find_style("sad")),
                                         style_mix(m, m.find_style("normal"))};
    const std::vector<PhaseMaps> maps = train_maps(m, mixes[2]);
    const int n = 7;
    const CrowdOptions options;
    Crowd crowd(m, mixes, maps, n, 11, 150, options);
    const FootContacts feet = foot_contacts(m);
    std::vector<Triple> start;
    std::vector<PropagationState> start_state;
    for (int a = 0; a < n; ++a) {
      start.push_back(crowd.oscillators(a));
      start_state.push_back(crowd.propagation(a));
    }
    for (int s = 0; s < 120; ++s) crowd.step(2);
    OscillatorGuard guard;
    for (int a = 0; a < n; ++a) {
      const StyleMix& mix = mixes[static_cast<size_t>(a) % mixes.size()];
      Triple osc = start[static_cast<size_t>(a)];
      PropagationState state = start_state[static_cast<size_t>(a)];
      Clip clip;
      clip.skeleton = m.skeleton;
      clip.up_axis = m.up_axis;
      clip.frame_time_s = options.dt;
      clip.resize(1);
      Pose pose;
      Eigen::VectorXd x(m.signal_count());
      Eigen::MatrixXd scratch;
      std::vector<OscState> st(3);
      const VdpParams p{options.drive.lambda, options.drive.k, mix.omega0};
      for (int s = 0; s < 120; ++s) {
        for (int j = 0; j < 3; ++j) st[static_cast<size_t>(j)] = osc[j];
        joint_signals_table(maps, mix, st, x, scratch);
        propagate_frame(m, feet, x, state, clip, 0, pose);
        osc = guard.step(osc, {p, p, p}, options.alpha, options.dt);
      }
      QVERIFY2(crowd.propagation(a).ground == state.ground, qPrintable(QString::number(a)));
      QVERIFY(crowd.propagation(a).heading_rad == state.heading_rad);
      for (int j = 0; j < 3; ++j)
        QVERIFY(crowd.oscillators(a)[j].y == osc[j].y && crowd.oscillators(a)[j].v == osc[j].v);
      for (size_t j = 0; j < pose.positions.size(); ++j) {
        QVERIFY(crowd.pose(a).positions[j] == pose.positions[j]);
        QVERIFY(crowd.pose(a).orientations[j].coeffs() == pose.orientations[j].coeffs());
      }
    }
  }
};

QTEST_GUILESS_MAIN(TestCrowd)
#include "test_crowd.moc"
