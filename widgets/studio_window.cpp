#include "studio_window.h"

#include <algorithm>

#include <QApplication>
#include <QCloseEvent>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QtConcurrent/QtConcurrentRun>

#include "about_panel.h"
#include "control_panel.h"
#include "data_panel.h"
#include "live_recorder.h"
#include "phase_portrait.h"
#include "render/crowd_scene.h"
#include "render/video_export.h"
#include "scene_driver.h"
#include "synergy_panels.h"
#include "synthesis/synthesis.h"
#include "vtk_view.h"

namespace synergy {

namespace {
constexpr int kMaxRecent = 8;
const char* const kDefaultScenario = "meeting-emotions";
}  // namespace

StudioWindow::StudioWindow(const StudioOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options) {
  setWindowTitle(tr("Synergy Studio"));
  setObjectName(QStringLiteral("StudioWindow"));
  view_ = new VtkView(this);
  view_->setMinimumSize(320, 240);
  setCentralWidget(view_);
  scene_ = std::make_unique<CrowdScene>(view_->renderer());
  driver_ = new SceneDriver(this);
  driver_->setScene(scene_.get());

  recorder_ = new LiveRecorder(driver_, view_, this);
  connect(recorder_, &LiveRecorder::failed, this, [this](const QString& m) { report(m, true); });
  buildDocks();
  buildMenus();
  status_ = new QLabel(this);
  statusBar()->addPermanentWidget(status_);

  connect(driver_, &SceneDriver::stepped, this, &StudioWindow::onStepped);
  connect(driver_, &SceneDriver::started, this, [this] {
    portraits_->clearHistory();
    showSelectedOscillators();  // the start state, before the first step (a paused scene shows it)
    view_->requestRender();
  });
  connect(driver_, &SceneDriver::error, this, [this](const QString& m) { report(m, true); });
  connect(driver_, &SceneDriver::redrawn, view_, &VtkView::requestRender);
  connect(view_, &VtkView::clicked, this, [this](QPoint p) {
    const double ratio = view_->devicePixelRatioF();
    const int picked = scene_->pick(p.x() * ratio, (view_->height() - p.y() - 1) * ratio);
    if (picked >= 0) {
      driver_->select(picked);
      if (controls_->cameraMode()->currentIndex() == 2) scene_->setFramedAvatar(picked);  // the close-up goes along
      portraits_->clearHistory();
      showSelectedOscillators();  // at once: a paused scene shows the new avatar too
      controls_->refresh();
      view_->requestRender();
    }
  });
  connect(&maps_watcher_, &QFutureWatcherBase::finished, this, &StudioWindow::mapsTrained);

  auto* status_timer = new QTimer(this);
  connect(status_timer, &QTimer::timeout, this, [this] {
    const Simulation* sim = driver_->simulation();
    QString text;
    if (sim)
      text = tr("%1 avatars · t = %2 s · %3 steps/s · %4 fps · %5 ms/frame")
                 .arg(sim->size())
                 .arg(sim->time_s(), 0, 'f', 1)
                 .arg(driver_->stepsPerSecond(), 0, 'f', 0)
                 .arg(view_->framesPerSecond(), 0, 'f', 1)
                 .arg(view_->lastFrameMs(), 0, 'f', 1);
    else
      text = maps_watcher_.isRunning() ? tr("training the phase-space maps…") : tr("no scene");
    status_->setText(text);
    controls_->refresh();
  });
  status_timer->start(250);

  QSettings settings;
  if (options_.restore_settings) {
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    // A saved layout is the user's: the docks keep it.
    docks_sized_ = restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  } else {
    resize(1280, 800);
  }

  // The scenario first (so the scene starts as soon as the maps are trained), then the model.
  QStringList names;
  const QStringList scenarios = bundledScenarios(&names);
  controls_->setScenarios(names, scenarios);
  QString scenario = options_.scenario;
  if (scenario.isEmpty()) {
    const int i = names.indexOf(QString::fromLatin1(kDefaultScenario));
    if (i >= 0) scenario = scenarios[i];
    else if (!scenarios.isEmpty()) scenario = scenarios.front();
  }
  if (!scenario.isEmpty()) openScenario(scenario);
  QString model = options_.model;
  if (model.isEmpty() && options_.restore_settings) {
    const QString last = settings.value(QStringLiteral("model/last")).toString();
    if (!last.isEmpty() && QFileInfo::exists(last)) model = last;
  }
  if (model.isEmpty()) model = QDir(options_.resources).filePath(QStringLiteral("models/default.synergy.json"));
  openModel(model);
}

StudioWindow::~StudioWindow() {
  maps_watcher_.waitForFinished();
  driver_->pause();
}

QStringList StudioWindow::bundledScenarios(QStringList* names) const {
  QStringList paths;
  const QDir dir(QDir(options_.resources).filePath(QStringLiteral("scenarios")));
  for (const QFileInfo& f : dir.entryInfoList({QStringLiteral("*.json")}, QDir::Files, QDir::Name)) {
    paths << f.absoluteFilePath();
    if (names) *names << f.completeBaseName();
  }
  return paths;
}

namespace {

// A side panel that scrolls when its dock is narrower (or lower) than the panel needs, so that
// on a small screen nothing is clipped and the 3D view keeps its room.
QScrollArea* scrolling(QWidget* panel, QWidget* parent) {
  auto* area = new QScrollArea(parent);
  area->setWidget(panel);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  area->setMinimumWidth(220);
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  return area;
}

}  // namespace

void StudioWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  // The Controls never narrower than their widest row (buttons, sliders with their values) —
  // they scroll vertically, never clip on the right; the 3D view gives up the room — as far as
  // the Synergies dock (220 px) and the view (320 px) keep their minimums, so that a narrow
  // window keeps the size asked for (the Controls then scroll sideways).
  auto* controls_area = qobject_cast<QScrollArea*>(findChild<QDockWidget*>(QStringLiteral("controls"))->widget());
  if (controls_area) {
    const int needed = controls_->minimumSizeHint().width() + controls_area->verticalScrollBar()->sizeHint().width() + 2;
    controls_area->setMinimumWidth(std::min(needed, std::max(220, width() - 220 - 320 - 20)));  // 20: frames, splitters
  }
  // The Synergies dock likewise as wide as its widest tab needs, with what the Controls and the
  // view leave.
  if (auto* area = qobject_cast<QScrollArea*>(findChild<QDockWidget*>(QStringLiteral("synergies"))->widget())) {
    const int needed = area->widget()->minimumSizeHint().width() + area->verticalScrollBar()->sizeHint().width() + 2;
    const int left = width() - (controls_area ? controls_area->minimumWidth() : 220) - 320 - 20;
    area->setMinimumWidth(std::min(needed, std::max(220, left)));
  }
  if (docks_sized_) return;
  docks_sized_ = true;
  // Each side dock as wide as its panel needs (plus a scroll bar), at most 30 % of the window
  // (the panel then scrolls), and the bottom row two ninths of its height: the 3D view keeps
  // the middle at every size.
  auto* inspect = findChild<QDockWidget*>(QStringLiteral("synergies"));
  auto* controls = findChild<QDockWidget*>(QStringLiteral("controls"));
  auto* portraits = findChild<QDockWidget*>(QStringLiteral("oscillators"));
  const int w = width(), h = height();
  const auto side = [w](QDockWidget* dock) {
    const auto* area = qobject_cast<QScrollArea*>(dock->widget());
    const int wanted = (area ? area->widget()->minimumSizeHint().width() : 300) + 24;
    return std::max(area ? area->minimumWidth() : 0, std::clamp(wanted, 230, std::max(230, w * 3 / 10)));
  };
  resizeDocks({inspect, controls}, {std::max(side(inspect), 430 * std::min(w, 1400) / 1400), side(controls)},
              Qt::Horizontal);
  resizeDocks({portraits}, {std::clamp(h * 2 / 9, 140, 210)}, Qt::Vertical);
}

