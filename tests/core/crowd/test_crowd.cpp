// The crowd runtime (Simulation): avatars walk as one figure does alone, and results are
// bit-identical for any thread count; the worker pool it steps them on.
#include <QtTest>
#include <atomic>
#include <stdexcept>

#include "crowd/crowd_skate.h"
#include "crowd/export.h"
#include "crowd/simulation.h"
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
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    // 300 avatars in a plaza, interacting: the threads take chunks of 128 in turn (two whole,
    // one of 44), and every stage must give each avatar the same numbers whichever thread
    // steps it.
    ScenarioGenerator g;
    g.type = "plaza";
    g.avatars = 300;
    g.size_m = 60;
    g.styles = {"normal", "sad", "happy"};
    Scenario sc;
    sc.avatars = generate_avatars(g, 7);
    sc.generator = g;
    Simulation one(m, sc, maps), two(m, sc, maps), three(m, sc, maps);
    for (int s = 0; s < 240; ++s) {  // 2 s at 120 Hz
      one.step(1);
      two.step(2);
      three.step(3);
    }
    for (const Simulation* other : {&two, &three})
      for (int a = 0; a < one.size(); ++a) {
        QVERIFY(one.state().propagation[a].ground == other->state().propagation[a].ground);
        QCOMPARE(one.heading_rad(a), other->heading_rad(a));
        QCOMPARE(one.turn(a), other->turn(a));
        QCOMPARE(one.speed_scale(a), other->speed_scale(a));
        for (size_t j = 0; j < one.pose(a).positions.size(); ++j)
          QVERIFY(one.pose(a).positions[j] == other->pose(a).positions[j]);
      }
    QCOMPARE(one.metrics().collisions, two.metrics().collisions);
    QCOMPARE(one.metrics().min_distance_m, three.metrics().min_distance_m);
    // Everyone walked (at least half a metre in 2 s; a walk is about 1.2 m/s) and they started
    // at different phases (drawn from the seed).
    Simulation start(m, sc, maps);
    int different_phase = 0;
    for (int a = 0; a < one.size(); ++a) {
      QVERIFY2((one.root_m(a) - start.root_m(a)).norm() > 0.5, qPrintable(QString::number(a)));
      if (a > 0 && std::abs(start.oscillators(a)[0].y - start.oscillators(0)[0].y) > 1e-3) ++different_phase;
    }
    QVERIFY(different_phase > 250);
  }

  void recordedCrowdFootSkate() {
    // The crowd's walks measured with the captures' rule (crowd_skate.h): every avatar of a
    // walking grid has stance and a skate figure, and with the feet locked (the runtime's
    // default) none slides faster than the 2 cm/s target synergy evaluate holds the single
    // walks to; without the lock the same crowd slides more (the lock is what holds the feet).
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    const Scenario grid = walking_grid_scenario({"happy", "sad", "normal"}, 6, 1.5, 3);
    const auto measured = [&](bool lock) {
      SimulationOptions options;
      options.interaction = false;
      options.lock_feet = lock;
      Simulation crowd(m, grid, maps, options);
      CrowdRecorder rec(crowd, 30, 2000);  // as synergy simulate --out
      rec.record(crowd);
      for (int k = 0; k < 6 * 120; ++k) {
        crowd.step(1);
        rec.record(crowd);
      }
      return crowd_foot_skate(rec, crowd);
    };
    const CrowdSkate locked = measured(true), free = measured(false);
    qInfo("6 avatars, 6 s: feet locked worst %.2f cm/s (avatar %d), mean %.2f; not locked worst %.2f, mean %.2f",
          locked.worst_cm_s.value_or(-1), locked.worst_avatar, locked.mean_cm_s.value_or(-1),
          free.worst_cm_s.value_or(-1), free.mean_cm_s.value_or(-1));
    QCOMPARE(locked.measured, 6);
    QCOMPARE(free.measured, 6);
    QVERIFY2(*locked.worst_cm_s <= 2.0, qPrintable(QString::number(*locked.worst_cm_s)));
    QVERIFY(*free.mean_cm_s > *locked.mean_cm_s);
  }

  void backwardStylesAreRefusedInCrowds() {
    // The crowd's steering takes the heading for the direction of travel, so a style that walks
    // backwards (StyleModel::travel_deg 180) is refused by name, in a scenario and live.
    Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    m.styles[static_cast<size_t>(m.find_style("sad"))].travel_deg = 180;
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    SimulationOptions options;
    options.interaction = false;
    try {
      Simulation crowd(m, walking_grid_scenario({"happy", "sad"}, 2, 1.5, 3), maps, options);
      QFAIL("no error");
    } catch (const ScenarioError& e) {
      QVERIFY2(std::string(e.what()).find("expected a style that walks forwards, found \"sad\"") != std::string::npos,
               e.what());
    }
    Simulation crowd(m, walking_grid_scenario({"happy"}, 2, 1.5, 3), maps, options);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, crowd.set_styles("happy", "sad"));
    crowd.set_styles("happy", "normal");  // forward styles still switch
  }

  void startIsPosedWhereTheAvatarStands() {
    // Before any step every figure stands posed at its start (what the studio and a video's
    // first frame show): the pose its first step draws, to the bit, when nothing steers it
    // (interaction off: the first step changes no morph before posing). 7 avatars: a whole
    // group of poses and a partial one.
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    SimulationOptions options;
    options.interaction = false;
    const Scenario grid = walking_grid_scenario({"happy", "sad", "normal"}, 7, 1.5, 11);
    Simulation crowd(m, grid, maps, options);
    std::vector<Pose> start;
    for (int a = 0; a < crowd.size(); ++a) start.push_back(crowd.pose(a));
    crowd.step(1);
    for (int a = 0; a < crowd.size(); ++a) {
      QVERIFY2(start[static_cast<size_t>(a)].positions == crowd.pose(a).positions, qPrintable(QString::number(a)));
      // Posed where it stands: the pelvis above its start on the floor (the two floor axes of
      // the model, which is Y up), not at the origin.
      const Eigen::Vector3d pelvis = start[static_cast<size_t>(a)].positions[static_cast<size_t>(m.pelvis)];
      QVERIFY(pelvis.allFinite());
      QVERIFY(pelvis(m.up_axis) > 0.5 * m.hip_height);
    }
    // That the start pose leaves the steps as they were is test_golden's: its outputs were
    // recorded without it.
  }

  void avatarsWalkAsOneFigureStepsAlone() {
    // Without interaction each avatar of the runtime (posed four at a time, synthesis/
    // pose_batch.h) walks exactly as one figure stepped alone through propagate_frame with its
    // style's straight mix (eq. 14's balance of the style with the curved walks, turn 0).
    // 7 avatars: a whole group and a partial one.
    const Model m = load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const std::vector<PhaseMaps> maps = train_maps(m, style_mix(m, m.find_style("normal")));
    const int n = 7;
    SimulationOptions options;
    options.interaction = false;
    const Scenario grid = walking_grid_scenario({"happy", "sad", "normal"}, n, 1.5, 11);
    Simulation crowd(m, grid, maps, options);
    const CrowdState& cs = crowd.state();
    const FootContacts feet = foot_contacts(m);
    std::vector<Triple> start;
    std::vector<PropagationState> start_state;
    for (int a = 0; a < n; ++a) {
      start.push_back(crowd.oscillators(a));
      start_state.push_back(cs.propagation[static_cast<size_t>(a)]);
    }
    for (int s = 0; s < 120; ++s) crowd.step(2);
    OscillatorGuard guard;
    const StyleMix L = style_mix(m, m.find_style("turn-left")), R = style_mix(m, m.find_style("turn-right"));
    for (int a = 0; a < n; ++a) {
      const size_t style = static_cast<size_t>(cs.style_a[static_cast<size_t>(a)]);
      QCOMPARE(cs.styles.names[style], grid.avatars[static_cast<size_t>(a)].style);
      const StyleMix A = style_mix(m, m.find_style(cs.styles.names[style]));
      const double beta = cs.styles.beta[style];
      StyleMix mix;
      mix.weights = 0.75 * A.weights + 0.0 * A.weights + (1 + beta) / 8 * L.weights + (1 - beta) / 8 * R.weights;
      mix.means = 0.75 * A.means + 0.0 * A.means + (1 + beta) / 8 * L.means + (1 - beta) / 8 * R.means;
      mix.omega0 = 0.75 * A.omega0 + 0.0 * A.omega0 + (1 + beta) / 8 * L.omega0 + (1 - beta) / 8 * R.omega0;
      Triple osc = start[static_cast<size_t>(a)];
      PropagationState state = start_state[static_cast<size_t>(a)];
      Clip clip;
      clip.skeleton = m.skeleton;
      clip.up_axis = m.up_axis;
      clip.frame_time_s = grid.dt_s;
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
        osc = guard.step(osc, {p, p, p}, options.alpha, grid.dt_s);
      }
      QVERIFY2(cs.propagation[static_cast<size_t>(a)].ground == state.ground, qPrintable(QString::number(a)));
      QVERIFY(crowd.heading_rad(a) == state.heading_rad);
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
