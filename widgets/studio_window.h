// The Synergy Studio main window: wiring of the scene view, the live controls, the data and
// learning panel and the inspection plots around one model and one running scenario.
#pragma once

#include <QFutureWatcher>
#include <QMainWindow>
#include <memory>

#include "crowd/export.h"
#include "crowd/scenario.h"
#include "render/model_data.h"

class QLabel;
class QPlainTextEdit;
class QTabWidget;

namespace synergy {

class ControlPanel;
class LiveRecorder;
class CrowdScene;
class DataPanel;
class DelaysPanel;
class PhasePortraitPanel;
class SceneDriver;
class SourcesPanel;
class SvrPanel;
class VafPanel;
class VtkView;
class WeightsPanel;
struct VideoSettings;

struct StudioOptions {
  QString model;       // model file; empty: the last one used, else the bundled default
  QString scenario;    // scenario file; empty: the bundled default
  QString resources;   // directory with models/ and scenarios/
  bool restore_settings = true;  // read and write QSettings (tests turn it off)
};

class StudioWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit StudioWindow(const StudioOptions& options, QWidget* parent = nullptr);
  ~StudioWindow() override;

  // Loads a model file and trains its maps in the background; the scene restarts with it.
  // Errors go to the message area (returns false).
  bool openModel(const QString& path);
  // Uses an in-memory model (e.g. just learned).
  void useModel(std::shared_ptr<const Model> model, const QString& origin);
  bool saveModel(const QString& path);
  bool openScenario(const QString& path);
  // Exports a video of the current scenario (see export_video); errors go to the message area.
  bool exportVideo(const VideoSettings& settings, bool show_progress = true);
  // Exports the current scenario's animation from its start (export_animation: one avatar as
  // BVH or glTF, or every avatar as glTF); errors go to the message area.
  bool exportAnimation(const AnimationExport& how, bool show_progress = true);
  bool saveScreenshot(const QString& path);
  // Records the live view (see LiveRecorder); stopRecording returns the frames kept.
  bool startRecording(const QString& path, double fps = 30, const QString& codec = QStringLiteral("avc1"));
  int stopRecording();

  // True once a model's maps are trained and its scene is running (false again while a newer
  // model's maps train: its scene is about to replace the running one).
  bool sceneReady() const;
  // Waits (processing events) until the maps are trained or `timeout_ms` passed.
  bool waitUntilReady(int timeout_ms);

  // Access for tests and scripts.
  SceneDriver* driver() const { return driver_; }
  VtkView* view() const { return view_; }
  CrowdScene* scene() const { return scene_.get(); }
  QPlainTextEdit* messages() const { return messages_; }  // the Messages panel
  ControlPanel* controls() const { return controls_; }
  DataPanel* data() const { return data_; }
  SourcesPanel* sources() const { return sources_; }
  DelaysPanel* delays() const { return delays_; }
  WeightsPanel* weights() const { return weights_; }
  VafPanel* vaf() const { return vaf_; }
  SvrPanel* svr() const { return svr_; }
  PhasePortraitPanel* portraits() const { return portraits_; }
  const ModelData& modelData() const { return model_; }
  QString lastMessage() const { return last_message_; }

  // Messages (errors and notices) for the person: shown in the message area and status bar.
  void report(const QString& text, bool error = false);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  bool docks_sized_ = false;  // the side docks sized to the window on first show
  void buildMenus();
  void buildDocks();
  void mapsTrained();
  // (Re)starts the scene with the current scenario, or with `scenario`; false (error reported,
  // the scene before goes on) when the model cannot run it or there is no model yet.
  bool startScenario();
  bool startScenario(const Scenario& scenario);
  // The model cannot run the chosen scenario: open the bundled showcase (one avatar per style),
  // saying so in the Messages panel.
  void showcaseInstead();
  int avatarCount() const;  // of the scenario as it runs
  void onStepped();
  void showSelectedOscillators();  // the selected avatar's oscillator states into the portraits
  void exportVideoWithDialog();
  void exportAnimationWithDialog();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  QStringList bundledScenarios(QStringList* names) const;

  StudioOptions options_;
  VtkView* view_ = nullptr;
  std::unique_ptr<CrowdScene> scene_;
  SceneDriver* driver_ = nullptr;
  ControlPanel* controls_ = nullptr;
  DataPanel* data_ = nullptr;
  SourcesPanel* sources_ = nullptr;
  DelaysPanel* delays_ = nullptr;
  WeightsPanel* weights_ = nullptr;
  VafPanel* vaf_ = nullptr;
  SvrPanel* svr_ = nullptr;
  PhasePortraitPanel* portraits_ = nullptr;
  QPlainTextEdit* messages_ = nullptr;
  QLabel* status_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  LiveRecorder* recorder_ = nullptr;
  QAction* record_action_ = nullptr;

  ModelData model_;          // shown in the panels and running in the scene
  QString model_origin_;
  std::shared_ptr<const Model> pending_;  // waiting for its maps
  bool adopting_ = false;  // useModel's maps are training, or mapsTrained has not run yet
  QFutureWatcher<std::shared_ptr<const std::vector<PhaseMaps>>> maps_watcher_;
  QString maps_error_;
  Scenario scenario_;
  QString scenario_path_;
  bool scenario_loaded_ = false;
  QString last_message_;
  QString status_message_;  // the latest message, on one line, whole
  bool status_error_ = false;
  void showStatusMessage(int timeout_ms);  // status_message_ elided to the status bar's room
  int portrait_decimation_ = 0;
};

}  // namespace synergy
