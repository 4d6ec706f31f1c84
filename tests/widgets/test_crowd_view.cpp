// The crowd view keeps the scene watchable: framing keeps every avatar of every bundled scenario
// inside the picture from start to end, the floor stays under them, follow brings an avatar to
// the centre, trails restart with the scene, and the scene pauses (or loops) at the scenario's
// duration. The projection checks need a render window of a size but no drawing, so they run
// without an X display.
#include <QSignalSpy>
#include <QTest>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "drive/phase_map.h"
#include "mocap/analysis.h"
#include "model/model.h"
#include "render/crowd_scene.h"
#include "render/figures.h"
#include "scene_driver.h"
#include "synthesis/synthesis.h"

using namespace synergy;

namespace {

// Where avatar a's root lands in the window (display pixels, origin bottom-left).
Eigen::Vector2d project(vtkRenderer* renderer, const Eigen::Vector3f& p) {
  double world[4] = {p.x(), p.y(), p.z(), 1.0};
  renderer->SetWorldPoint(world);
  renderer->WorldToDisplay();
  double d[3];
  renderer->GetDisplayPoint(d);
  return {d[0], d[1]};
}

struct View {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  View(int w, int h) {
    window->SetOffScreenRendering(true);
    window->SetSize(w, h);
    window->AddRenderer(renderer);
  }
};

}  // namespace

class TestCrowdView : public QObject {
  Q_OBJECT

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const std::vector<PhaseMaps>> maps_;

 private Q_SLOTS:
  void initTestCase() {
    model_ = std::make_shared<Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    maps_ = std::make_shared<std::vector<PhaseMaps>>(train_maps(*model_, style_mix(*model_, model_->find_style("normal"))));
  }

  void everyAvatarStaysInFrame_data() {
    QTest::addColumn<QString>("scenario");
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    for (const char* name : {"meeting-emotions", "crossing-groups", "follow-the-leader", "lockstep-crowd", "plaza",
                             "circle-swap"})
      QTest::addRow("%s", name) << QString(name) << 640 << 360;
    // A tall, narrow window: the horizontal view angle is the narrower one.
    QTest::addRow("follow-the-leader portrait") << QString("follow-the-leader") << 300 << 600;
  }

  // Every root (and a point a head's height above it) projects inside the window at every
  // tenth of a second of the whole scenario, and the floor reaches under every root.
  void everyAvatarStaysInFrame() {
    QFETCH(QString, scenario);
    QFETCH(int, width);
    QFETCH(int, height);
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/" + scenario.toStdString() + ".json");
    SimulationOptions o;
    o.units_per_m = 1.0 / guess_metres_per_unit(model_->hip_height);
    Simulation sim(*model_, s, *maps_, o);
    View v(width, height);
    CrowdScene scene(v.renderer);
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    setup_scene(scene, sim, skeleton, o.units_per_m);
    std::vector<Eigen::Vector3f> positions;
    std::vector<Rgb> colours;
    const int steps_per_frame = static_cast<int>(std::lround(0.1 / sim.dt_s()));
    double worst_margin = 1e9;  // pixels from the nearest window edge, over the run
    int frames = 0;
    for (double t = 0; t <= s.duration_s; t += 0.1, ++frames) {
      if (frames > 0)
        for (int k = 0; k < steps_per_frame; ++k) sim.step(2);
      fill_figures(sim, *model_, skeleton, o.units_per_m, positions, colours);
      scene.setFigures(positions, colours);
      scene.updateView(frames > 0 ? 0.1 : 0);
      for (int a = 0; a < sim.size(); ++a) {
        const Eigen::Vector3f root = scene.root(a);
        for (const Eigen::Vector3f& p : {root, Eigen::Vector3f(root.x(), 1.8f, root.z())}) {
          const Eigen::Vector2d d = project(v.renderer, p);
          const double margin = std::min({d.x(), d.y(), width - d.x(), height - d.y()});
          worst_margin = std::min(worst_margin, margin);
          if (margin < 0)
            QFAIL(qPrintable(QString("%1 at %2 s: avatar %3 outside the view (%4, %5) of %6 x %7")
                                 .arg(scenario).arg(sim.time_s()).arg(a).arg(d.x()).arg(d.y()).arg(width).arg(height)));
        }
        const Eigen::Vector2d floor_reach = (Eigen::Vector2d(root.x(), root.z()) - scene.floorCentre()).cwiseAbs();
        QVERIFY2(floor_reach.maxCoeff() <= scene.floorHalfSize(),
                 qPrintable(QString("%1 at %2 s: avatar %3 beyond the floor").arg(scenario).arg(sim.time_s()).arg(a)));
      }
    }
    qInfo("%s: %d frames, every avatar at least %.0f px inside the %d x %d view", qPrintable(scenario), frames,
          worst_margin, width, height);
  }

