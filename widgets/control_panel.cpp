#include "control_panel.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProxyStyle>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

#include "scene_driver.h"

namespace synergy {

namespace {
constexpr int kSteps = 1000;

// A click on a slider's track puts the handle where the click was (Qt's default moves it by a
// page step toward the click), as in animation tools; the handle still drags.
class JumpToClickStyle : public QProxyStyle {
 public:
  int styleHint(StyleHint hint, const QStyleOption* option, const QWidget* widget,
                QStyleHintReturn* returned) const override {
    if (hint == SH_Slider_AbsoluteSetButtons) return Qt::LeftButton | Qt::MiddleButton;
    return QProxyStyle::styleHint(hint, option, widget, returned);
  }
};

QSlider* make_slider(QWidget* parent) {
  auto* s = new QSlider(Qt::Horizontal, parent);
  s->setRange(0, kSteps);
  s->setSingleStep(kSteps / 100);  // arrow keys: 1 % of the range
  s->setPageStep(kSteps / 10);     // Page Up/Down: 10 %
  s->setMinimumWidth(90);
  static JumpToClickStyle* style = [] {  // one for every slider, alive as long as the application
    auto* st = new JumpToClickStyle;
    st->setParent(qApp);
    return st;
  }();
  s->setStyle(style);
  return s;
}
double to_value(const QSlider* s, double lo, double hi) { return lo + (hi - lo) * s->value() / kSteps; }
int to_position(double v, double lo, double hi) {
  return static_cast<int>(std::lround(std::clamp((v - lo) / (hi - lo), 0.0, 1.0) * kSteps));
}
QWidget* with_label(QSlider* slider, QLabel* label, QWidget* parent) {
  auto* w = new QWidget(parent);
  auto* row = new QHBoxLayout(w);
  row->setContentsMargins(0, 0, 0, 0);
  row->addWidget(slider, 1);
  label->setMinimumWidth(48);
  row->addWidget(label);
  return w;
}
}  // namespace

ControlPanel::ControlPanel(SceneDriver* driver, QWidget* parent) : QWidget(parent), driver_(driver) {
  auto* layout = new QVBoxLayout(this);

  auto* scene_box = new QGroupBox(tr("Scene"), this);
  auto* scene_form = new QFormLayout(scene_box);
  scene_form->setRowWrapPolicy(QFormLayout::WrapLongRows);  // labels above their fields when narrow
  scenario_ = new QComboBox(scene_box);
  scene_form->addRow(tr("Scenario"), scenario_);
  avatars_ = new QSpinBox(scene_box);
  avatars_->setRange(1, 10000);
  avatars_->setToolTip(tr("Number of avatars (generated scenarios: circle-swap, plaza; showcase: at most this many styles)"));
  scene_form->addRow(tr("Avatars"), avatars_);
  navigation_ = new QComboBox(scene_box);
  navigation_->addItem(tr("heading (paper)"), QStringLiteral("heading"));
  navigation_->addItem(tr("planner (ORCA)"), QStringLiteral("planner"));
  navigation_->setToolTip(tr("How the avatars choose where to walk: the paper's heading dynamics (eq. 11–13) or a "
                             "velocity planner (reciprocal velocity obstacles) the legs follow. Starts at the scenario's "
                             "\"navigation\"; choosing the other restarts the scene in it."));
  scene_form->addRow(tr("Navigation"), navigation_);
  auto* buttons = new QHBoxLayout;
  play_ = new QPushButton(tr("Pause"), scene_box);
  step_ = new QPushButton(tr("Step"), scene_box);
  reset_ = new QPushButton(tr("Reset"), scene_box);
  buttons->addWidget(play_);
  buttons->addWidget(step_);
  buttons->addWidget(reset_);
  auto* loop = new QCheckBox(tr("loop"), scene_box);
  loop->setToolTip(tr("Start the scenario over at its duration (otherwise the scene pauses there)"));
  buttons->addWidget(loop);
  scene_form->addRow(buttons);
  sim_speed_ = make_slider(scene_box);
  sim_speed_label_ = new QLabel(scene_box);
  sim_speed_->setValue(to_position(std::log2(1.0), -3, 2));
  scene_form->addRow(tr("Sim speed"), with_label(sim_speed_, sim_speed_label_, scene_box));
  auto* view_row = new QGridLayout;  // two rows of two: fits a narrow dock
  auto* trails = new QCheckBox(tr("trails"), scene_box);
  auto* aa = new QCheckBox(tr("anti-aliasing"), scene_box);
  auto* follow = new QCheckBox(tr("follow"), scene_box);
  follow->setToolTip(tr("Camera follows the selected avatar"));
  auto* camera = new QPushButton(tr("Reset view"), scene_box);
  view_row->addWidget(trails, 0, 0);
  view_row->addWidget(follow, 0, 1);
  view_row->addWidget(aa, 1, 0);
  view_row->addWidget(camera, 1, 1);
  scene_form->addRow(view_row);
  figure_ = new QComboBox(scene_box);
  figure_->addItem(tr("mannequins"), QStringLiteral("mannequin"));
  figure_->addItem(tr("skeletons"), QStringLiteral("skeleton"));
  figure_->setToolTip(tr("Shaded bodies (far figures drawn as lines), or every figure as lines and dots"));
  scene_form->addRow(tr("Figures"), figure_);
  camera_mode_ = new QComboBox(scene_box);
  camera_mode_->addItem(tr("overview"));
  camera_mode_->addItem(tr("orbit"));
  camera_mode_->addItem(tr("close-up (selected)"));
  camera_mode_->setToolTip(tr("Overview: every avatar in frame as the crowd moves; orbit: the same, circling at "
                              "10°/s; close-up: the selected avatar (click one) filling the view. As synergy "
                              "render --camera overview, orbit, follow:N. Moving the camera by hand stops it; Reset "
                              "view starts it again"));
  scene_form->addRow(tr("Camera"), camera_mode_);
  layout->addWidget(scene_box);

  auto* method_box = new QGroupBox(tr("Synergies and oscillators"), this);
  auto* form = new QFormLayout(method_box);
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  auto* target_row = new QHBoxLayout;
  all_ = new QRadioButton(tr("all avatars"), method_box);
  selected_ = new QRadioButton(tr("selected"), method_box);
  all_->setChecked(true);
  target_row->addWidget(all_);
  target_row->addWidget(selected_);
  form->addRow(tr("Apply to"), target_row);
  avatar_label_ = new QLabel(method_box);
  avatar_label_->setWordWrap(true);
  form->addRow(tr("Selected"), avatar_label_);

  auto* styles_row = new QHBoxLayout;
  style_from_ = new QComboBox(method_box);
  style_to_ = new QComboBox(method_box);
  style_from_->setToolTip(tr("Style at μ = 0"));
  style_to_->setToolTip(tr("Style at μ = 1"));
  styles_row->addWidget(style_from_, 1);
  styles_row->addWidget(new QLabel(QStringLiteral("→"), method_box));
  styles_row->addWidget(style_to_, 1);
  form->addRow(tr("Styles"), styles_row);
  emotion_on_ = new QCheckBox(tr("override g(d)"), method_box);
  emotion_on_->setToolTip(tr("Set the emotion morph by hand instead of the scenario's distance rule"));
  form->addRow(tr("Emotion μ"), emotion_on_);
  emotion_ = make_slider(method_box);
  emotion_label_ = new QLabel(method_box);
  emotion_->setToolTip(tr("Morph between the avatar's two styles (eq. 9, 10): 0 = first, 1 = second"));
  form->addRow(QString(), with_label(emotion_, emotion_label_, method_box));

  omega_ = make_slider(method_box);
  omega_label_ = new QLabel(method_box);
  omega_->setToolTip(tr("Scale of every oscillator's eigenfrequency ω0: gait frequency and speed"));
  omega_->setValue(to_position(1.0, kOmegaScaleMin, kOmegaScaleMax));
  form->addRow(tr("ω0 scale"), with_label(omega_, omega_label_, method_box));

  alpha_ = make_slider(method_box);
  alpha_label_ = new QLabel(method_box);
  alpha_->setToolTip(tr("Coupling α of an avatar's three oscillators (eq. 8)"));
  alpha_->setValue(to_position(driver_->alpha(), 0, kAlphaMax));
  form->addRow(tr("α within avatar"), with_label(alpha_, alpha_label_, method_box));

  lockstep_ = new QCheckBox(tr("lock-step (couple Oc1)"), method_box);
  lockstep_->setToolTip(tr("Couple the Oc1 oscillators of the avatars of each group (section 3.3)"));
  form->addRow(tr("Between avatars"), lockstep_);
  coupling_ = make_slider(method_box);
  coupling_label_ = new QLabel(method_box);
  coupling_->setToolTip(tr("Gain of the Oc1 phase coupling between avatars (section 3.3; 0 leaves the weak velocity term)"));
  coupling_->setValue(to_position(0.4, 0, kPhaseGainMax));
  form->addRow(tr("phase coupling"), with_label(coupling_, coupling_label_, method_box));
  spread_label_ = new QLabel(method_box);
  form->addRow(tr("Oc1 spread"), spread_label_);
  layout->addWidget(method_box);
  layout->addStretch(1);

  connect(scenario_, &QComboBox::activated, this,
          [this](int index) { Q_EMIT scenarioChosen(scenario_->itemData(index).toString()); });
  connect(avatars_, &QSpinBox::editingFinished, this, [this] { Q_EMIT avatarCountChosen(avatars_->value()); });
  connect(navigation_, &QComboBox::activated, this, [this](int index) {
    const Navigation mode =
        navigation_->itemData(index).toString() == QLatin1String("planner") ? Navigation::planner : Navigation::heading;
    if (mode != driver_->navigation()) driver_->setNavigation(mode);
    refresh();  // a failed restart shows the mode still running
  });
  connect(play_, &QPushButton::clicked, this, [this] {
    if (driver_->playing()) driver_->pause(); else driver_->play();
    refresh();
  });
  connect(step_, &QPushButton::clicked, this, [this] {
    driver_->pause();
    driver_->stepOnce();
    refresh();
  });
  connect(reset_, &QPushButton::clicked, this, [this] { driver_->reset(); });
  connect(sim_speed_, &QSlider::valueChanged, this, [this] {
    driver_->setSpeedFactor(std::exp2(to_value(sim_speed_, -3, 2)));
    refresh();
  });
  connect(figure_, &QComboBox::currentIndexChanged, this, [this](int index) {
    driver_->setFigureMode(parse_figure_mode(figure_->itemData(index).toString().toStdString()).value_or(FigureMode::mannequin));
  });
  connect(trails, &QCheckBox::toggled, this, &ControlPanel::trailsToggled);
  connect(aa, &QCheckBox::toggled, this, &ControlPanel::antiAliasingToggled);
  connect(follow, &QCheckBox::toggled, this, &ControlPanel::followToggled);
  connect(loop, &QCheckBox::toggled, this, &ControlPanel::loopToggled);
  connect(camera, &QPushButton::clicked, this, &ControlPanel::resetCameraRequested);
  connect(camera_mode_, &QComboBox::currentIndexChanged, this, &ControlPanel::cameraModeChosen);
  connect(emotion_on_, &QCheckBox::toggled, this, &ControlPanel::applyEmotion);
  connect(emotion_, &QSlider::valueChanged, this, [this] {
    if (!emotion_on_->isChecked()) emotion_on_->setChecked(true); else applyEmotion();
  });
  connect(omega_, &QSlider::valueChanged, this, &ControlPanel::applyOmega);
  connect(alpha_, &QSlider::valueChanged, this, &ControlPanel::applyAlpha);
  connect(lockstep_, &QCheckBox::toggled, this, [this](bool on) {
    driver_->setCoupling(on);
    refresh();
  });
  connect(coupling_, &QSlider::valueChanged, this, [this] {
    driver_->setCouplingPhaseGain(to_value(coupling_, 0, kPhaseGainMax));
    refresh();
  });
  connect(style_from_, &QComboBox::activated, this, &ControlPanel::applyStyles);
  connect(style_to_, &QComboBox::activated, this, &ControlPanel::applyStyles);
  connect(driver_, &SceneDriver::started, this, [this] {
    fillStyles();
    showRunningValues();
    refresh();
  });
  refresh();
}

int ControlPanel::target() const { return all_->isChecked() ? -1 : driver_->selected(); }

void ControlPanel::applyAlpha() {
  driver_->setAlpha(to_value(alpha_, 0, kAlphaMax), target());
  refresh();
}

void ControlPanel::applyEmotion() {
  std::optional<double> mu;
  if (emotion_on_->isChecked()) mu = to_value(emotion_, 0, 1);
  driver_->setEmotion(mu, target());
  refresh();
}

void ControlPanel::applyOmega() {
  driver_->setOmegaScale(to_value(omega_, kOmegaScaleMin, kOmegaScaleMax), target());
  refresh();
}

void ControlPanel::applyStyles() {
  driver_->setStyles(style_from_->currentText(), style_to_->currentText(), target());
  refresh();
}

void ControlPanel::fillStyles() {
  const QSignalBlocker b1(style_from_), b2(style_to_);
  style_from_->clear();
  style_to_->clear();
  const ModelData& data = driver_->model();
  if (!data.model) return;
  for (const StyleModel& s : data.model->styles) {
    style_from_->addItem(QString::fromStdString(s.name));
    style_to_->addItem(QString::fromStdString(s.name));
  }
  showSelectedStyles();
}

void ControlPanel::showSelectedStyles() {
  const Simulation* sim = driver_->simulation();
  const int a = driver_->selected();
  if (!sim || a < 0 || a >= sim->size()) return;
  const QSignalBlocker b1(style_from_), b2(style_to_);
  style_from_->setCurrentText(QString::fromStdString(sim->style_from(a)));
  style_to_->setCurrentText(QString::fromStdString(sim->style_to(a)));
}

void ControlPanel::showRunningValues() {
  const QSignalBlocker b1(alpha_), b2(coupling_), b3(omega_), b4(emotion_on_), b5(emotion_);
  alpha_->setValue(to_position(driver_->alpha(), 0, kAlphaMax));
  coupling_->setValue(to_position(driver_->couplingPhaseGain(), 0, kPhaseGainMax));
  omega_->setValue(to_position(driver_->omegaScale(), kOmegaScaleMin, kOmegaScaleMax));
  emotion_on_->setChecked(driver_->emotion().has_value());
  if (driver_->emotion()) emotion_->setValue(to_position(*driver_->emotion(), 0, 1));
}

void ControlPanel::setScenarios(const QStringList& names, const QStringList& paths) {
  const QSignalBlocker block(scenario_);
  scenario_->clear();
  for (int i = 0; i < names.size() && i < paths.size(); ++i) scenario_->addItem(names[i], paths[i]);
}

void ControlPanel::setCurrentScenario(const QString& path) {
  const QSignalBlocker block(scenario_);
  int index = scenario_->findData(path);
  if (index < 0) {
    scenario_->addItem(QFileInfo(path).completeBaseName(), path);
    index = scenario_->count() - 1;
  }
  scenario_->setCurrentIndex(index);
}

void ControlPanel::refresh() {
  play_->setText(driver_->playing() ? tr("Pause") : tr("Play"));
  sim_speed_label_->setText(QStringLiteral("%1×").arg(driver_->speedFactor(), 0, 'g', 2));
  emotion_label_->setText(emotion_on_->isChecked() ? QString::number(to_value(emotion_, 0, 1), 'f', 2) : tr("g(d)"));
  omega_label_->setText(QString::number(to_value(omega_, kOmegaScaleMin, kOmegaScaleMax), 'f', 2));
  alpha_label_->setText(QString::number(to_value(alpha_, 0, kAlphaMax), 'f', 2));
  coupling_label_->setText(QString::number(to_value(coupling_, 0, kPhaseGainMax), 'f', 2));
  const Simulation* sim = driver_->simulation();
  if (!sim) {
    avatar_label_->setText(tr("(no scene)"));
    spread_label_->clear();
    return;
  }
  {
    const QSignalBlocker block(avatars_);
    if (!avatars_->hasFocus()) avatars_->setValue(sim->size());
    avatars_->setEnabled(sim->scenario().generator.has_value());
  }
  {
    const QSignalBlocker block(navigation_);
    navigation_->setCurrentIndex(sim->navigation() == Navigation::planner ? 1 : 0);
  }
  // A scenario without couplings has nothing to switch on: the controls say so instead of
  // showing a lock-step that does nothing.
  const bool coupled = !sim->couplings().empty();
  {
    const QSignalBlocker block(lockstep_);
    lockstep_->setChecked(coupled && sim->coupling_on());
    lockstep_->setEnabled(coupled);
    coupling_->setEnabled(coupled);
    lockstep_->setToolTip(coupled ? QString()
                                  : tr("This scenario couples no avatars (its file has no \"couplings\"; see docs/scenarios.md)"));
  }
  const int a = driver_->selected();
  if (a != shown_avatar_) {
    shown_avatar_ = a;
    showSelectedStyles();
  }
  if (a >= 0 && a < sim->size()) {
    avatar_label_->setText(tr("#%1 — %2 → %3, μ %4, %5 Hz")
                               .arg(a)
                               .arg(QString::fromStdString(sim->style_from(a)), QString::fromStdString(sim->style_to(a)))
                               .arg(sim->emotion(a), 0, 'f', 2)
                               .arg(1.0 / sim->cycle_s(a), 0, 'f', 2));
    spread_label_->setText(coupled ? tr("%1 rad (group %2)").arg(sim->phase_spread(sim->group(a)), 0, 'f', 3).arg(sim->group(a))
                                   : tr("– (no coupling in this scenario)"));
  }
}

}  // namespace synergy
