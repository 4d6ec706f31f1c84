// A scripted walkthrough of the studio, as a user goes through it: the real window at a laptop's
// size (1024x700) and a large one (1600x1000), every inspection tab clicked, every bundled
// scenario chosen from the Controls' box with the keyboard, the controls used with mouse and
// keyboard, Reset, an avatar count typed in, an avatar picked in the 3D view while paused. After
// each step: the state rule of docs/gui.md ("What a restart keeps"), no widget cut off (nothing
// narrower than it needs, nothing outside its dock, no dock scrolling sideways), and every
// avatar's feet and head inside the 3D view for the scenario's whole duration. A screenshot of
// each step goes to test_walkthrough_images/ in the working directory for a person to look at.
#include <QAbstractButton>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QStatusBar>
#include <QStyle>
#include <QStyleOption>
#include <QStyleOptionSlider>
#include <QSurfaceFormat>
#include <QTabBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QtTest>
#include <cmath>
#include <vtkRenderer.h>

#include "control_panel.h"
#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "phase_portrait.h"
#include "render/crowd_scene.h"
#include "scene_driver.h"
#include "studio_window.h"
#include "vtk_view.h"

using namespace synergy;

namespace {

constexpr int kWaitMs = 60000;

QString keep_image(const QImage& image, const QString& name) {
  QDir dir = QDir::current();
  dir.mkpath(QStringLiteral("test_walkthrough_images"));
  const QString path = dir.absoluteFilePath(QStringLiteral("test_walkthrough_images/") + name);
  image.save(path);
  return path;
}

bool wait_for_frame(VtkView* view) {
  QSignalSpy painted(view, &VtkView::framePainted);
  view->update();
  return painted.wait(kWaitMs);
}

// The item view (a table, a text area) whose viewport holds `w`, if any: such views scroll
// their own contents, so what they hold may be partly out of sight by design.
bool inside_item_view(const QWidget* w, const QWidget* dock) {
  for (const QWidget* p = w->parentWidget(); p && p != dock; p = p->parentWidget())
    if (const auto* area = qobject_cast<const QAbstractScrollArea*>(p);
        area && !qobject_cast<const QScrollArea*>(p) && area->viewport()->isAncestorOf(w))
      return true;
  return false;
}

// What is cut off in the window now: a dock outside the window, a dock that scrolls sideways,
// a widget narrower than it needs (its text or its parts clipped), a widget outside its dock
// (or, in a scrolling dock, outside the dock's width), a label whose one-line text is wider
// than the label.
QStringList cut_off(const QMainWindow& window) {
  QStringList out;
  const auto name = [](const QWidget* w) {
    QString text;
    if (const auto* b = qobject_cast<const QAbstractButton*>(w)) text = b->text();
    if (const auto* l = qobject_cast<const QLabel*>(w)) text = l->text().left(40);
    return QStringLiteral("%1 %2 \"%3\"").arg(w->metaObject()->className(), w->objectName(), text);
  };
  for (const QDockWidget* dock : window.findChildren<QDockWidget*>()) {
    if (!dock->isVisible()) continue;
    const QRect in_window(dock->mapTo(&window, QPoint(0, 0)), dock->size());
    if (!window.rect().contains(in_window)) out << dock->objectName() + QStringLiteral(": outside the window");
    for (const QScrollArea* area : dock->findChildren<QScrollArea*>())
      if (area->isVisible() && area->horizontalScrollBar()->maximum() > 0)
        out << QStringLiteral("%1: %2 scrolls sideways (its contents need %3 px, it shows %4)")
                   .arg(dock->objectName(), area->widget()->metaObject()->className())
                   .arg(area->widget()->width())
                   .arg(area->viewport()->width());
    for (const QWidget* w : dock->findChildren<QWidget*>()) {
      if (!w->isVisible() || w->isWindow() || w->width() <= 0 || inside_item_view(w, dock)) continue;
      // Qt's own parts (a dock's title buttons, a tab bar's scroll arrows) are Qt's to size.
      if (qobject_cast<const QScrollBar*>(w) || w->objectName().startsWith(QLatin1String("qt_")) ||
          qobject_cast<const QTabBar*>(w->parentWidget()))
        continue;
      // The scroll area (below the dock) whose contents hold w: w may scroll down in it, not sideways.
      const QScrollArea* area = nullptr;
      for (const QWidget* p = w->parentWidget(); p && p != dock && !area; p = p->parentWidget())
        if (const auto* a = qobject_cast<const QScrollArea*>(p); a && a->widget() && a->widget()->isAncestorOf(w)) area = a;
      const QSize need = w->minimumSizeHint();
      if (w->sizePolicy().horizontalPolicy() != QSizePolicy::Ignored && need.width() > 0 &&
          w->width() < need.width() && w->minimumWidth() == 0 && !qobject_cast<const QScrollArea*>(w) &&
          !qobject_cast<const QAbstractScrollArea*>(w->parentWidget()))
        out << QStringLiteral("%1: %2 px wide, needs %3").arg(name(w)).arg(w->width()).arg(need.width());
      if (area) {
        const QRect box(w->mapTo(area->viewport(), QPoint(0, 0)), w->size());
        if (box.left() < 0 || box.right() >= area->viewport()->width())
          out << QStringLiteral("%1: x %2..%3, its scroll area shows 0..%4").arg(name(w)).arg(box.left()).arg(box.right()).arg(area->viewport()->width() - 1);
      } else {
        const QRect box(w->mapTo(dock, QPoint(0, 0)), w->size());
        if (!dock->rect().contains(box)) out << QStringLiteral("%1: outside its dock %2").arg(name(w), dock->objectName());
      }
      if (const auto* l = qobject_cast<const QLabel*>(w);
          l && !l->wordWrap() && l->pixmap().isNull() && l->textFormat() != Qt::RichText && !Qt::mightBeRichText(l->text()) &&
          l->sizePolicy().horizontalPolicy() != QSizePolicy::Ignored) {
        int widest = 0;
        for (const QString& line : l->text().split(QLatin1Char('\n'))) widest = std::max(widest, l->fontMetrics().horizontalAdvance(line));
        if (widest > l->contentsRect().width() + 1)
          out << QStringLiteral("%1: text needs %2 px, shows %3").arg(name(l)).arg(widest).arg(l->contentsRect().width());
      }
    }
  }
  return out;
}

// The display point (pixels from the view's lower left) of a point in scene units.
Eigen::Vector2d to_display(vtkRenderer* renderer, const Eigen::Vector3f& p) {
  double world[4] = {p.x(), p.y(), p.z(), 1}, d[3];
  renderer->SetWorldPoint(world);
  renderer->WorldToDisplay();
  renderer->GetDisplayPoint(d);
  return {d[0], d[1]};
}

// A click where `fraction` of a slider's groove is (0: its left end, 1: its right end).
QPoint on_groove(const QSlider* s, double fraction) {
  QStyleOptionSlider option;
  option.initFrom(s);
  option.orientation = s->orientation();
  option.minimum = s->minimum();
  option.maximum = s->maximum();
  const QRect groove = s->style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderGroove, s);
  const QRect handle = s->style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderHandle, s);
  const double left = groove.left() + handle.width() / 2.0, right = groove.right() - handle.width() / 2.0;
  return {static_cast<int>(std::lround(left + fraction * (right - left))), groove.center().y()};
}