void StudioWindow::buildDocks() {
  setDockNestingEnabled(true);
  controls_ = new ControlPanel(driver_, this);
  auto* controls_dock = new QDockWidget(tr("Controls"), this);
  controls_dock->setObjectName(QStringLiteral("controls"));
  controls_dock->setWidget(scrolling(controls_, controls_dock));
  addDockWidget(Qt::RightDockWidgetArea, controls_dock);

  auto* tabs = new QTabWidget(this);
  tabs->setObjectName(QStringLiteral("inspection"));
  data_ = new DataPanel(tabs);
  sources_ = new SourcesPanel(tabs);
  delays_ = new DelaysPanel(tabs);
  weights_ = new WeightsPanel(tabs);
  vaf_ = new VafPanel(tabs);
  svr_ = new SvrPanel(tabs);
  // The Data tab's file table and buttons need more width than a plot: it scrolls sideways by
  // itself, so the other tabs (a tab widget is as wide as its widest page) fit the dock.
  tabs->addTab(scrolling(data_, tabs), tr("Data"));
  tabs->addTab(sources_, tr("Sources"));
  tabs->addTab(delays_, tr("Delays"));
  tabs->addTab(weights_, tr("Weights"));
  tabs->addTab(vaf_, tr("VAF"));
  tabs->addTab(svr_, tr("SVR fit"));
  tabs->setCurrentWidget(sources_);
  auto* inspect_dock = new QDockWidget(tr("Synergies"), this);
  inspect_dock->setObjectName(QStringLiteral("synergies"));
  inspect_dock->setWidget(scrolling(tabs, inspect_dock));
  addDockWidget(Qt::LeftDockWidgetArea, inspect_dock);

  portraits_ = new PhasePortraitPanel(this);
  auto* portrait_dock = new QDockWidget(tr("Oscillators"), this);
  portrait_dock->setObjectName(QStringLiteral("oscillators"));
  portrait_dock->setWidget(portraits_);
  addDockWidget(Qt::BottomDockWidgetArea, portrait_dock);

  messages_ = new QPlainTextEdit(this);
  messages_->setReadOnly(true);
  messages_->setMaximumBlockCount(2000);
  auto* message_dock = new QDockWidget(tr("Messages"), this);
  message_dock->setObjectName(QStringLiteral("messages"));
  message_dock->setWidget(messages_);
  addDockWidget(Qt::BottomDockWidgetArea, message_dock);
  splitDockWidget(portrait_dock, message_dock, Qt::Horizontal);


  for (PlotPanel* p : std::initializer_list<PlotPanel*>{sources_, delays_, weights_, vaf_, svr_, portraits_})
    connect(p, &PlotPanel::message, this, [this](const QString& m) { report(m); });
  connect(data_, &DataPanel::message, this, [this](const QString& m) { report(m); });
  connect(data_, &DataPanel::failed, this, [this](const QString& m) { report(m, true); });
  connect(data_, &DataPanel::learned, this, [this](std::shared_ptr<const Model> m) {
    useModel(std::move(m), tr("learned from %n file(s)", nullptr, static_cast<int>(data_->files().size())));
  });
  // Styles fitted onto the running model: it is handed to the scene as a learned one is, so the
  // Controls' style boxes offer them once its maps are trained.
  connect(data_, &DataPanel::added, this, [this](std::shared_ptr<const Model> m, int new_styles) {
    useModel(std::move(m), tr("%1 with %n added style(s)", nullptr, new_styles).arg(model_origin_));
  });
  connect(controls_, &ControlPanel::scenarioChosen, this, [this](const QString& path) { openScenario(path); });
  connect(controls_, &ControlPanel::avatarCountChosen, this, [this](int n) {
    // editingFinished comes on Return and again when the box loses focus: one restart per count.
    if (!scenario_.generator) return;
    // A showcase's count is its cap (one avatar per style up to it).
    if ((scenario_.generator->type == "showcase" ? scenario_.generator->avatars : avatarCount()) == n) return;
    try {
      Scenario s = with_avatar_count(scenario_, n, scenario_path_.toStdString());
      if (!model_.maps || startScenario(s)) {
        scenario_ = std::move(s);
        report(tr("Scenario %1: %2 avatars, %3 s")
                   .arg(QFileInfo(scenario_path_).completeBaseName())
                   .arg(avatarCount())
                   .arg(scenario_.duration_s));
      }
    } catch (const std::exception& e) {
      report(QString::fromStdString(e.what()), true);
    }
  });
  connect(controls_, &ControlPanel::trailsToggled, this, [this](bool on) {
    scene_->setTrailLength(on ? 600 : 0);
    view_->requestRender();
  });
  connect(controls_, &ControlPanel::antiAliasingToggled, this, [this](bool on) { view_->setMultiSamples(on ? 4 : 0); });
  connect(controls_, &ControlPanel::followToggled, this, [this](bool on) {
    scene_->setFollowed(on ? driver_->selected() : -1);
    scene_->setSelected(driver_->selected());
  });
  connect(controls_, &ControlPanel::cameraModeChosen, this, [this](int mode) {
    scene_->setFramingCrowd(true);
    scene_->setOrbit(mode == 1 ? 10 : 0);
    scene_->setFramedAvatar(mode == 2 ? driver_->selected() : -1);
    scene_->updateView(0);
    view_->requestRender();
  });
  connect(controls_, &ControlPanel::resetCameraRequested, this, [this] {
    scene_->setFramingCrowd(true);
    scene_->resetCamera();
    scene_->updateView(0);
    view_->requestRender();
  });
  // The camera frames the crowd until the user moves it; Reset view frames it again.
  connect(view_, &VtkView::cameraMoved, this, [this] {
    if (scene_->framingCrowd() && scene_->followed() < 0)
      report(tr("Camera moved by hand: it stays where you put it (Reset view frames the crowd again)"));
    scene_->setFramingCrowd(false);
  });
  connect(controls_, &ControlPanel::loopToggled, this, [this](bool on) { driver_->setLooping(on); });
  connect(driver_, &SceneDriver::finished, this, [this] {
    controls_->refresh();
    report(tr("Scenario ended at %1 s (its duration): Play runs on past it, Reset starts it over; tick loop to "
              "repeat it").arg(driver_->scenario().duration_s));
  });
}

void StudioWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Add capture files…"), this, [this] {
    const QStringList paths = QFileDialog::getOpenFileNames(this, tr("Add capture files"), QString(),
                                                            tr("Motion capture (*.bvh *.amc);;All files (*)"));
    data_->addFiles(paths);
    for (const QString& p : paths) addRecent(p);
  });
  file->addAction(tr("Open model…"), QKeySequence::Open, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open model"), QString(),
                                                      tr("Synergy models (*.synergy.json);;JSON (*.json)"));
    if (!path.isEmpty()) openModel(path);
  });
  file->addAction(tr("Save model as…"), QKeySequence::SaveAs, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save model"), QStringLiteral("model.synergy.json"),
                                                      tr("Synergy models (*.synergy.json)"));
    if (!path.isEmpty()) saveModel(path);
  });
  file->addAction(tr("Open scenario…"), this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), QString(), tr("Scenarios (*.json)"));
    if (!path.isEmpty()) openScenario(path);
  });
  recent_menu_ = file->addMenu(tr("Recent files"));
  rebuildRecentMenu();
  file->addSeparator();
  file->addAction(tr("Export video…"), this, &StudioWindow::exportVideoWithDialog);
  file->addAction(tr("Export animation…"), this, &StudioWindow::exportAnimationWithDialog);
  record_action_ = file->addAction(tr("Record live view"));
  record_action_->setCheckable(true);
  record_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  record_action_->setToolTip(tr("Record the 3D view as it runs, with your live changes, one frame per 1/30 s of "
                                "simulated time"));
  connect(record_action_, &QAction::toggled, this, [this](bool on) {
    if (on == recorder_->recording()) return;
    if (!on) {
      stopRecording();
      return;
    }
    const QString path = QFileDialog::getSaveFileName(this, tr("Record live view"),
                                                      QDir::home().filePath(QStringLiteral("synergy-live.mp4")),
                                                      tr("Video (*.mp4 *.avi *.webm *.mkv)"));
    if (path.isEmpty() || !startRecording(path)) {
      const QSignalBlocker block(record_action_);
      record_action_->setChecked(false);
    }
  });
  QToolBar* tools = addToolBar(tr("Video"));
  tools->setObjectName(QStringLiteral("video-toolbar"));
  tools->addAction(record_action_);
  tools->addAction(tr("Export video…"), this, &StudioWindow::exportVideoWithDialog);
  file->addAction(tr("Save screenshot…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save screenshot"), QStringLiteral("synergy-studio.png"),
                                                      tr("PNG image (*.png)"));
    if (!path.isEmpty()) saveScreenshot(path);
  });
  file->addSeparator();
  file->addAction(tr("Quit"), QKeySequence::Quit, this, &QWidget::close);
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("About Synergy Studio"), this, [this] {
    QDialog dialog(this);
    dialog.setWindowTitle(tr("About Synergy Studio"));
    auto* layout = new QVBoxLayout(&dialog);
    layout->addWidget(new AboutPanel(&dialog));
    dialog.exec();
  });
}