  // The cameras of synergy render --camera (CrowdScene::setFramedAvatar, setOrbit) on
  // meeting-emotions at 1280 x 720 for 20 s, a frame every 0.1 s: follow:0 keeps avatar 0 in
  // the picture and at least 120 px tall (feet to head) in every frame; orbit turns the view
  // round the crowd and keeps every avatar inside.
  void camerasFollowAndOrbit() {
    const Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    SimulationOptions o;
    const DisplaySkeleton skeleton = display_skeleton(*model_);
    for (const bool orbit : {false, true}) {
      Simulation sim(*model_, s, *maps_, o);
      View v(1280, 720);
      CrowdScene scene(v.renderer);
      setup_scene(scene, sim, skeleton, sim.units_per_m());
      if (orbit)
        scene.setOrbit(10);
      else
        scene.setFramedAvatar(0);
      std::vector<Eigen::Vector3f> positions;
      std::vector<Rgb> colours;
      double smallest_px = 1e9, worst_margin = 1e9;
      Eigen::Vector2d first_dir(0, 0), last_dir(0, 0);
      const int steps_per_frame = static_cast<int>(std::lround(0.1 / sim.dt_s()));
      for (int frame = 0; frame <= 200; ++frame) {
        if (frame > 0)
          for (int k = 0; k < steps_per_frame; ++k) sim.step(2);
        fill_figures(sim, *model_, skeleton, sim.units_per_m(), positions, colours);
        scene.setFigures(positions, colours);
        scene.updateView(frame > 0 ? 0.1 : 0);
        for (int a = 0; a < (orbit ? sim.size() : 1); ++a) {
          const Eigen::Vector3f root = scene.root(a);
          const Eigen::Vector2d feet = project(v.renderer, Eigen::Vector3f(root.x(), 0, root.z()));
          const Eigen::Vector2d head = project(v.renderer, Eigen::Vector3f(root.x(), 1.75f, root.z()));
          for (const Eigen::Vector2d& d : {feet, head})
            worst_margin = std::min({worst_margin, d.x(), d.y(), 1280 - d.x(), 720 - d.y()});
          smallest_px = std::min(smallest_px, (head - feet).norm());
        }
        double p[3], f[3];
        v.renderer->GetActiveCamera()->GetPosition(p);
        v.renderer->GetActiveCamera()->GetFocalPoint(f);
        (frame == 0 ? first_dir : last_dir) = Eigen::Vector2d(f[0] - p[0], f[2] - p[2]).normalized();
      }
      const double turned = std::acos(std::clamp(first_dir.dot(last_dir), -1.0, 1.0)) * 180 / M_PI;
      qInfo("%s: figures at least %.0f px tall, %.0f px inside the view; the view turned %.0f deg in 20 s",
            orbit ? "orbit" : "follow:0", smallest_px, worst_margin, turned);
      QVERIFY(worst_margin > 0);
      if (orbit) {
        QVERIFY2(turned > 120, qPrintable(QString::number(turned)));  // 200 deg: 160 as the smaller angle
      } else {
        QVERIFY2(smallest_px >= 120, qPrintable(QString::number(smallest_px)));
        QVERIFY(turned < 1);
      }
    }
  }

  void followBringsTheAvatarToTheCentre() {
    View v(640, 360);
    CrowdScene scene(v.renderer);
    scene.setSkeleton({-1}, 2);
    scene.setHome({0, 0}, 3);
    scene.resetCamera();
    // Avatar 1 far outside the home view.
    scene.setFigures({Eigen::Vector3f(0, 0.9f, 0), Eigen::Vector3f(40, 0.9f, -25)}, {Rgb{}, Rgb{}});
    QVERIFY(project(v.renderer, scene.root(1)).x() > 640);
    scene.setFollowed(1);
    const Eigen::Vector2d d = project(v.renderer, scene.root(1));
    // The focal point is the root's floor position at the camera's focal height: the root is on
    // the vertical centre line, within a few pixels of the middle.
    QVERIFY2(std::abs(d.x() - 320) < 2, qPrintable(QString::number(d.x())));
    QVERIFY2(std::abs(d.y() - 180) < 40, qPrintable(QString::number(d.y())));
    // And keeps it there as it walks.
    scene.setFigures({Eigen::Vector3f(0, 0.9f, 0), Eigen::Vector3f(45, 0.9f, -20)}, {Rgb{}, Rgb{}});
    QVERIFY(std::abs(project(v.renderer, scene.root(1)).x() - d.x()) < 2);
  }