// A point on a check box's box (a click beside its text, in the widget's empty right part, does nothing).
QPoint on_box(const QCheckBox* box) {
  QStyleOptionButton option;
  option.initFrom(box);
  return box->style()->subElementRect(QStyle::SE_CheckBoxIndicator, &option, box).center();
}

double slider_value(const QSlider* s, double lo, double hi) { return lo + (hi - lo) * s->value() / s->maximum(); }

}  // namespace

// Fails the test (with every finding) if anything is cut off in `window`, at `where`.
#define EXPECT_NOTHING_CUT(window, where)                                                                  \
  do {                                                                                                    \
    const QStringList cut = cut_off(window);                                                              \
    QVERIFY2(cut.isEmpty(), qPrintable(QString(where) + QStringLiteral(": ") + cut.join(QStringLiteral("; ")))); \
  } while (0)

class TestWalkthrough : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void initTestCase() {
    if (QGuiApplication::platformName() != QLatin1String("xcb"))
      QSKIP("the studio's 3D view needs the xcb platform: run under xvfb-run with QT_QPA_PLATFORM=xcb (scripts/check does)");
  }

  void walkthrough_data() {
    QTest::addColumn<int>("width");
    QTest::addColumn<int>("height");
    QTest::addRow("1024x700") << 1024 << 700;
    QTest::addRow("1600x1000") << 1600 << 1000;
  }

  void walkthrough() {
    QFETCH(int, width);
    QFETCH(int, height);
    StudioOptions options;
    options.resources = SYNERGY_RESOURCES_DIR;
    options.restore_settings = false;
    StudioWindow w(options);
    w.resize(width, height);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY2(w.waitUntilReady(kWaitMs), qPrintable(w.lastMessage()));
    QCOMPARE(w.size(), QSize(width, height));  // nothing forces the window wider
    ControlPanel* c = w.controls();
    SceneDriver* d = w.driver();
    VtkView* view = w.view();
    const ModelData model = w.modelData();
    const QString size = QStringLiteral("%1x%2").arg(width).arg(height);
    int shots = 0;
    const auto snap = [&](const QString& what) {
      const bool painted = wait_for_frame(view);
      keep_image(w.grab().toImage(), QStringLiteral("%1-%2-%3.png").arg(size).arg(++shots, 2, 10, QLatin1Char('0')).arg(what));
      return painted;
    };
    QTest::qWait(100);  // the first layout pass
    EXPECT_NOTHING_CUT(w, QStringLiteral("at start"));
    QVERIFY2(view->width() >= 320 && view->height() >= height / 2,
             qPrintable(QStringLiteral("the 3D view is %1x%2").arg(view->width()).arg(view->height())));
    QVERIFY(snap(QStringLiteral("start")));

    // Every inspection tab, clicked on its tab.
    auto* tabs = w.findChild<QTabWidget*>(QStringLiteral("inspection"));
    QVERIFY(tabs);
    for (int t = 0; t < tabs->count(); ++t) {
      QTest::mouseClick(tabs->tabBar(), Qt::LeftButton, {}, tabs->tabBar()->tabRect(t).center());
      QCOMPARE(tabs->currentIndex(), t);
      QTest::qWait(50);
      EXPECT_NOTHING_CUT(w, QStringLiteral("tab ") + tabs->tabText(t));
      if (t == 0) {  // the Data tab's file list shows several files at once
        auto* table = tabs->widget(t)->findChild<QTableWidget*>();
        QVERIFY(table);
        const int row = table->verticalHeader()->defaultSectionSize();
        QVERIFY2(table->viewport()->height() >= 4 * row,
                 qPrintable(QStringLiteral("the file list shows %1 rows").arg(table->viewport()->height() / double(row), 0, 'f', 1)));
      }
      QVERIFY(snap(QStringLiteral("tab-") + tabs->tabText(t).replace(QLatin1Char(' '), QLatin1Char('-'))));
    }
    QTest::mouseClick(tabs->tabBar(), Qt::LeftButton, {}, tabs->tabBar()->tabRect(1).center());  // Sources

    // Every bundled scenario, from the Controls' box with the keyboard.
    QComboBox* box = c->scenarioBox();
    QVERIFY(box->count() >= 9);
    box->setFocus();
    if (box->currentIndex() != 0) QTest::keyClick(box, Qt::Key_Home);
    for (int i = 0; i < box->count(); ++i) {
      if (i > 0) QTest::keyClick(box, Qt::Key_Down);
      QCOMPARE(box->currentIndex(), i);
      const QString name = box->currentText();
      const Scenario scenario = load_scenario(box->currentData().toString().toStdString());
      QVERIFY2(d->running() && d->scenario().name == scenario.name, qPrintable(name + ": " + w.lastMessage()));
      // A different scenario starts with its own settings (the user's of the one before are gone).
      const Simulation own(*model.model, scenario, *model.maps, SimulationOptions{});
      const Simulation* sim = d->simulation();
      QCOMPARE(sim->size(), own.size());
      QVERIFY2(sim->time_s() < 1.0, qPrintable(QStringLiteral("%1: starts at %2 s").arg(name).arg(sim->time_s())));
      QCOMPARE(d->alpha(), own.alpha(0));
      QCOMPARE(d->omegaScale(), 1.0);
      QVERIFY(!d->emotion().has_value() && !c->emotionOverride()->isChecked());
      QCOMPARE(d->navigation(), own.navigation());
      QCOMPARE(d->couplingOn(), own.coupling_on());
      QCOMPARE(c->lockStep()->isChecked(), own.coupling_on() && !own.couplings().empty());  // none: unticked, disabled
      QVERIFY(std::abs(slider_value(c->alphaSlider(), 0, ControlPanel::kAlphaMax) - own.alpha(0)) < 0.002);
      QVERIFY(std::abs(slider_value(c->omegaSlider(), ControlPanel::kOmegaScaleMin, ControlPanel::kOmegaScaleMax) - 1) < 0.002);
      QCOMPARE(c->navigation()->currentData().toString(),
               QString(own.navigation() == Navigation::planner ? "planner" : "heading"));
      EXPECT_NOTHING_CUT(w, name);
      QVERIFY(snap(name + QStringLiteral("-start")));

      // The whole scenario in view: every avatar's feet and head inside the 3D view at every
      // quarter second, under the default camera, until the scene pauses at its end.
      d->pause();
      vtkRenderer* renderer = view->renderer();
      const int vw = view->width(), vh = view->height();
      int out = 0;
      double first_out = -1, margin = 1e9;
      QSignalSpy finished(d, &SceneDriver::finished);
      for (int k = 0; finished.isEmpty() && k < 100000; ++k) {
        d->advance(0.25);
        for (int a = 0; a < sim->size(); ++a) {
          const Eigen::Vector3f r = w.scene()->root(a);
          for (const float y : {0.0f, 1.75f}) {
            const Eigen::Vector2d p = to_display(renderer, Eigen::Vector3f(r.x(), y, r.z()));
            margin = std::min({margin, p.x(), vw - p.x(), p.y(), vh - p.y()});
            if (p.x() < 0 || p.x() > vw || p.y() < 0 || p.y() > vh) {
              if (out++ == 0) first_out = sim->time_s();
            }
          }
        }
      }
      qInfo("%s: %d avatars, %.0f s in a %dx%d view: closest to its edge %.0f px", qPrintable(name), sim->size(),
            sim->time_s(), vw, vh, margin);
      QCOMPARE(finished.count(), 1);
      QVERIFY2(out == 0, qPrintable(QStringLiteral("%1: an avatar leaves the %2x%3 view at %4 s (%5 points out)")
                                        .arg(name).arg(vw).arg(vh).arg(first_out).arg(out)));
      QVERIFY(!d->playing() && d->atEnd());
      QVERIFY2(w.lastMessage().contains(QStringLiteral("ended")), qPrintable(w.lastMessage()));
      QVERIFY(snap(name + QStringLiteral("-end")));

      // The controls, with the mouse and the keyboard. A click on a slider's track puts the
      // handle there.
      QTest::mouseClick(c->alphaSlider(), Qt::LeftButton, {}, on_groove(c->alphaSlider(), 0.8));
      const double alpha = d->alpha();
      QVERIFY2(std::abs(alpha - 0.8 * ControlPanel::kAlphaMax) < 0.05, qPrintable(QStringLiteral("alpha %1").arg(alpha)));
      c->omegaSlider()->setFocus();
      QTest::keyClick(c->omegaSlider(), Qt::Key_PageUp);  // a tenth of the range
      const double omega = d->omegaScale();
      QVERIFY2(std::abs(omega - (1 + 0.1 * (ControlPanel::kOmegaScaleMax - ControlPanel::kOmegaScaleMin))) < 0.002,
               qPrintable(QStringLiteral("omega scale %1").arg(omega)));
      QTest::mouseClick(c->emotionOverride(), Qt::LeftButton, {}, on_box(c->emotionOverride()));
      QVERIFY(d->emotion().has_value());
      const bool coupled = c->lockStep()->isEnabled();
      QCOMPARE(coupled, !sim->couplings().empty());
      if (coupled) {
        QTest::mouseClick(c->lockStep(), Qt::LeftButton, {}, on_box(c->lockStep()));
        QCOMPARE(d->couplingOn(), !own.coupling_on());
      }
      EXPECT_NOTHING_CUT(w, name + QStringLiteral(" with the controls changed"));

      // Reset starts the scene over and keeps what the user set.
      QTest::mouseClick(c->resetButton(), Qt::LeftButton);
      sim = d->simulation();
      QVERIFY(sim->time_s() < 0.5);
      QCOMPARE(d->alpha(), alpha);
      QCOMPARE(sim->alpha(0), alpha);
      QCOMPARE(d->omegaScale(), omega);
      QVERIFY(d->emotion().has_value() && c->emotionOverride()->isChecked());
      QCOMPARE(d->couplingOn(), coupled ? !own.coupling_on() : own.coupling_on());
      QVERIFY(std::abs(slider_value(c->alphaSlider(), 0, ControlPanel::kAlphaMax) - alpha) < 0.002);

      // A new count, typed into the Avatars box: one restart, the settings kept.
      if (c->avatarCount()->isEnabled()) {
        QVERIFY(scenario.generator.has_value());
        const int n = std::max(2, sim->size() - 2);
        QSignalSpy started(d, &SceneDriver::started);
        c->avatarCount()->setFocus();
        c->avatarCount()->selectAll();
        QTest::keyClicks(c->avatarCount(), QString::number(n));
        QTest::keyClick(c->avatarCount(), Qt::Key_Return);
        box->setFocus();  // focus leaves the box: editingFinished again, no second restart
        QTest::qWait(20);
        QCOMPARE(started.count(), 1);
        sim = d->simulation();
        QCOMPARE(sim->size(), n);
        QCOMPARE(d->alpha(), alpha);
        QCOMPARE(d->omegaScale(), omega);
        QVERIFY2(w.lastMessage().contains(QStringLiteral("%1 avatars").arg(n)), qPrintable(w.lastMessage()));
      } else {
        QVERIFY(!scenario.generator.has_value());
      }

      // Paused, an avatar picked in the view: the Controls and the Oscillators panel show it at
      // once, without a step.
      if (d->playing()) QTest::mouseClick(c->playButton(), Qt::LeftButton);
      QVERIFY(!d->playing());
      QVERIFY(wait_for_frame(view));
      // The avatar to pick: not the selected one, the one whose root is furthest on screen from
      // every other's (picking takes the nearest root to the click).
      int pick = -1;
      double clearest = -1;
      for (int a = 0; a < sim->size(); ++a) {
        if (a == d->selected()) continue;
        const Eigen::Vector2d p = to_display(view->renderer(), w.scene()->root(a));
        double nearest = 1e9;
        for (int b = 0; b < sim->size(); ++b)
          if (b != a) nearest = std::min(nearest, (to_display(view->renderer(), w.scene()->root(b)) - p).norm());
        if (nearest > clearest) {
          clearest = nearest;
          pick = a;
        }
      }
      QVERIFY2(clearest > 3, qPrintable(QStringLiteral("%1: every avatar within 3 px of another on screen").arg(name)));
      const double t_paused = sim->time_s();
      const Eigen::Vector2d at = to_display(view->renderer(), w.scene()->root(pick));
      QTest::mouseClick(view, Qt::LeftButton, {}, QPoint(static_cast<int>(at.x()), view->height() - 1 - static_cast<int>(at.y())));
      QCOMPARE(d->selected(), pick);
      QCOMPARE(sim->time_s(), t_paused);
      QCOMPARE(w.portraits()->avatarLabel(), QStringLiteral("avatar #%1").arg(pick));
      QVERIFY(!w.portraits()->history(0).empty());
      const Eigen::Vector2d shown = w.portraits()->history(0).back();
      const Eigen::Vector2d state = (*model.maps)[0].normalise(sim->oscillators(pick)[0], sim->omega0(pick));
      QVERIFY2((shown - state).norm() < 1e-9, "the Oscillators panel shows another avatar's state");
      EXPECT_NOTHING_CUT(w, name + QStringLiteral(" paused"));
      QVERIFY(snap(name + QStringLiteral("-picked")));
      box->setFocus();
    }

    // A long error: the status bar's line fits (its middle elided), the tooltip and the
    // Messages panel hold it whole.
    const QString error = QStringLiteral("/home/someone/captures/a/long/path/to/a/capture/session/walk_%1.bvh:1234: ")
                              .arg(QString(40, QLatin1Char('x'))) + QStringLiteral("expected a number of channels, found \"six\"");
    w.report(error, true);
    const QString line = w.statusBar()->currentMessage();
    int room = w.statusBar()->width();  // less the permanent readout (avatars, time, fps) beside it
    for (const QLabel* label : w.statusBar()->findChildren<QLabel*>())
      if (label->isVisible()) room -= label->width();
    QVERIFY2(w.statusBar()->fontMetrics().horizontalAdvance(line) <= room, qPrintable(line));
    QVERIFY2(line.startsWith(QStringLiteral("/home/someone")) && line.endsWith(QStringLiteral("found \"six\"")), qPrintable(line));
    QCOMPARE(w.statusBar()->toolTip(), error);
    QVERIFY(w.messages()->toPlainText().contains(error));
    QVERIFY(snap(QStringLiteral("long-error")));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(VtkView::defaultFormat());
  QApplication app(argc, argv);
  TestWalkthrough test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_walkthrough.moc"
