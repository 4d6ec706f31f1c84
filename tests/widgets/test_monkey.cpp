// GUI monkey test: thousands of random actions on the studio (sliders, buttons, check boxes,
// scenario switches, avatar counts, picking, good and bad files, learning started and cancelled,
// plot exports, short video exports and recordings) with a fixed seed. The window must survive
// every one, keep running its scene, and never hand the renderer a non-finite point.
#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QtTest>
#include <random>

#include "control_panel.h"
#include "data_panel.h"
#include "render/crowd_scene.h"
#include "render/video_export.h"
#include "scene_driver.h"
#include "studio_window.h"
#include "synergy_panels.h"
#include "test_support.h"
#include "vtk_view.h"

using namespace synergy;

class TestMonkey : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    if (QGuiApplication::platformName() != QLatin1String("xcb"))
      QSKIP("the studio's 3D view needs the xcb platform: run under xvfb-run with QT_QPA_PLATFORM=xcb (scripts/check does)");
  }

  void thousandsOfRandomActions() {
    StudioOptions options;
    options.resources = SYNERGY_RESOURCES_DIR;
    options.restore_settings = false;
    StudioWindow w(options);
    w.resize(1280, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(60000), qPrintable(w.lastMessage()));

    QTemporaryDir dir;
    const QString bad_model = dir.filePath("bad.synergy.json");
    {
      QFile f(bad_model);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("{\"format\": \"synergy-model\", \"version\": 99}");
    }
    const QString bad_bvh = dir.filePath("bad.bvh");
    {
      QFile f(bad_bvh);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 nan\n");
    }
    QStringList clips;
    for (const std::string& c : test::bandai_clips("dataset-1_walk_happy")) clips << QString::fromStdString(c);
    for (const std::string& c : test::bandai_clips("dataset-1_walk_sad")) clips << QString::fromStdString(c);

    ControlPanel* c = w.controls();
    QList<QSlider*> sliders = c->findChildren<QSlider*>();
    QList<QAbstractButton*> buttons;
    for (QAbstractButton* b : c->findChildren<QAbstractButton*>()) buttons << b;
    QList<QComboBox*> combos = c->findChildren<QComboBox*>();
    QSpinBox* avatars = c->findChild<QSpinBox*>();
    QVERIFY(sliders.size() >= 5 && buttons.size() >= 8 && combos.size() >= 3 && avatars);

    std::mt19937 rng(20261213);
    auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
    const int actions = qEnvironmentVariableIntValue("SYNERGY_MONKEY_ACTIONS") > 0
                            ? qEnvironmentVariableIntValue("SYNERGY_MONKEY_ACTIONS")
                            : 2000;
    int learned = 0, exported = 0;
    for (int k = 0; k < actions; ++k) {
      const int what = pick(100);
      if (what < 35) {
        QSlider* s = sliders[pick(static_cast<int>(sliders.size()))];
        s->setValue(pick(s->maximum() + 1));
      } else if (what < 55) {
        QAbstractButton* b = buttons[pick(static_cast<int>(buttons.size()))];
        if (b->text() == QLatin1String("Reset view") || b->isEnabled()) b->click();
      } else if (what < 63) {
        QComboBox* box = combos[pick(static_cast<int>(combos.size()))];
        if (box->count() > 0) {
          box->setCurrentIndex(pick(box->count()));
          Q_EMIT box->activated(box->currentIndex());
        }
      } else if (what < 66) {
        if (avatars->isEnabled()) {
          avatars->setValue(1 + pick(60));
          Q_EMIT avatars->editingFinished();
        }
      } else if (what < 74) {
        QTest::mouseClick(w.view(), Qt::LeftButton, {}, QPoint(pick(w.view()->width()), pick(w.view()->height())));
      } else if (what < 78) {
        const QPoint from(pick(w.view()->width()), pick(w.view()->height()));
        QTest::mousePress(w.view(), Qt::LeftButton, {}, from);
        QTest::mouseMove(w.view(), from + QPoint(pick(80) - 40, pick(80) - 40));
        QTest::mouseRelease(w.view(), Qt::LeftButton, {}, from + QPoint(30, 10));
      } else if (what < 80) {
        QVERIFY(!w.openModel(bad_model));
      } else if (what < 81) {
        QVERIFY(!w.openScenario(bad_bvh));
      } else if (what < 84) {
        // Learning: started, sometimes cancelled at once, sometimes with a bad file mixed in.
        if (!w.data()->learning() && !clips.isEmpty()) {
          w.data()->clearFiles();
          w.data()->addFiles(clips.mid(0, 1 + pick(static_cast<int>(clips.size()))));
          if (pick(3) == 0) w.data()->addFiles({bad_bvh});
          w.data()->learn();
          if (pick(2) == 0) w.data()->cancel();
          ++learned;
        }
      } else if (what < 87) {
        PlotPanel* panels[] = {w.sources(), w.delays(), w.weights(), w.vaf(), w.svr()};
        const char* ext[] = {"png", "svg", "csv", "gif"};
        QString error;
        panels[pick(5)]->exportTo(dir.filePath(QStringLiteral("plot%1.%2").arg(k).arg(ext[pick(4)])), &error);
      } else if (what < 88) {
        if (w.sceneReady()) {
          VideoSettings s;
          s.path = dir.filePath(QStringLiteral("v%1.mp4").arg(k)).toStdString();
          s.width = 160;
          s.height = 120;
          s.fps = 5;
          s.duration_s = 0.6 + pick(3);
          s.codec = pick(4) == 0 ? "ZZZZ" : "avc1";
          w.exportVideo(s, false);
          ++exported;
        }
      } else if (what < 89) {
        if (w.sceneReady() && w.startRecording(dir.filePath(QStringLiteral("r%1.mp4").arg(k)), 10)) {
          w.driver()->advance(0.3);
          w.stopRecording();
        }
      } else {
        // Let the scene and the event loop run a little (an action like the others: no check
        // depends on what happens in that time).
        QTest::qWait(1 + pick(15));
      }
      if (k % 50 == 0) QApplication::processEvents();
      // The drawn figures are always finite.
      if (const Simulation* sim = w.driver()->simulation(); sim && k % 25 == 0) {
        for (int a = 0; a < w.scene()->avatars(); ++a)
          QVERIFY2(w.scene()->root(a).allFinite(), qPrintable(QString("action %1: avatar %2 not finite").arg(k).arg(a)));
      }
    }
    w.data()->cancel();
    w.data()->waitForLearning();
    QTRY_VERIFY_WITH_TIMEOUT(w.sceneReady(), 60000);
    // Still alive: the scene steps when played (however slowly a loaded machine draws).
    w.driver()->play();
    const double t0 = w.driver()->simulation()->time_s();
    QTRY_VERIFY_WITH_TIMEOUT(w.driver()->simulation()->time_s() > t0, 60000);
    qInfo("%d random actions: %d learning runs started, %d video exports", actions, learned, exported);
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(VtkView::defaultFormat());
  QApplication app(argc, argv);
  TestMonkey test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_monkey.moc"
