// Runs a scenario live for the studio: owns the Simulation, steps it at its fixed dt in pace
// with the wall clock (times a speed factor), and after each tick hands the figures to the
// CrowdScene and the selected avatar's oscillators to whoever listens. The live controls
// (coupling alpha within and between avatars, emotion mu, omega0 scale) go straight to the
// running simulation, for the selected avatar or for all.
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <memory>
#include <optional>

#include "crowd/scenario.h"
#include "crowd/simulation.h"
#include "render/crowd_scene.h"
#include "render/figures.h"
#include "render/model_data.h"

namespace synergy {

class SceneDriver : public QObject {
  Q_OBJECT
 public:
  explicit SceneDriver(QObject* parent = nullptr);
  ~SceneDriver() override;

  // The scene to draw into (may be null: the driver then only simulates).
  void setScene(CrowdScene* scene);

  // Starts `scenario` with the model and maps (maps must be trained). Throws ScenarioError
  // (scenario does not fit the model) or std::exception from the simulation.
  // The live settings the user changed (navigation mode, alpha, lock-step on/off, phase coupling
  // gain, emotion override, omega0 scale) are applied to the new scene, as Reset and a new avatar count keep
  // them; forgetSettings() first returns to the scenario's own (a different scenario).
  void start(const ModelData& data, const Scenario& scenario);
  void forgetSettings();
  // The remembered live settings, to put back (restoreSettings) if a new scenario fails.
  struct Settings {
    double alpha = 0.5, coupling_phase_gain = -1, omega_scale = 1;
    bool alpha_touched = false, coupling_on = false, coupling_touched = false;
    std::optional<double> emotion;
    std::optional<Navigation> navigation;
  };
  Settings settings() const {
    return {alpha_,         coupling_phase_gain_, omega_scale_, alpha_touched_,
            coupling_on_,   coupling_touched_,    emotion_,     navigation_};
  }
  void restoreSettings(const Settings& s);
  bool running() const { return sim_ != nullptr; }
  const Simulation* simulation() const { return sim_.get(); }
  const Scenario& scenario() const { return scenario_; }
  const ModelData& model() const { return data_; }
  double unitsPerMetre() const { return units_per_m_; }

  void play();
  void pause();
  bool playing() const { return timer_.isActive(); }
  // Paused by the scene itself at its end (not by the user): the next scene started plays.
  bool pausedAtEnd() const { return paused_at_end_ && !playing(); }
  void stepOnce();  // one simulation step (while paused)
  void reset();     // the scenario from its start, keeping the live settings
  // At the scenario's duration the scene pauses (finished()); with looping it starts over
  // instead. Play after the end runs on past it.
  void setLooping(bool on) { looping_ = on; }
  bool looping() const { return looping_; }
  bool atEnd() const;
  // Simulated seconds per wall-clock second.
  void setSpeedFactor(double factor);
  double speedFactor() const { return speed_factor_; }
  // Worker threads for the crowd step.
  void setThreads(int threads) { threads_ = std::max(1, threads); }

  // How the avatars choose where to walk: the paper's heading dynamics or the velocity planner.
  // The scenario's "navigation" until set; setting it restarts the scene in that mode (as
  // Reset does, keeping the other live settings) and keeps it over Reset and avatar counts.
  // Returns false, with error() and the scene before going on, if the scene cannot start.
  bool setNavigation(Navigation mode);
  // The running scene's mode (the override, else the scenario's, else NavigationParams').
  Navigation navigation() const;
  std::optional<Navigation> navigationOverride() const { return navigation_; }

  // Live controls; `avatar` < 0 applies to all.
  void setAlpha(double alpha, int avatar = -1);
  void setCoupling(bool on);
  void setCouplingPhaseGain(double gain);  // every coupling's phase term, 0 .. 0.5
  void setEmotion(std::optional<double> mu, int avatar = -1);
  void setOmegaScale(double scale, int avatar = -1);
  // The two styles mu morphs between (eq. 9-10). Errors go to error().
  void setStyles(const QString& from, const QString& to, int avatar = -1);
  // The running values: the scenario's own until the user changes them.
  double alpha() const;
  double couplingPhaseGain() const;
  bool couplingOn() const { return coupling_on_; }
  std::optional<double> emotion() const { return emotion_; }
  double omegaScale() const { return omega_scale_; }

  // How the figures are drawn (mannequins by default); redraws the current frame and says so
  // (redrawn) so a paused view updates.
  void setFigureMode(FigureMode mode);
  FigureMode figureMode() const { return figure_mode_; }

  void select(int avatar);
  int selected() const { return selected_; }

  // Advances the simulation by `seconds` of simulated time now (what a tick does), then redraws.
  void advance(double seconds);

  // Steps per second of simulated time achieved in the last second (for the status bar).
  double stepsPerSecond() const { return steps_per_s_; }

 Q_SIGNALS:
  void started();
  void stepped();  // after every tick that advanced the simulation
  void finished();  // the scenario's duration was reached and the scene paused
  void error(const QString& message);
  void redrawn();  // the figures changed without a step (figure mode)

 private:
  void tick();
  void pushFrame();
  void applySettings();
  bool restart();  // start() again with the same model and scenario; false (and error()) if it throws

  ModelData data_;
  Scenario scenario_;
  std::unique_ptr<Simulation> sim_;
  CrowdScene* scene_ = nullptr;
  DisplaySkeleton skeleton_;
  double units_per_m_ = 100;
  QTimer timer_;
  QElapsedTimer clock_;
  double backlog_s_ = 0;
  bool looping_ = false;
  bool ran_past_end_ = false;  // played on after the end: do not pause there again
  bool paused_at_end_ = false;  // the last pause was the end's
  double view_time_s_ = -1;    // simulated time of the last camera update (< 0: jump to it)
  double speed_factor_ = 1;
  int threads_ = 2;
  int selected_ = 0;
  FigureMode figure_mode_ = FigureMode::mannequin;
  double alpha_ = 0.5;
  double coupling_phase_gain_ = -1;  // < 0: the scenario's own
  bool coupling_on_ = false;
  bool coupling_touched_ = false;
  bool alpha_touched_ = false;  // the user set alpha: keep it until forgetSettings()
  std::optional<double> emotion_;
  std::optional<Navigation> navigation_;  // the user's mode; none: the scenario's
  double omega_scale_ = 1;
  std::vector<Eigen::Vector3f> positions_;
  std::vector<Rgb> colours_;
  std::vector<int> stance_;
  std::vector<float> scales_;
  QElapsedTimer rate_clock_;
  long long rate_steps_ = 0;
  double steps_per_s_ = 0;
};

}  // namespace synergy