void StudioWindow::addRecent(const QString& path) {
  if (!options_.restore_settings) return;
  QSettings settings;
  QStringList recent = settings.value(QStringLiteral("files/recent")).toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue(QStringLiteral("files/recent"), recent);
  rebuildRecentMenu();
}

void StudioWindow::rebuildRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = options_.restore_settings ? QSettings().value(QStringLiteral("files/recent")).toStringList()
                                                       : QStringList();
  for (const QString& path : recent) {
    recent_menu_->addAction(path, this, [this, path] {
      if (path.endsWith(QLatin1String(".synergy.json"))) openModel(path);
      else if (path.endsWith(QLatin1String(".json"))) openScenario(path);
      else data_->addFiles({path});
    });
  }
  recent_menu_->setEnabled(!recent.isEmpty());
}

void StudioWindow::report(const QString& text, bool error) {
  last_message_ = text;
  const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss"));
  messages_->appendPlainText(QStringLiteral("%1  %2%3").arg(stamp, error ? tr("error: ") : QString(), text));
  status_message_ = QString(text).replace(QLatin1Char('\n'), QLatin1Char(' '));
  status_error_ = error;
  showStatusMessage(error ? 0 : 8000);
  statusBar()->setToolTip(text);
}

void StudioWindow::showStatusMessage(int timeout_ms) {
  // The status bar shows one line: a message longer than its room loses its middle (a file's
  // name stays at the start, the reason at the end); the Messages panel and the tooltip hold it
  // whole. An error stays until the next message.
  const int room = std::max(80, statusBar()->width() - (status_ ? status_->width() : 0) - 40);
  statusBar()->showMessage(statusBar()->fontMetrics().elidedText(status_message_, Qt::ElideMiddle, room), timeout_ms);
}

