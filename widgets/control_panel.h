// The live controls of the running scene: scenario, avatar count and navigation mode, play / pause / step /
// reset and simulation speed, and the method's parameters — emotion morph mu, omega0 scale
// (gait speed), coupling alpha within an avatar and between avatars (lock-step) — applied to the
// selected avatar or to all. Every value is clamped to its documented range by its slider.
#pragma once

#include <QWidget>
#include <optional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QRadioButton;
class QSlider;
class QSpinBox;

namespace synergy {

class SceneDriver;

class ControlPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControlPanel(SceneDriver* driver, QWidget* parent = nullptr);

  // Bundled scenarios (name, path) to pick from.
  void setScenarios(const QStringList& names, const QStringList& paths);
  void setCurrentScenario(const QString& path);
  // Refreshes the labels from the driver (selected avatar, its styles, live values).
  void refresh();

  // Ranges (documented in docs/gui.md and enforced by the sliders).
  static constexpr double kAlphaMax = 3.0;          // intra-avatar coupling
  static constexpr double kPhaseGainMax = 0.5;      // inter-avatar coupling: the phase term's gain
  static constexpr double kOmegaScaleMin = 0.5, kOmegaScaleMax = 1.6;

  QComboBox* scenarioBox() const { return scenario_; }
  QSpinBox* avatarCount() const { return avatars_; }
  QPushButton* playButton() const { return play_; }
  QPushButton* stepButton() const { return step_; }
  QPushButton* resetButton() const { return reset_; }
  QSlider* speedSlider() const { return sim_speed_; }
  QSlider* alphaSlider() const { return alpha_; }
  QSlider* emotionSlider() const { return emotion_; }
  QSlider* omegaSlider() const { return omega_; }
  QSlider* couplingSlider() const { return coupling_; }
  QCheckBox* lockStep() const { return lockstep_; }
  QCheckBox* emotionOverride() const { return emotion_on_; }
  QRadioButton* applyToAll() const { return all_; }
  QRadioButton* applyToSelected() const { return selected_; }
  QComboBox* styleFrom() const { return style_from_; }
  QComboBox* styleTo() const { return style_to_; }
  // The figures' display mode: "mannequin" or "skeleton" (item data: the mode's name).
  QComboBox* figureMode() const { return figure_; }
  // The camera: 0 overview (the crowd in frame), 1 orbit (the same, circling), 2 close-up of the
  // selected avatar (CrowdScene::setFramedAvatar); cameraModeChosen on a change.
  QComboBox* cameraMode() const { return camera_mode_; }
  // Navigation: heading (the paper's eq. 11-13) or planner (ORCA); item data: "heading" or
  // "planner". Shows the running mode; choosing the other restarts the scene in it.
  QComboBox* navigation() const { return navigation_; }

 Q_SIGNALS:
  void scenarioChosen(const QString& path);
  void avatarCountChosen(int avatars);
  void trailsToggled(bool on);
  void antiAliasingToggled(bool on);
  void followToggled(bool on);
  void loopToggled(bool on);
  void resetCameraRequested();
  void cameraModeChosen(int mode);

 private:
  int target() const;  // avatar the controls apply to, -1 for all
  void applyAlpha();
  void applyEmotion();
  void applyOmega();
  void applyStyles();
  void fillStyles();
  void showSelectedStyles();
  void showRunningValues();  // the sliders show the scenario's alpha and coupling

  SceneDriver* driver_;
  QComboBox* scenario_;
  QComboBox* figure_;
  QComboBox* camera_mode_;
  QSpinBox* avatars_;
  QComboBox* navigation_;
  QPushButton* play_;
  QPushButton* step_;
  QPushButton* reset_;
  QSlider* sim_speed_;
  QLabel* sim_speed_label_;
  QRadioButton* all_;
  QRadioButton* selected_;
  QLabel* avatar_label_;
  QComboBox* style_from_;
  QComboBox* style_to_;
  QCheckBox* emotion_on_;
  QSlider* emotion_;
  QLabel* emotion_label_;
  QSlider* omega_;
  QLabel* omega_label_;
  QSlider* alpha_;
  QLabel* alpha_label_;
  QCheckBox* lockstep_;
  QSlider* coupling_;
  QLabel* coupling_label_;
  QLabel* spread_label_;
  int shown_avatar_ = -1;
};

}  // namespace synergy
