// The studio end to end, on the xcb platform under xvfb-run: startup on the bundled default,
// learning from shared clips, the live coupling slider, the rendered scene, video export and
// bad files. Images of failed render checks (and of the clip preview) are saved in
// test_studio_images/ of the working directory for a person to look at.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QRadioButton>
#include <QDir>
#include <QImage>
#include <QSet>
#include <QSignalSpy>
#include <QSlider>
#include <QSurfaceFormat>
#include <QTableWidget>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtCharts/QChart>
#include <QElapsedTimer>
#include <QPlainTextEdit>
#include <QtTest>
#include <csignal>
#include <filesystem>
#include <sys/stat.h>
#include <sys/resource.h>
#include <opencv2/videoio.hpp>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "clip_preview.h"
#include "control_panel.h"
#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "data_panel.h"
#include "mocap/bvh.h"
#include "model/model.h"
#include "phase_portrait.h"
#include "render/crowd_scene.h"
#include "render/video_export.h"
#include "scene_driver.h"
#include "studio_window.h"
#include "synergy_panels.h"
#include "test_support.h"
#include "vtk_view.h"
#include "matrix_view.h"
#include <QLabel>
#include <QDockWidget>
#include <QScrollArea>
#include <QScrollBar>
#include <QtCharts/QAbstractAxis>

using namespace synergy;

namespace {

StudioOptions test_options(const QString& scenario = {}) {
  StudioOptions o;
  o.resources = SYNERGY_RESOURCES_DIR;
  o.scenario = scenario.isEmpty() ? QString() : QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/") + scenario + ".json";
  o.restore_settings = false;
  return o;
}

// Frames a written video holds, read back with OpenCV.
int count_frames(cv::VideoCapture& video) {
  int frames = 0;
  cv::Mat frame;
  while (video.read(frame)) ++frames;
  return frames;
}

// Images for a person to look at go to test_studio_images/ in the working directory (ctest runs
// the test in its build directory), so that checkouts running at once do not overwrite them.
QString keep_image(const QImage& image, const QString& name) {
  QDir dir = QDir::current();
  dir.mkpath(QStringLiteral("test_studio_images"));
  const QString path = dir.absoluteFilePath(QStringLiteral("test_studio_images/") + name);
  image.save(path);
  return path;
}

// Generous: a loaded machine with a software renderer may take seconds per frame; a wait only
// lasts as long as the condition needs.
constexpr int kWaitMs = 60000;

// Waits until `view` has painted a frame after this call (the scene as it is now).
bool wait_for_frame(VtkView* view) {
  QSignalSpy painted(view, &VtkView::framePainted);
  view->update();
  return painted.wait(kWaitMs);
}

}  // namespace