void StudioWindow::resizeEvent(QResizeEvent* event) {
  QMainWindow::resizeEvent(event);
  // The message on show is elided again for the new width (messages before the first show were
  // elided for a status bar not laid out yet).
  if (!statusBar()->currentMessage().isEmpty()) showStatusMessage(status_error_ ? 0 : 8000);
}

bool StudioWindow::openModel(const QString& path) {
  try {
    auto model = std::make_shared<const Model>(load_model(path.toStdString()));
    useModel(std::move(model), path);
    addRecent(path);
    if (options_.restore_settings) QSettings().setValue(QStringLiteral("model/last"), QFileInfo(path).absoluteFilePath());
    return true;
  } catch (const std::exception& e) {
    report(QString::fromStdString(e.what()), true);
    return false;
  }
}

void StudioWindow::useModel(std::shared_ptr<const Model> model, const QString& origin) {
  if (maps_watcher_.isRunning()) maps_watcher_.waitForFinished();
  pending_ = model;
  adopting_ = true;
  model_origin_ = origin;
  // The plots that need no maps show the new model at once.
  const ModelData partial{model, nullptr};
  sources_->setModel(partial);
  delays_->setModel(partial);
  weights_->setModel(partial);
  vaf_->setModel(partial);
  report(tr("Model %1: %2 styles, %3 sources, VAF %4; training the phase-space maps…")
             .arg(origin)
             .arg(model->styles.size())
             .arg(model->source_count())
             .arg(model->vaf, 0, 'f', 4));
  maps_error_.clear();
  maps_watcher_.setFuture(QtConcurrent::run([model, this]() -> std::shared_ptr<const std::vector<PhaseMaps>> {
    try {
      return std::make_shared<const std::vector<PhaseMaps>>(train_maps(*model, style_mix(*model, neutral_style(*model))));
    } catch (const std::exception& e) {
      maps_error_ = QString::fromStdString(e.what());  // read only after the future finished
      return nullptr;
    }
  }));
}

void StudioWindow::mapsTrained() {
  adopting_ = false;
  auto maps = maps_watcher_.result();
  if (!maps) {
    report(tr("Cannot train the phase-space maps of %1: %2").arg(model_origin_, maps_error_), true);
    return;
  }
  model_ = ModelData{pending_, maps};
  data_->setModel(model_.model);
  double worst = 0;
  for (const PhaseMaps& m : *maps) worst = std::max(worst, m.residual_rms().maxCoeff());
  report(tr("Phase-space maps trained: largest residual %1 % of a source's standard deviation").arg(100 * worst, 0, 'f', 2));
  sources_->setModel(model_);
  svr_->setModel(model_);
  portraits_->setModel(model_);
  if (!startScenario() && scenario_loaded_) showcaseInstead();
}

void StudioWindow::showcaseInstead() {
  const QString path = QDir(options_.resources).filePath(QStringLiteral("scenarios/showcase.json"));
  if (QFileInfo(path).absoluteFilePath() == QFileInfo(scenario_path_).absoluteFilePath()) return;
  report(tr("Scenario %1 cannot run with this model (see above); the showcase instead: one avatar per style")
             .arg(QFileInfo(scenario_path_).completeBaseName()));
  openScenario(path);
}

bool StudioWindow::saveModel(const QString& path) {
  if (!model_.model && !pending_) {
    report(tr("No model to save"), true);
    return false;
  }
  try {
    save_model(model_.model ? *model_.model : *pending_, path.toStdString());
    report(tr("Saved model %1").arg(path));
    addRecent(path);
    return true;
  } catch (const std::exception& e) {
    report(QString::fromStdString(e.what()), true);
    return false;
  }
}