  void trailsStartOverWithTheScene() {
    View v(640, 360);
    CrowdScene scene(v.renderer);
    scene.setSkeleton({-1}, 3);
    scene.setTrailLength(10);
    for (int k = 0; k < 5; ++k)
      scene.setFigures({Eigen::Vector3f(k, 0.9f, 0), Eigen::Vector3f(k, 0.9f, 3), Eigen::Vector3f(k, 0.9f, 6)},
                       {Rgb{}, Rgb{}, Rgb{}});
    QCOMPARE(scene.trail(2).size(), size_t(5));
    scene.clearTrails();
    QVERIFY(scene.trail(2).empty());
    // After the jump back to the start the trail holds only the new positions: no segment from
    // where an avatar was to where it restarted.
    scene.setFigures({Eigen::Vector3f(-9, 0.9f, 0), Eigen::Vector3f(-9, 0.9f, 3), Eigen::Vector3f(-9, 0.9f, 6)},
                     {Rgb{}, Rgb{}, Rgb{}});
    scene.setFigures({Eigen::Vector3f(-8, 0.9f, 0), Eigen::Vector3f(-8, 0.9f, 3), Eigen::Vector3f(-8, 0.9f, 6)},
                     {Rgb{}, Rgb{}, Rgb{}});
    for (int a = 0; a < 3; ++a) {
      const std::vector<Eigen::Vector3f> t = scene.trail(a);
      QCOMPARE(t.size(), size_t(2));
      QCOMPARE(t[0].x(), -9.0f);
      QCOMPARE(t[1].x(), -8.0f);
    }
  }

  // docs/gui.md's rule: Reset and a new avatar count keep what the user set; a different
  // scenario starts with its own values.
  void resetKeepsAndANewScenarioForgetsTheSettings() {
    const Scenario lockstep = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/lockstep-crowd.json");
    const Scenario plaza = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/plaza.json");
    SceneDriver driver;
    driver.start({model_, maps_}, lockstep);
    const double own_alpha = driver.simulation()->alpha(0);
    driver.setCoupling(false);
    driver.setAlpha(own_alpha + 1);
    driver.setOmegaScale(1.3);
    driver.setEmotion(0.7);
    driver.reset();
    QVERIFY(!driver.simulation()->coupling_on());  // lock-step stays off
    QCOMPARE(driver.simulation()->alpha(0), own_alpha + 1);
    QCOMPARE(driver.omegaScale(), 1.3);
    QCOMPARE(driver.emotion().value_or(-1), 0.7);
    driver.start({model_, maps_}, with_avatar_count(plaza, 12, "plaza.json"));  // as a count change does
    QCOMPARE(driver.simulation()->alpha(0), own_alpha + 1);
    driver.forgetSettings();
    driver.start({model_, maps_}, plaza);
    SceneDriver fresh;
    fresh.start({model_, maps_}, plaza);
    QCOMPARE(driver.simulation()->alpha(0), fresh.simulation()->alpha(0));
    QCOMPARE(driver.omegaScale(), 1.0);
    QVERIFY(!driver.emotion());
    driver.start({model_, maps_}, lockstep);
    QVERIFY(driver.simulation()->coupling_on());  // the scenario's own again
  }

  void sceneStopsOrLoopsAtItsDuration() {
    Scenario s = load_scenario(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json");
    s.duration_s = 1.0;
    SceneDriver driver;
    driver.start({model_, maps_}, s);
    QSignalSpy finished(&driver, &SceneDriver::finished);
    driver.play();
    driver.advance(0.6);
    QVERIFY(driver.playing() && finished.isEmpty());
    driver.advance(0.6);  // past the end: stops exactly there
    QCOMPARE(finished.count(), 1);
    QVERIFY(!driver.playing());
    QVERIFY(driver.pausedAtEnd());  // by itself, not by the user
    QVERIFY(std::abs(driver.simulation()->time_s() - 1.0) < 0.5 * s.dt_s);
    driver.play();  // runs on past the end when asked
    QVERIFY(!driver.pausedAtEnd());
    driver.advance(0.5);
    QVERIFY(driver.simulation()->time_s() > 1.4);
    QCOMPARE(finished.count(), 1);
    // Looping: at the end it starts over and keeps playing.
    driver.reset();
    driver.setLooping(true);
    driver.play();
    driver.advance(0.8);
    driver.advance(0.4);
    QVERIFY(driver.playing());
    QVERIFY2(driver.simulation()->time_s() < 0.5, qPrintable(QString::number(driver.simulation()->time_s())));
    QCOMPARE(finished.count(), 1);
    driver.pause();
    QVERIFY(!driver.pausedAtEnd());
  }
};

QTEST_GUILESS_MAIN(TestCrowdView)
#include "test_crowd_view.moc"