class TestStudio : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    if (QGuiApplication::platformName() != QLatin1String("xcb"))
      QSKIP("the studio's 3D view needs the xcb platform: run under xvfb-run with QT_QPA_PLATFORM=xcb (scripts/check does)");
  }

  void startsOnTheBundledDefaultWithTheSceneWalking() {
    StudioWindow w(test_options());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    QVERIFY(w.modelData().model->styles.size() >= 15);
    QVERIFY(w.driver()->playing());
    const Simulation* sim = w.driver()->simulation();
    QVERIFY(sim->size() >= 2);
    const Eigen::Vector2d start = sim->root_m(0);
    const double t0 = sim->time_s();
    // The playing scene steps by itself: a simulated second, however slow the frames are.
    QTRY_VERIFY_WITH_TIMEOUT(sim->time_s() >= t0 + 1.0, kWaitMs);
    // It walks at its style's captured speed on average over a cycle; the speed varies within
    // a cycle and a second may be less than one, so at least half of that.
    const Model& m = *w.modelData().model;
    const double captured_m_s = m.styles[static_cast<size_t>(m.find_style(sim->style_from(0)))].speed /
                                w.driver()->unitsPerMetre();
    const double walked = (sim->root_m(0) - start).norm(), elapsed = sim->time_s() - t0;
    QVERIFY2(walked > 0.5 * captured_m_s * elapsed,
             qPrintable(QString("the first avatar walked %1 m in %2 s of simulated time (%3 captured %4 m/s)")
                            .arg(walked).arg(elapsed).arg(QString::fromStdString(sim->style_from(0))).arg(captured_m_s)));
    // Every panel is filled.
    QCOMPARE(w.sources()->chart()->series().size(), 3);
    QVERIFY(w.delays()->matrix()->values().size() > 0);
    QVERIFY(w.weights()->matrix()->values().size() > 0);
    QVERIFY(!w.vaf()->csv().isEmpty());
    QVERIFY(w.svr()->residuals()->values().size() > 0);
    QVERIFY(!w.portraits()->csv().isEmpty());
  }

  void rendersTheCrowdInItsColours() {
    StudioWindow w(test_options("lockstep-crowd"));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    w.driver()->pause();
    w.driver()->advance(1.0);
    QVERIFY(wait_for_frame(w.view()));
    const QImage image = w.view()->grabFramebuffer();
    QVERIFY(!image.isNull());
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 3)
      for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y) & 0xffffff);
    // Sky gradient, floor, grid, shaded figures: a blank or single-colour frame has a handful.
    if (colours.size() <= 100)
      QFAIL(qPrintable(QString("%1 colours; image %2").arg(colours.size()).arg(keep_image(image, "test_studio_few_colours.png"))));
    // Where an avatar's root projects, its colour is drawn (within a few pixels).
    const Simulation* sim = w.driver()->simulation();
    const double ratio = w.view()->devicePixelRatioF();
    int found = 0, tried = 0;
    for (int a = 0; a < sim->size(); ++a) {
      const Eigen::Vector3f root = w.scene()->root(a);
      double p[4] = {root.x(), root.y(), root.z(), 1};
      vtkRenderer* r = w.view()->renderer();
      r->SetWorldPoint(p);
      r->WorldToDisplay();
      double d[3];
      r->GetDisplayPoint(d);
      const int px = static_cast<int>(d[0] / ratio), py = static_cast<int>(image.height() - 1 - d[1] / ratio);
      if (px < 5 || py < 5 || px >= image.width() - 5 || py >= image.height() - 5) continue;
      ++tried;
      const Rgb want = avatar_colour(*sim, a);
      bool hit = false;
      for (int dy = -4; dy <= 4 && !hit; ++dy)
        for (int dx = -4; dx <= 4 && !hit; ++dx) {
          const QColor c = image.pixelColor(px + dx, py + dy);
          // Lit geometry: the hue of the avatar's colour, brightness may vary.
          const double dr = c.red() - want[0], dg = c.green() - want[1], db = c.blue() - want[2];
          hit = std::sqrt(dr * dr + dg * dg + db * db) < 90 && std::abs(c.red() - c.blue()) > 0.5 * std::abs(int(want[0]) - int(want[2]));
        }
      found += hit;
    }
    // The drawn figures stand where the simulation says they are on the floor (and so where the
    // goals and obstacles are drawn, through the same floor_to_scene).
    for (int a = 0; a < sim->size(); ++a) {
      const Eigen::Vector3f root = w.scene()->root(a);
      const Eigen::Vector2d floor = floor_to_scene(sim->root_m(a), sim->model().up_axis);
      QVERIFY2((Eigen::Vector2d(root.x(), root.z()) - floor).norm() < 0.3,
               qPrintable(QString("avatar %1 drawn at (%2, %3), on the floor at (%4, %5)")
                              .arg(a).arg(root.x()).arg(root.z()).arg(floor.x()).arg(floor.y())));
    }
    qInfo("%lld distinct colours; %d of %d avatars seen in their colour", static_cast<long long>(colours.size()), found, tried);
    QVERIFY(tried >= 5);
    // Eight in ten: an avatar in front of another may hide it.
    if (found < tried * 8 / 10)
      QFAIL(qPrintable(QString("%1 of %2 avatars seen in their colour; image %3")
                           .arg(found).arg(tried).arg(keep_image(image, "test_studio_colours.png"))));
  }

  void cameraModesFrameTheSelectedOrCircle() {
    // The Camera box: close-up brings the selected avatar near (at least 120 px tall in the
    // 3D view), orbit turns the view, overview frames the crowd again.
    StudioWindow w(test_options("meeting-emotions"));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    w.driver()->pause();
    w.driver()->select(1);
    vtkRenderer* r = w.view()->renderer();
    const auto project = [&](const Eigen::Vector3f& p) {
      double world[4] = {p.x(), p.y(), p.z(), 1};
      r->SetWorldPoint(world);
      r->WorldToDisplay();
      double d[3];
      r->GetDisplayPoint(d);
      return Eigen::Vector2d(d[0], d[1]);
    };
    const auto tall_px = [&](int a) {
      const Eigen::Vector3f root = w.scene()->root(a);
      return (project({root.x(), 1.75f, root.z()}) - project({root.x(), 0, root.z()})).norm() / w.view()->devicePixelRatioF();
    };
    const double overview_px = tall_px(1);
    w.controls()->cameraMode()->setCurrentIndex(2);
    w.driver()->advance(1.0);
    const double close_px = tall_px(1);
    QVERIFY(wait_for_frame(w.view()));
    keep_image(w.view()->grabFramebuffer(), "test_studio_close_up.png");
    const auto direction = [&] {
      double p[3], f[3];
      r->GetActiveCamera()->GetPosition(p);
      r->GetActiveCamera()->GetFocalPoint(f);
      return Eigen::Vector2d(f[0] - p[0], f[2] - p[2]).normalized();
    };
    const Eigen::Vector2d before = direction();
    w.controls()->cameraMode()->setCurrentIndex(1);
    w.driver()->advance(3.0);
    const double turned = std::acos(std::clamp(before.dot(direction()), -1.0, 1.0)) * 180 / M_PI;
    qInfo("selected avatar %.0f px tall in the overview, %.0f px in the close-up; orbit turned %.0f deg in 3 s",
          overview_px, close_px, turned);
    QVERIFY2(close_px >= 120 && close_px > 2 * overview_px, qPrintable(QString::number(close_px)));
    QVERIFY2(turned > 20 && turned < 40, qPrintable(QString::number(turned)));
    w.controls()->cameraMode()->setCurrentIndex(0);
    QCOMPARE(w.scene()->framedAvatar(), -1);
    QCOMPARE(w.scene()->orbit(), 0.0);
  }

  void couplingSliderLocksThePhases() {
    StudioWindow w(test_options("lockstep-crowd"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    SceneDriver* d = w.driver();
    d->pause();
    ControlPanel* c = w.controls();
    c->lockStep()->setChecked(false);
    QVERIFY(!d->simulation()->coupling_on());
    d->advance(2.0);
    const int group = d->simulation()->group(0);
    const double before = d->simulation()->phase_spread(group);
    QVERIFY2(before > 0.5, qPrintable(QString::number(before)));  // started out of phase
    c->couplingSlider()->setValue(0);
    c->lockStep()->setChecked(true);
    QVERIFY(d->simulation()->coupling_on());
    d->advance(4.0);
    const double weak = d->simulation()->phase_spread(group);
    c->couplingSlider()->setValue(c->couplingSlider()->maximum());
    QCOMPARE(d->couplingPhaseGain(), ControlPanel::kPhaseGainMax);
    d->advance(6.0);
    const double strong = d->simulation()->phase_spread(group);
    qInfo("Oc1 phase spread: %.3f rad uncoupled, %.3f after 4 s at zero strength, %.3f after 6 s at full strength",
          before, weak, strong);
    QVERIFY2(strong < 0.1 && strong < 0.5 * weak, qPrintable(QString("zero coupling %1, full %2").arg(weak).arg(strong)));
    // The within-avatar alpha slider starts at the scenario's value and drives the running one.
    const double scenario_alpha = d->simulation()->scenario().alpha.value_or(0.5);
    QVERIFY(std::abs(d->alpha() - scenario_alpha) < 1e-12);
    QCOMPARE(c->alphaSlider()->value(),
             static_cast<int>(std::lround(scenario_alpha / ControlPanel::kAlphaMax * c->alphaSlider()->maximum())));
    c->alphaSlider()->setValue(c->alphaSlider()->maximum() / 3);
    QVERIFY(std::abs(d->simulation()->alpha(5) - ControlPanel::kAlphaMax / 3) < 0.01);
  }

  void couplingControlsAreOffWithoutCouplings() {
    // meeting-emotions couples nobody: the lock-step box and the phase-coupling slider are
    // disabled and unticked, and the spread line says why, rather than a tick that does nothing.
    StudioWindow w(test_options("meeting-emotions"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    QVERIFY(w.driver()->simulation()->scenario().couplings.empty());
    ControlPanel* c = w.controls();
    QVERIFY(!c->lockStep()->isEnabled());
    QVERIFY(!c->lockStep()->isChecked());
    QVERIFY(!c->couplingSlider()->isEnabled());
    QVERIFY(!c->lockStep()->toolTip().isEmpty());
  }

  void aSceneThatEndedLetsTheNextOnePlay() {
    // A scene that ran to its end pauses there; the next scene started (another scenario, or a
    // model learnt meanwhile) plays. One the user paused stays paused.
    StudioWindow w(test_options("follow-the-leader"));
    QVERIFY(w.waitUntilReady(60000));
    SceneDriver* driver = w.driver();
    QVERIFY(driver->playing());
    while (!driver->atEnd()) driver->advance(0.25);
    QVERIFY(!driver->playing() && driver->pausedAtEnd());
    QVERIFY(w.openScenario(QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/meeting-emotions.json")));
    QVERIFY(driver->playing());
    driver->pause();
    QVERIFY(w.openScenario(QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/follow-the-leader.json")));
    QVERIFY(!driver->playing());
  }

  // The Controls' Navigation box: the scenario's mode by default; choosing the planner restarts
  // the scene in planner mode, which walks as a Simulation with that mode does (and not as the
  // heading dynamics do); Reset and a new avatar count keep it, a different scenario starts in
  // its own (docs/gui.md, "What a restart keeps").
  void navigationToggleRunsThePlanner() {
    StudioWindow w(test_options("circle-swap"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    SceneDriver* d = w.driver();
    d->pause();
    ControlPanel* c = w.controls();
    QVERIFY(!d->scenario().navigation);  // circle-swap leaves it to NavigationParams: heading
    QCOMPARE(d->simulation()->navigation(), Navigation::heading);
    QCOMPARE(c->navigation()->currentData().toString(), QString("heading"));
    d->advance(1.0);
    const int planner = c->navigation()->findData(QStringLiteral("planner"));
    QVERIFY(planner >= 0);
    c->navigation()->setCurrentIndex(planner);
    Q_EMIT c->navigation()->activated(planner);  // as a user's choice does
    QCOMPARE(d->simulation()->navigation(), Navigation::planner);
    QCOMPARE(d->simulation()->time_s(), 0.0);  // restarted
    QVERIFY(!d->playing());                     // paused before, paused after
    d->advance(4.0);
    const Simulation* sim = d->simulation();
    const int steps = static_cast<int>(std::lround(sim->time_s() / sim->dt_s()));
    // The same scenario run directly in each mode, the same number of steps.
    const ModelData& data = w.modelData();
    SimulationOptions o;
    o.units_per_m = d->unitsPerMetre();
    o.navigation.mode = Navigation::planner;
    Simulation by_planner(*data.model, d->scenario(), *data.maps, o);
    o.navigation.mode = Navigation::heading;
    Simulation by_heading(*data.model, d->scenario(), *data.maps, o);
    for (int k = 0; k < steps; ++k) {
      by_planner.step(2);
      by_heading.step(2);
    }
    double off_planner = 0, off_heading = 0;
    for (int a = 0; a < sim->size(); ++a) {
      off_planner = std::max(off_planner, (sim->root_m(a) - by_planner.root_m(a)).norm());
      off_heading = std::max(off_heading, (sim->root_m(a) - by_heading.root_m(a)).norm());
    }
    qInfo("after %.2f s the scene's roots are at most %.3g m from the planner's, %.3g m from the heading dynamics'",
          sim->time_s(), off_planner, off_heading);
    // The same steps from the same start: only the order of floating-point sums between the
    // threads could differ, far below a millimetre.
    QVERIFY2(off_planner < 1e-6, qPrintable(QString::number(off_planner)));
    QVERIFY2(off_heading > 0.01, qPrintable(QString::number(off_heading)));  // the two modes walk apart
    // Reset and a new avatar count keep the user's mode.
    d->reset();
    QCOMPARE(d->simulation()->navigation(), Navigation::planner);
    const int n = d->simulation()->size() + 4;
    Q_EMIT c->avatarCountChosen(n);
    QCOMPARE(d->simulation()->size(), n);
    QCOMPARE(d->simulation()->navigation(), Navigation::planner);
    QCOMPARE(c->navigation()->currentData().toString(), QString("planner"));
    // A different scenario starts in its own mode, and the box shows it.
    QVERIFY(w.openScenario(QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/plaza.json")));
    QCOMPARE(d->simulation()->navigation(), Navigation::heading);
    QCOMPARE(c->navigation()->currentData().toString(), QString("heading"));
    // A scenario that asks for the planner starts in it.
    Scenario planned = d->scenario();
    planned.navigation = Navigation::planner;
    d->start(data, planned);
    QCOMPARE(c->navigation()->currentData().toString(), QString("planner"));
    const int heading = c->navigation()->findData(QStringLiteral("heading"));
    c->navigation()->setCurrentIndex(heading);
    Q_EMIT c->navigation()->activated(heading);
    QCOMPARE(d->simulation()->navigation(), Navigation::heading);
  }

  void inspectionTabsAreLegible_data() {
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    QTest::addRow("1024x700") << 1024 << 700;  // a laptop window
    QTest::addRow("1280x800") << 1280 << 800;  // the default
  }

  // Every inspection tab at the window's default layout: axis titles as long as their text
  // (QtCharts elides a title to its axis's length), every row label whole, the Delays and
  // Weights heat maps label at least every second row in a readable font, the units whole.
  // Each tab is saved in test_studio_images/ for a person to look at.
  void inspectionTabsAreLegible() {
    QFETCH(int, width);
    QFETCH(int, height);
    StudioWindow w(test_options("meeting-emotions"));
    w.resize(width, height);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    w.driver()->pause();
    auto* tabs = w.findChild<QTabWidget*>(QStringLiteral("inspection"));
    QVERIFY(tabs);
    w.sources()->setSignal(10);  // with the delayed copies
    w.weights()->setDifference(true);
    const auto axes_fit = [](QChart* chart, const QString& what) {
      const QRectF area = chart->plotArea();
      for (QAbstractAxis* axis : chart->axes()) {
        const double room = axis->orientation() == Qt::Horizontal ? area.width() : area.height();
        const double needed = QFontMetricsF(axis->titleFont()).horizontalAdvance(axis->titleText());
        QVERIFY2(needed <= room, qPrintable(QString("%1: axis title \"%2\" needs %3 px, its axis is %4 px")
                                                .arg(what, axis->titleText()).arg(needed).arg(room)));
      }
    };
    const auto labels_fit = [](const MatrixView* m, const QString& what, int most_step) {
      const QFontMetricsF fm(m->rowLabelFont());
      QVERIFY(m->rowLabelFont().pointSizeF() >= 8);  // readable on a laptop screen
      for (const QString& row : m->rowLabels())
        QVERIFY2(fm.horizontalAdvance(row) <= m->plotRect().left() - 4,
                 qPrintable(QString("%1: row label %2 wider than its margin").arg(what, row)));
      const double unit = QFontMetricsF(m->font()).horizontalAdvance(m->unit());
      QVERIFY2(unit <= m->width() - m->plotRect().right() - 3,
               qPrintable(QString("%1: unit \"%2\" cut").arg(what, m->unit())));
      // and the whole map, colour bar and unit included, within the dock's view
      const auto* dock_area = qobject_cast<const QScrollArea*>(m->window()->findChild<QDockWidget*>("synergies")->widget());
      QVERIFY(dock_area);
      QVERIFY2(m->mapTo(dock_area->viewport(), QPoint(m->width(), 0)).x() <= dock_area->viewport()->width(),
               qPrintable(QString("%1: its right edge is scrolled out of the dock").arg(what)));
      QVERIFY2(m->rowLabelStep() <= most_step,
               qPrintable(QString("%1: every %2th row labelled").arg(what).arg(m->rowLabelStep())));
    };
    for (int t = 0; t < tabs->count(); ++t) {
      tabs->setCurrentIndex(t);
      qInfo("%s: needs %d x %d", qPrintable(tabs->tabText(t)), tabs->widget(t)->minimumSizeHint().width(),
            tabs->widget(t)->minimumSizeHint().height());
      QTest::qWait(50);  // layout and paint
      keep_image(w.grab().toImage(), QStringLiteral("tab-%1-%2x%3.png").arg(tabs->tabText(t).replace(' ', '-')).arg(width).arg(height));
    }
    // The Controls fit their dock's width: no row cut off on the right (Reset, the sliders'
    // values, the second style box), so no sideways scrolling.
    auto* controls_area = qobject_cast<QScrollArea*>(w.controls()->parentWidget()->parentWidget());
    QVERIFY(controls_area);
    QVERIFY2(controls_area->horizontalScrollBar()->maximum() == 0,
             qPrintable(QString("the Controls need %1 px, their dock shows %2")
                            .arg(w.controls()->minimumSizeHint().width())
                            .arg(controls_area->viewport()->width())));
    for (const QWidget* child : w.controls()->findChildren<QWidget*>()) {
      if (!child->isVisible()) continue;
      const QRect box(child->mapTo(w.controls(), QPoint(0, 0)), child->size());
      QVERIFY2(box.right() < controls_area->viewport()->width(),
               qPrintable(QString("%1 \"%2\" ends at %3 px, the dock shows %4")
                              .arg(child->metaObject()->className(), child->objectName())
                              .arg(box.right())
                              .arg(controls_area->viewport()->width())));
    }
    tabs->setCurrentWidget(w.svr());
    QTest::qWait(50);
    axes_fit(w.svr()->chart(), "SVR fit");
    labels_fit(w.svr()->residuals(), "SVR residuals", 16);
    tabs->setCurrentWidget(w.delays());
    QTest::qWait(50);
    labels_fit(w.delays()->matrix(), "Delays", 2);
    tabs->setCurrentWidget(w.weights());
    QTest::qWait(50);
    labels_fit(w.weights()->matrix(), "Weights", 2);
    tabs->setCurrentWidget(w.sources());
    QTest::qWait(50);
    axes_fit(w.sources()->chart(), "Sources");
    QVERIFY(w.sources()->delaysCaption()->isVisible());
    tabs->setCurrentWidget(w.vaf());
    QTest::qWait(50);
    axes_fit(w.vaf()->chart(), "VAF");
  }

  void emotionControlsMorphTheSelectedAvatar() {
    StudioWindow w(test_options("lockstep-crowd"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));
    SceneDriver* d = w.driver();
    d->pause();
    ControlPanel* c = w.controls();
    d->select(3);
    c->refresh();
    c->applyToSelected()->setChecked(true);
    QVERIFY(!c->applyToAll()->isChecked());
    c->styleFrom()->setCurrentText("happy");
    Q_EMIT c->styleFrom()->activated(c->styleFrom()->currentIndex());
    c->styleTo()->setCurrentText("sad");
    Q_EMIT c->styleTo()->activated(c->styleTo()->currentIndex());
    const Simulation* sim = d->simulation();
    QCOMPARE(sim->style_from(3), std::string("happy"));
    QCOMPARE(sim->style_to(3), std::string("sad"));
    QCOMPARE(sim->style_from(2), std::string("normal"));
    c->emotionSlider()->setValue(c->emotionSlider()->maximum());
    QVERIFY(c->emotionOverride()->isChecked());
    d->advance(5.0);
    QVERIFY2(sim->emotion(3) > 0.95, qPrintable(QString::number(sim->emotion(3))));
    QVERIFY(sim->emotion(2) < 0.05);
    // Its colour is now sad's.
    const Rgb sad = style_colour("sad"), now = avatar_colour(*sim, 3);
    QVERIFY(std::abs(int(sad[2]) - int(now[2])) < 20);
  }

  void learnsFromSharedClipsAndFillsThePlots() {
    SYNERGY_REQUIRE_SHARED_DATA();
    StudioWindow w(test_options());
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.waitUntilReady(60000));
    QStringList files;
    for (const char* style : {"happy", "sad", "normal"})
      for (const std::string& f : test::bandai_clips(std::string("dataset-1_walk_") + style)) files << QString::fromStdString(f);
    for (const std::string& f : test::bandai_clips("dataset-2_walk-turn")) files << QString::fromStdString(f);
    QVERIFY(files.size() >= 5);
    w.data()->addFiles(files);
    w.data()->addFiles(files);  // duplicates ignored
    QCOMPARE(w.data()->files().size(), files.size());
    auto* balance = w.data()->findChild<QCheckBox*>("balance_styles");
    QVERIFY(balance && !balance->isChecked());
    balance->setChecked(true);
    // The window stays responsive while learning: the scene keeps stepping.
    int steps_while_learning = 0;
    {
      QObject counting;  // the connection ends with this scope, however the test leaves it
      connect(w.driver(), &SceneDriver::stepped, &counting, [&] {
        if (w.data()->learning()) ++steps_while_learning;
      });
      w.data()->learn();
      QVERIFY(w.data()->learning());
      QTRY_VERIFY_WITH_TIMEOUT(!w.data()->learning(), 120000);
    }
    QVERIFY2(steps_while_learning > 0, "the scene did not step while learning");
    QTRY_VERIFY_WITH_TIMEOUT(w.modelData().model && w.modelData().model->inputs.size() == static_cast<size_t>(files.size()), 60000);
    const Model& m = *w.modelData().model;
    QVERIFY(m.find_style("happy") >= 0 && m.find_style("sad") >= 0);
    QVERIFY(m.vaf > 0.9);
    QVERIFY(m.parameters.balance_styles);  // the check box reached the fit
    QCOMPARE(w.sources()->chart()->series().size(), 3);
    QCOMPARE(w.delays()->matrix()->values().rows(), m.signal_count());
    QVERIFY(w.svr()->residuals()->values().size() > 0);
    QTRY_VERIFY_WITH_TIMEOUT(w.sceneReady(), 30000);
    // A clip beside the model's reconstruction of its style.
    w.resize(1400, 900);
    auto* tabs = w.findChild<QTabWidget*>("inspection");
    for (int t = 0; t < tabs->count(); ++t)
      if (tabs->widget(t)->isAncestorOf(w.data())) tabs->setCurrentIndex(t);
    QVERIFY(w.data()->isVisible());
    w.data()->preview(0);
    ClipPreview* preview = w.data()->clipPreview();
    QVERIFY(preview->showing());
    QCOMPARE(QString::fromStdString(preview->comparison().style), w.data()->labels()[0]);
    QVERIFY2(preview->comparison().vaf > 0.85, qPrintable(QString::number(preview->comparison().vaf)));
    qInfo("%s: model VAF on its averaged cycle %.3f, the synergies fitted to it %.3f", preview->comparison().style.c_str(),
          preview->comparison().vaf, preview->fit().vaf);
    // The figure on the right is the synergies fitted to this clip: least squares over every
    // weight and mean, the style's own among them, so at least as close as the style.
    QVERIFY(preview->fit().vaf >= preview->comparison().vaf - 1e-12);
    keep_image(preview->view()->grabFramebuffer(), "test_studio_clip_preview.png");
    keep_image(w.data()->grab().toImage(), "test_studio_data_panel.png");
  }

  void learnSkipsTheUnusableClipAndSaysSo() {
    SYNERGY_REQUIRE_SHARED_DATA();
    StudioWindow w(test_options());
    QVERIFY(w.waitUntilReady(60000));
    const QString bandai = QString::fromStdString(test::bandai_dir()) + "/";
    w.data()->addFiles({bandai + "dataset-1_walk-back_normal_001.bvh", bandai + "dataset-1_walk_normal_001.bvh",
                        bandai + "dataset-1_walk_sad_001.bvh"});
    w.data()->setSourceCount(2);
    // A role set in the table reaches the learnt style (the other keeps its name's).
    QVERIFY(w.data()->setRole(2, "turn-left"));
    QVERIFY(!w.data()->setRole(2, "sideways"));
    // A relabelled clip's role follows its new label until a role is chosen for it.
    auto* table = w.data()->findChild<QTableWidget*>();
    QVERIFY(table);
    table->item(1, 1)->setText("turn-right-slow");
    QCOMPARE(w.data()->roles()[1], QString("turn-right"));
    table->item(1, 1)->setText("normal");
    QCOMPARE(w.data()->roles()[1], QString("straight"));
    table->item(2, 1)->setText("turn-right");  // chosen above: stays turn-left
    QCOMPARE(w.data()->roles()[2], QString("turn-left"));
    table->item(2, 1)->setText("sad");
    QSignalSpy learned(w.data(), &DataPanel::learned), messages(w.data(), &DataPanel::message);
    w.data()->learn();
    QTRY_COMPARE_WITH_TIMEOUT(learned.size(), 1, 120000);
    QStringList said;
    for (const auto& m : messages) said << m[0].toString();
    QCOMPARE(said, QStringList{"Skipped dataset-1_walk-back_normal_001.bvh: no accepted gait cycle to learn from (no "
                               "complete cycle: 1 touch-down(s) of the left foot)"});
    const auto m = learned[0][0].value<std::shared_ptr<const Model>>();
    QCOMPARE(m->inputs.size(), size_t(2));  // the clips used
    QCOMPARE(m->styles.size(), size_t(2));
    QVERIFY(m->styles[static_cast<size_t>(m->find_style("sad"))].role == StyleRole::turn_left);
    QVERIFY(m->styles[static_cast<size_t>(m->find_style("normal"))].role == StyleRole::straight);
  }

  void ownCaptureWalksInTheShowcase_data() {
    QTest::addColumn<QString>("clip");
    QTest::newRow("asf-amc") << "asf-amc/walking.amc";
    QTest::newRow("one bvh") << "bandai/dataset-1_walk_happy_001.bvh";
  }

  void ownCaptureWalksInTheShowcase() {
    // A model learnt from one clip (an ASF/AMC capture of another lab, or a single BVH walk: no
    // curved walks, not the styles of the bundled scenarios): the default scenario cannot run
    // with it, so the studio opens the showcase, says why, and the figure walks (pivot turning
    // on its circle) within 10 s.
    SYNERGY_REQUIRE_SHARED_DATA();
    QFETCH(QString, clip);
    StudioWindow w(test_options());
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.waitUntilReady(60000));
    w.data()->addFiles({QString::fromStdString(test::shared_data_dir() + "/") + clip});
    QCOMPARE(w.data()->roles(), QStringList{"straight"});
    QSignalSpy learned(w.data(), &DataPanel::learned);
    w.data()->learn();
    QTRY_COMPARE_WITH_TIMEOUT(learned.size(), 1, 120000);
    QElapsedTimer clock;
    clock.start();
    QTRY_VERIFY_WITH_TIMEOUT(w.sceneReady() && w.modelData().model->inputs.size() == 1, 60000);
    const Simulation* sim = w.driver()->simulation();
    QCOMPARE(QString::fromStdString(sim->scenario().name), QString("showcase"));
    QCOMPARE(sim->size(), 1);
    QVERIFY(sim->state().styles.pivots());
    const QString log = w.messages()->toPlainText();
    QVERIFY2(log.contains("meeting-emotions cannot run with this model") && log.contains("the showcase instead"), qPrintable(log));
    const Eigen::Vector2d start = sim->root_m(0);
    QTRY_VERIFY_WITH_TIMEOUT((sim->root_m(0) - start).norm() > 0.5, 10000);
    qInfo("the learnt model walks %.1f s after its maps were trained", clock.elapsed() / 1000.0);
    QVERIFY(clock.elapsed() < 10000);
    // Drawn where it walks.
    QVERIFY(wait_for_frame(w.view()));
    const Eigen::Vector3f root = w.scene()->root(0);
    const Eigen::Vector2d floor = floor_to_scene(sim->root_m(0), sim->model().up_axis);
    QVERIFY((Eigen::Vector2d(root.x(), root.z()) - floor).norm() < 0.3);
    keep_image(w.view()->grabFramebuffer(), "test_studio_own_capture_" + QString(QTest::currentDataTag()).replace(' ', '_') + ".png");
  }

  void addToModelFitsNewStylesOnTheOpenModel() {
    SYNERGY_REQUIRE_SHARED_DATA();
    StudioWindow w(test_options());
    QVERIFY(w.waitUntilReady(60000));
    const auto before = w.modelData().model;
    const QString bandai = QString::fromStdString(test::bandai_dir()) + "/";
    // A sideways walk under a label of its own, the one-step clip of the data README (no cycle:
    // skipped), and another neutral walk, which replaces the model's "normal".
    w.data()->addFiles({bandai + "dataset-1_walk-left_happy_001.bvh", bandai + "dataset-1_walk-back_normal_001.bvh",
                        bandai + "dataset-2_walk_normal_002.bvh"});
    auto* table = w.data()->findChild<QTableWidget*>();
    QVERIFY(table && table->rowCount() == 3);
    table->item(0, 1)->setText("sideways-test");
    QCOMPARE(table->item(2, 1)->text(), QString("normal"));
    QSignalSpy added(w.data(), &DataPanel::added), messages(w.data(), &DataPanel::message);
    w.data()->addToModel();
    QVERIFY(w.data()->learning());
    // added() comes from the watcher's finished signal, through the event loop: after
    // learning() turned false.
    QTRY_COMPARE_WITH_TIMEOUT(added.size(), 1, 120000);
    QVERIFY(!w.data()->learning());
    QCOMPARE(added[0][1].toInt(), 2);
    QStringList said;
    for (const auto& m : messages) said << m[0].toString();
    const QString all = said.join('\n');
    QVERIFY2(all.contains("Skipped dataset-1_walk-back_normal_001.bvh: no accepted gait cycle to learn from"), qPrintable(all));
    QVERIFY2(all.contains("Style normal replaced by the fit of its new clips: VAF 0.9"), qPrintable(all));
    QVERIFY2(QRegularExpression("Style sideways-test added: VAF 0\\.9[0-9]{3}").match(all).hasMatch(), qPrintable(all));
    // The scene runs the new model: its sources and delays, one style more, in the style boxes.
    QTRY_VERIFY_WITH_TIMEOUT(w.modelData().model != before && w.sceneReady(), 60000);
    const Model& m = *w.modelData().model;
    QVERIFY(m.sources == before->sources && m.delays == before->delays);
    QCOMPARE(m.styles.size(), before->styles.size() + 1);
    QCOMPARE(m.styles[static_cast<size_t>(m.find_style("normal"))].files,
             (std::vector<std::string>{"dataset-2_walk_normal_002.bvh"}));
    QCOMPARE(m.inputs.size(), before->inputs.size() + 2);
    QVERIFY(w.controls()->styleTo()->findText("sideways-test") >= 0);
    w.driver()->setStyles("normal", "sideways-test", -1);
    QCOMPARE(w.driver()->simulation()->style_to(0), std::string("sideways-test"));
    const double t0 = w.driver()->simulation()->time_s();
    w.driver()->advance(1.0);
    QVERIFY(w.driver()->simulation()->time_s() > t0);
  }

  void cancelledLearningLeavesTheModel() {
    SYNERGY_REQUIRE_SHARED_DATA();
    StudioWindow w(test_options());
    QVERIFY(w.waitUntilReady(60000));
    const auto before = w.modelData().model;
    QStringList files;
    for (const std::string& f : test::bandai_clips("dataset-1_walk")) files << QString::fromStdString(f);
    w.data()->addFiles(files);
    w.data()->learn();
    w.data()->cancel();
    // The outcome reaches the window through the event loop: cancelled (a learned model would
    // have said otherwise), and the model is the one before.
    QTRY_COMPARE_WITH_TIMEOUT(w.lastMessage(), QString("Learning cancelled"), kWaitMs);
    QVERIFY(!w.data()->learning());
    QCOMPARE(w.modelData().model, before);
  }

  void exportsAnAnimationThatReadsBack() {
    // File > Export animation…: the running scenario from its start, one avatar as BVH (read
    // back: 2 s at 25 fps, 51 frames, frame 0 the start) or every avatar as one glTF file; a
    // request that cannot be met says why and writes nothing.
    StudioWindow w(test_options("follow-the-leader"));
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    AnimationExport a;
    a.path = dir.filePath("leader.bvh").toStdString();
    a.avatar = 1;
    a.fps = 25;
    a.duration_s = 2;
    QVERIFY2(w.exportAnimation(a, false), qPrintable(w.lastMessage()));
    QVERIFY2(w.lastMessage().startsWith("Saved animation") && w.lastMessage().contains("avatar 1 at 25 fps, 51 frames"),
             qPrintable(w.lastMessage()));
    const Clip c = read_bvh(a.path);
    QCOMPARE(c.frame_count(), 51);
    QVERIFY(std::abs(c.frame_time_s - 0.04) < 1e-12);
    const Simulation* sim = w.driver()->simulation();
    const Eigen::Vector2d start = sim->scenario().avatars[1].start_m;  // the floor's x along X, y along -Z
    QVERIFY(std::abs(c.translation(0, 0).x() - start.x()) < 0.05 && std::abs(-c.translation(0, 0).z() - start.y()) < 0.05);
    a.path = dir.filePath("crowd.glb").toStdString();
    a.avatar = -1;
    QVERIFY2(w.exportAnimation(a, false), qPrintable(w.lastMessage()));
    QFile glb(QString::fromStdString(a.path));
    QVERIFY(glb.open(QIODevice::ReadOnly));
    QCOMPARE(glb.read(4), QByteArray("glTF"));
    QVERIFY(w.lastMessage().contains("every avatar"));

    a.path = dir.filePath("crowd.bvh").toStdString();
    QVERIFY(!w.exportAnimation(a, false));
    QVERIFY2(w.lastMessage().contains("crowd.bvh: a BVH file holds one figure"), qPrintable(w.lastMessage()));
    a.avatar = 7;
    QVERIFY(!w.exportAnimation(a, false));
    QVERIFY2(w.lastMessage().contains("no avatar 7: the scenario has 2"), qPrintable(w.lastMessage()));
    a.avatar = 0;
    a.path = dir.filePath("missing/walk.glb").toStdString();
    QVERIFY(!w.exportAnimation(a, false));
    QVERIFY2(w.lastMessage().contains("missing/walk.glb"), qPrintable(w.lastMessage()));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), (QStringList{"crowd.glb", "leader.bvh"}));
    QVERIFY(w.driver()->playing());  // the scene goes on
  }

  void exportsAVideoThatReadsBack() {
    StudioWindow w(test_options("follow-the-leader"));
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    VideoSettings s;
    s.path = dir.filePath("scene.mp4").toStdString();
    s.width = 320;
    s.height = 240;
    s.fps = 10;
    s.duration_s = 2;
    QVERIFY2(w.exportVideo(s, false), qPrintable(w.lastMessage()));
    cv::VideoCapture video(s.path);
    QVERIFY(video.isOpened());
    QCOMPARE(static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
    QCOMPARE(static_cast<int>(video.get(cv::CAP_PROP_FRAME_HEIGHT)), 240);
    const int frames = count_frames(video);
    QCOMPARE(frames, 20);
    QVERIFY(!QFile::exists(dir.filePath(".scene.partial.mp4")));

    // A codec that cannot be opened: a message naming the file, and no file left behind.
    s.path = dir.filePath("bad.mp4").toStdString();
    s.codec = "ZZZZ";
    QVERIFY(!w.exportVideo(s, false));
    QVERIFY2(w.lastMessage().contains("bad.mp4") && w.lastMessage().contains("codec"), qPrintable(w.lastMessage()));
    QVERIFY(!QFile::exists(dir.filePath("bad.mp4")));
    QVERIFY(!QFile::exists(dir.filePath(".bad.partial.mp4")));
  }

  void recordsTheLiveViewAtSimulatedTime() {
    StudioWindow w(test_options("lockstep-crowd"));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    const QString path = dir.filePath("live.mp4");
    SceneDriver* d = w.driver();
    d->pause();
    QVERIFY2(w.startRecording(path, 10), qPrintable(w.lastMessage()));
    // Two seconds of simulated time in small ticks, with a slider change in the middle.
    for (int k = 0; k < 20; ++k) {
      d->advance(0.1);
      if (k == 10) w.controls()->omegaSlider()->setValue(w.controls()->omegaSlider()->maximum());
    }
    const int frames = w.stopRecording();
    QVERIFY2(frames >= 20 && frames <= 21, qPrintable(QString::number(frames)));
    cv::VideoCapture video(path.toStdString());
    QVERIFY(video.isOpened());
    QCOMPARE(static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH)) % 2, 0);
    QCOMPARE(static_cast<int>(video.get(cv::CAP_PROP_FRAME_WIDTH)), w.view()->width() & ~1);
    const int read = count_frames(video);
    QCOMPARE(read, frames);
    QVERIFY(!QFile::exists(dir.filePath(".live.partial.mp4")));
    // Stopping before any frame leaves no file.
    QVERIFY(w.startRecording(dir.filePath("empty.mp4"), 10));
    QCOMPARE(w.stopRecording(), 0);
    QVERIFY(!QFile::exists(dir.filePath("empty.mp4")));
    QVERIFY(!QFile::exists(dir.filePath(".empty.partial.mp4")));
  }

  // A live recording whose writes fail part-way (a 64 KiB file-size limit, as a full disk: write(2)
  // fails with EFBIG) does not play back: it is removed, never put in place of an older file, and
  // the window says so.
  void failedRecordingLeavesNoBrokenFile() {
    StudioWindow w(test_options("lockstep-crowd"));
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    const QString path = dir.filePath("live.mkv");
    {
      QFile old(path);
      QVERIFY(old.open(QIODevice::WriteOnly));
      old.write("an older recording");
    }
    SceneDriver* d = w.driver();
    d->pause();
    rlimit before{};
    QVERIFY(::getrlimit(RLIMIT_FSIZE, &before) == 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    const rlimit small{64 * 1024, before.rlim_max};
    QVERIFY(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    int frames = -1;
    if (w.startRecording(path, 10, QStringLiteral("FFV1"))) {
      for (int k = 0; k < 20; ++k) d->advance(0.1);
      frames = w.stopRecording();
    }
    ::setrlimit(RLIMIT_FSIZE, &before);
    std::signal(SIGXFSZ, old_handler);
    QCOMPARE(frames, 0);
    QVERIFY2(w.lastMessage().startsWith(path + ": the recording could not be written (") &&
                 w.lastMessage().endsWith("; disk full?); no file was kept"),
             qPrintable(w.lastMessage()));
    QFile old(path);
    QVERIFY(old.open(QIODevice::ReadOnly));
    QCOMPARE(old.readAll(), QByteArray("an older recording"));
    QVERIFY(!QFile::exists(dir.filePath(".live.partial.mkv")));
  }

  void cancelledVideoIsFinalisedAndPlayable() {
    StudioWindow w(test_options("follow-the-leader"));
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    VideoSettings s;
    s.path = dir.filePath("cut.mp4").toStdString();
    s.width = 320;
    s.height = 240;
    s.fps = 10;
    s.duration_s = 5;
    const VideoResult r = export_video(w.modelData(), w.driver()->scenario(), s, [](int frame, int) { return frame < 7; });
    QVERIFY(r.cancelled);
    QCOMPARE(r.frames, 7);
    cv::VideoCapture video(s.path);
    QVERIFY(video.isOpened());
    const int frames = count_frames(video);
    QCOMPARE(frames, 7);
  }

  // Every file of the malformed corpus (tests/data/bad/: BVH, models, scenarios), a directory
  // and a named pipe, opened where the studio opens such files: the message shown is the
  // loader's own (file, line where it has one, reason), word for word, and the window carries on.
  void everyBadFileShowsItsLoadersMessage() {
    StudioWindow w(test_options());
    w.show();
    QVERIFY(w.waitUntilReady(60000));
    auto error_of = [](auto&& load) -> QString {
      try {
        load();
      } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
      }
      return {};
    };
    namespace fs = std::filesystem;
    const fs::path bad = test::test_data_dir() + "/bad";
    QTemporaryDir dir;
    const std::string fifo = dir.filePath("pipe.bvh").toStdString();
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    std::vector<std::string> captures = {fifo, dir.path().toStdString()};
    std::vector<std::string> models = {fifo, dir.path().toStdString()}, scenarios = models;
    for (const auto& e : fs::directory_iterator(bad))
      if (e.path().extension() == ".bvh") captures.push_back(e.path().string());
    for (const auto& e : fs::directory_iterator(bad / "models"))
      if (e.path().extension() == ".json" && e.path().filename() != "tiny.synergy.json") models.push_back(e.path().string());
    for (const auto& e : fs::directory_iterator(bad / "scenarios"))
      if (e.path().extension() == ".json" && e.path().filename() != "stiff.json") scenarios.push_back(e.path().string());
    QVERIFY(captures.size() >= 29 && models.size() >= 18 && scenarios.size() >= 14);
    // A capture: previewed in the Data panel (it is loaded to compare it with the model).
    for (const std::string& path : captures) {
      const QString expected = error_of([&] { read_bvh(path); });
      QVERIFY2(expected.startsWith(QString::fromStdString(path) + ":"), qPrintable(expected));
      w.data()->clearFiles();
      w.data()->addFiles({QString::fromStdString(path)});
      w.data()->preview(0);
      QCOMPARE(w.lastMessage(), expected);
    }
    for (const std::string& path : models) {
      const QString expected = error_of([&] { load_model(path); });
      QVERIFY2(expected.startsWith(QString::fromStdString(path) + ":"), qPrintable(expected));
      QVERIFY(!w.openModel(QString::fromStdString(path)));
      QCOMPARE(w.lastMessage(), expected);
    }
    // A scenario is checked against the model too (unknown_style.json loads, but the model has
    // no such style).
    const ModelData running = w.modelData();
    for (const std::string& path : scenarios) {
      const QString expected = error_of([&] { Simulation(*running.model, load_scenario(path), *running.maps); });
      QVERIFY2(expected.startsWith(QString::fromStdString(path) + ":"), qPrintable(expected));
      QVERIFY(!w.openScenario(QString::fromStdString(path)));
      QCOMPARE(w.lastMessage(), expected);
    }
    // The model and the scene it had are still there and walking.
    QCOMPARE(w.modelData().model, running.model);
    QVERIFY(w.sceneReady());
    const double t0 = w.driver()->simulation()->time_s();
    QTRY_VERIFY_WITH_TIMEOUT(w.driver()->simulation()->time_s() > t0, kWaitMs);
  }

  void badFilesAreReportedAndTheWindowCarriesOn() {
    StudioWindow w(test_options());
    w.show();
    QVERIFY(w.waitUntilReady(60000));
    QTemporaryDir dir;
    const QString bad_model = dir.filePath("broken.synergy.json");
    QFile f(bad_model);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"format\": \"synergy-model\", \"version\": 1");
    f.close();
    QVERIFY(!w.openModel(bad_model));
    QVERIFY2(w.lastMessage().contains("broken.synergy.json"), qPrintable(w.lastMessage()));
    QVERIFY(!w.openModel(dir.filePath("absent.synergy.json")));
    QVERIFY2(w.lastMessage().contains("absent.synergy.json"), qPrintable(w.lastMessage()));
    QVERIFY(!w.openScenario(dir.path()));  // a directory
    QVERIFY(!w.lastMessage().isEmpty());
    // Learning from a file that is not a capture: its error, the old model stays.
    const QString junk = dir.filePath("junk.bvh");
    QFile j(junk);
    QVERIFY(j.open(QIODevice::WriteOnly));
    j.write("HIERARCHY\nROOT Hips\n{\n");
    j.close();
    const auto before = w.modelData().model;
    w.data()->addFiles({junk});
    w.data()->learn();
    QTRY_VERIFY_WITH_TIMEOUT(w.lastMessage().contains("junk.bvh"), kWaitMs);
    QVERIFY(!w.data()->learning());
    QCOMPARE(w.modelData().model, before);
    // Still running.
    const double t0 = w.driver()->simulation()->time_s();
    QTRY_VERIFY_WITH_TIMEOUT(w.driver()->simulation()->time_s() > t0, kWaitMs);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(VtkView::defaultFormat());
  QApplication app(argc, argv);
  TestStudio test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_studio.moc"