bool StudioWindow::openScenario(const QString& path) {
  Scenario s;
  try {
    s = load_scenario(path.toStdString());
  } catch (const std::exception& e) {
    report(QString::fromStdString(e.what()), true);
    return false;
  }
  // A different scenario starts with its own settings (docs/gui.md, the state rule). One the
  // model cannot run (a style it does not have): its error, and the scene that was running
  // goes on with the settings it had.
  if (model_.maps) {
    SceneDriver::Settings kept = driver_->settings();
    if (path != scenario_path_) driver_->forgetSettings();
    if (!startScenario(s)) {
      driver_->restoreSettings(kept);
      return false;
    }
  }
  scenario_ = std::move(s);
  scenario_path_ = path;
  scenario_loaded_ = true;
  controls_->setCurrentScenario(path);
  report(tr("Scenario %1: %2 avatars, %3 s").arg(QFileInfo(path).completeBaseName()).arg(avatarCount()).arg(scenario_.duration_s));
  return true;
}

int StudioWindow::avatarCount() const {
  // A showcase makes its avatars from the model: the running scene knows how many.
  if (scenario_.avatars.empty() && driver_->simulation()) return driver_->simulation()->size();
  return static_cast<int>(scenario_.avatars.size());
}

bool StudioWindow::startScenario() { return scenario_loaded_ && startScenario(scenario_); }

bool StudioWindow::startScenario(const Scenario& scenario) {
  if (!model_.maps) return false;
  const bool was_playing = driver_->playing();
  // The new scene plays unless the user paused the one before (one that paused at its own end,
  // say while a model was learnt, does not count).
  const bool play = was_playing || !driver_->running() || driver_->pausedAtEnd();
  try {
    driver_->pause();
    driver_->start(model_, scenario);
    if (play) driver_->play();
    view_->requestRender();
    return true;
  } catch (const std::exception& e) {
    if (was_playing && driver_->running()) driver_->play();  // the scene before goes on
    report(QString::fromStdString(e.what()), true);
    return false;
  }
}

bool StudioWindow::sceneReady() const {
  return driver_->running() && model_.maps != nullptr && !adopting_;
}

bool StudioWindow::waitUntilReady(int timeout_ms) {
  QElapsedTimer clock;
  clock.start();
  while (!sceneReady() && clock.elapsed() < timeout_ms) QApplication::processEvents(QEventLoop::AllEvents, 50);
  return sceneReady();
}

void StudioWindow::onStepped() {
  view_->requestRender();
  showSelectedOscillators();
}

void StudioWindow::showSelectedOscillators() {
  const Simulation* sim = driver_->simulation();
  if (!sim || !portraits_->isVisible()) return;
  const int a = driver_->selected();
  if (a < 0 || a >= sim->size()) return;
  const double w = sim->omega0(a);
  portraits_->pushStates(sim->oscillators(a), {w, w, w});
  portraits_->setAvatarLabel(tr("avatar #%1").arg(a));
}

bool StudioWindow::saveScreenshot(const QString& path) {
  const QImage image = grab().toImage();
  if (image.isNull() || !image.save(path, "PNG")) {
    report(tr("%1: cannot write the screenshot").arg(path), true);
    return false;
  }
  report(tr("Saved screenshot %1").arg(path));
  return true;
}

bool StudioWindow::exportVideo(const VideoSettings& settings, bool show_progress) {
  if (!model_.maps || !scenario_loaded_) {
    report(tr("%1: no scene to export yet").arg(QString::fromStdString(settings.path)), true);
    return false;
  }
  const bool was_playing = driver_->playing();
  driver_->pause();
  std::unique_ptr<QProgressDialog> dialog;
  if (show_progress) {
    dialog = std::make_unique<QProgressDialog>(tr("Rendering %1…").arg(QString::fromStdString(settings.path)), tr("Cancel"),
                                               0, 1000, this);
    dialog->setWindowModality(Qt::WindowModal);
    dialog->setMinimumDuration(0);
  }
  bool ok = true;
  try {
    const ModelData data = model_;  // kept alive whatever is adopted meanwhile (see exportAnimation)
    const Scenario scenario = scenario_;
    const VideoResult r = export_video(data, scenario, settings, [&](int frame, int total) {
      if (!dialog) return true;
      dialog->setValue(static_cast<int>(1000.0 * frame / std::max(1, total)));
      QApplication::processEvents();
      return !dialog->wasCanceled();
    });
    if (r.cancelled)
      report(tr("Video export cancelled: %1 keeps the %2 of %3 frames written (finalised, playable)")
                 .arg(QString::fromStdString(settings.path))
                 .arg(r.frames)
                 .arg(r.frames_planned));
    else
      report(tr("Saved video %1: %2 frames %3x%4 at %5 fps, rendered at %6 frames/s")
                 .arg(QString::fromStdString(settings.path))
                 .arg(r.frames)
                 .arg(settings.width)
                 .arg(settings.height)
                 .arg(settings.fps)
                 .arg(r.render_fps(), 0, 'f', 1));
  } catch (const std::exception& e) {
    report(QString::fromStdString(e.what()), true);
    ok = false;
  }
  if (was_playing) driver_->play();
  return ok;
}

void StudioWindow::exportVideoWithDialog() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export video"));
  auto* form = new QFormLayout(&dialog);
  auto* path = new QLineEdit(QDir::home().filePath(QFileInfo(scenario_path_).completeBaseName() + QStringLiteral(".mp4")), &dialog);
  path->setMinimumWidth(360);  // the whole path in view, not only its end
  auto* browse = new QPushButton(tr("…"), &dialog);
  auto* path_row = new QHBoxLayout;
  path_row->addWidget(path, 1);
  path_row->addWidget(browse);
  form->addRow(tr("File"), path_row);
  auto* size = new QComboBox(&dialog);
  size->addItems({QStringLiteral("1280x720"), QStringLiteral("1920x1080"), QStringLiteral("960x540"), QStringLiteral("640x360")});
  form->addRow(tr("Size"), size);
  auto* fps = new QSpinBox(&dialog);
  fps->setRange(1, 240);
  fps->setValue(30);
  form->addRow(tr("Frames per second"), fps);
  auto* duration = new QDoubleSpinBox(&dialog);
  duration->setRange(0.1, 3600);
  duration->setValue(std::min(20.0, scenario_.duration_s));
  duration->setSuffix(tr(" s"));
  form->addRow(tr("Duration (simulated)"), duration);
  auto* codec = new QComboBox(&dialog);
  codec->addItem(tr("H.264 (avc1, .mp4)"), QStringLiteral("avc1"));
  codec->addItem(tr("MPEG-4 part 2 (mp4v, .mp4)"), QStringLiteral("mp4v"));
  codec->addItem(tr("Motion JPEG (MJPG, .avi)"), QStringLiteral("MJPG"));
  codec->addItem(tr("VP8 (VP80, .webm)"), QStringLiteral("VP80"));
  codec->addItem(tr("FFV1 lossless (FFV1, .mkv)"), QStringLiteral("FFV1"));
  form->addRow(tr("Codec"), codec);
  auto* overlay = new QCheckBox(tr("scenario and time (and the close-up's avatar, its styles and μ)"), &dialog);
  form->addRow(tr("Overlay"), overlay);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  connect(browse, &QPushButton::clicked, &dialog, [&] {
    const QString p = QFileDialog::getSaveFileName(&dialog, tr("Export video"), path->text(),
                                                   tr("Video (*.mp4 *.avi *.webm *.mkv)"));
    if (!p.isEmpty()) path->setText(p);
  });
  if (dialog.exec() != QDialog::Accepted) return;
  VideoSettings s;
  s.path = path->text().toStdString();
  const QStringList wh = size->currentText().split(QLatin1Char('x'));
  s.width = wh[0].toInt();
  s.height = wh[1].toInt();
  s.fps = fps->value();
  s.duration_s = duration->value();
  s.codec = codec->currentData().toString().toStdString();
  s.alpha = driver_->alpha();
  s.figure = driver_->figureMode();  // the figures as the view draws them
  // and the camera as the Camera box has it: overview, orbit or the selected avatar close up
  s.orbit_deg_s = controls_->cameraMode()->currentIndex() == 1 ? 10 : 0;
  s.framed_avatar = controls_->cameraMode()->currentIndex() == 2 ? driver_->selected() : -1;
  s.overlay = overlay->isChecked();
  exportVideo(s, true);
}

bool StudioWindow::exportAnimation(const AnimationExport& how, bool show_progress) {
  if (!model_.maps || !scenario_loaded_) {
    report(tr("%1: no scene to export yet").arg(QString::fromStdString(how.path)), true);
    return false;
  }
  const bool was_playing = driver_->playing();
  driver_->pause();
  std::unique_ptr<QProgressDialog> dialog;
  if (show_progress) {
    dialog = std::make_unique<QProgressDialog>(tr("Writing %1…").arg(QString::fromStdString(how.path)), tr("Cancel"), 0,
                                               1000, this);
    dialog->setWindowModality(Qt::WindowModal);
    dialog->setMinimumDuration(0);
  }
  bool ok = true;
  try {
    // The running scene's scenario: a showcase's avatars are the model's (Simulation makes them).
    // Our own references to the model and maps: a model adopted while the progress dialog
    // processes events must not free the ones this export runs on.
    const ModelData data = model_;
    const Scenario scenario = driver_->scenario();
    const AnimationResult r = export_animation(*data.model, scenario, *data.maps, how,
                                               [&](long long step, long long steps) {
                                                 if (!dialog) return true;
                                                 dialog->setValue(static_cast<int>(1000.0 * static_cast<double>(step) /
                                                                                   static_cast<double>(std::max(1LL, steps))));
                                                 QApplication::processEvents();
                                                 return !dialog->wasCanceled();
                                               });
    if (r.cancelled) {
      report(tr("Animation export cancelled: %1 not written").arg(QString::fromStdString(how.path)));
      ok = false;
    } else {
      report(tr("Saved animation %1: %2 at %3 fps, %4 frames (%5 s from the scenario's start)")
                 .arg(QString::fromStdString(how.path))
                 .arg(how.avatar < 0 ? tr("every avatar") : tr("avatar %1").arg(how.avatar))
                 .arg(how.fps)
                 .arg(r.frames)
                 .arg(how.duration_s));
    }
  } catch (const std::exception& e) {
    report(QString::fromStdString(e.what()), true);
    ok = false;
  }
  if (was_playing) driver_->play();
  return ok;
}

void StudioWindow::exportAnimationWithDialog() {
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export animation"));
  auto* form = new QFormLayout(&dialog);
  auto* path = new QLineEdit(QDir::home().filePath(QFileInfo(scenario_path_).completeBaseName() + QStringLiteral(".glb")), &dialog);
  path->setMinimumWidth(360);  // the whole path in view, not only its end
  auto* browse = new QPushButton(tr("…"), &dialog);
  auto* path_row = new QHBoxLayout;
  path_row->addWidget(path, 1);
  path_row->addWidget(browse);
  form->addRow(tr("File"), path_row);
  auto* who = new QComboBox(&dialog);
  who->addItem(tr("The selected avatar (%1)").arg(driver_->selected()), driver_->selected());
  who->addItem(tr("Every avatar (glTF only)"), -1);
  form->addRow(tr("Avatars"), who);
  auto* fps = new QSpinBox(&dialog);
  fps->setRange(1, 240);
  fps->setValue(30);
  form->addRow(tr("Frames per second"), fps);
  auto* duration = new QDoubleSpinBox(&dialog);
  duration->setRange(0.1, 3600);
  duration->setValue(std::min(20.0, scenario_.duration_s));
  duration->setSuffix(tr(" s"));
  form->addRow(tr("Duration (simulated)"), duration);
  form->addRow(new QLabel(tr("From the scenario's start, at the current α; in metres (docs/export.md)."), &dialog));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  connect(browse, &QPushButton::clicked, &dialog, [&] {
    const QString p = QFileDialog::getSaveFileName(&dialog, tr("Export animation"), path->text(),
                                                   tr("glTF binary (*.glb);;glTF (*.gltf);;BVH (*.bvh)"));
    if (!p.isEmpty()) path->setText(p);
  });
  if (dialog.exec() != QDialog::Accepted) return;
  AnimationExport how;
  how.path = path->text().toStdString();
  how.avatar = who->currentData().toInt();
  how.fps = fps->value();
  how.duration_s = duration->value();
  how.alpha = driver_->alpha();
  exportAnimation(how, true);
}

bool StudioWindow::startRecording(const QString& path, double fps, const QString& codec) {
  QString error;
  if (!recorder_->start(path, fps, codec, &error)) {
    report(error, true);
    return false;
  }
  {
    const QSignalBlocker block(record_action_);
    record_action_->setChecked(true);
  }
  record_action_->setText(tr("Stop recording"));
  report(tr("Recording the live view to %1…").arg(path));
  return true;
}

int StudioWindow::stopRecording() {
  if (!recorder_->recording()) return 0;
  const QString path = recorder_->path();
  const int frames = recorder_->stop();
  {
    const QSignalBlocker block(record_action_);
    record_action_->setChecked(false);
  }
  record_action_->setText(tr("Record live view"));
  if (frames > 0)
    report(tr("Saved recording %1: %2 frames").arg(path).arg(frames));
  else if (recorder_->frames() == 0)
    report(tr("Recording stopped before the first frame: no file written"));
  // else written but not kept (it did not play back): the recorder's failed() has said so.
  return frames;
}

void StudioWindow::closeEvent(QCloseEvent* event) {
  stopRecording();
  if (options_.restore_settings) {
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
  }
  data_->cancel();
  data_->waitForLearning();
  driver_->pause();
  QMainWindow::closeEvent(event);
}

}  // namespace synergy
