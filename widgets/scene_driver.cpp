#include "scene_driver.h"

#include <cmath>

#include "render/crowd_scene.h"

namespace synergy {

namespace {
constexpr int kTickMs = 16;              // ~60 redraws a second at most
constexpr double kMaxBacklogS = 0.25;    // a slow machine drops simulated time, never piles up
}  // namespace

SceneDriver::SceneDriver(QObject* parent) : QObject(parent) {
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, &SceneDriver::tick);
  rate_clock_.start();
}

SceneDriver::~SceneDriver() = default;

void SceneDriver::setScene(CrowdScene* scene) {
  scene_ = scene;
  if (scene_) scene_->setFigureMode(figure_mode_);
}

void SceneDriver::setFigureMode(FigureMode mode) {
  figure_mode_ = mode;
  if (!scene_) return;
  scene_->setFigureMode(mode);
  pushFrame();
  Q_EMIT redrawn();
}

void SceneDriver::start(const ModelData& data, const Scenario& scenario) {
  if (!data.model || !data.maps) throw std::invalid_argument("no model or maps to run the scene with");
  SimulationOptions options;  // units_per_m: the model's own (units_per_metre)
  // The scenario's "navigation" wins over the options' mode (Simulation), so the user's mode goes
  // into the copy the simulation runs; scenario_ keeps the file's own for the next start.
  Scenario run = scenario;
  if (navigation_) run.navigation = *navigation_;
  auto sim = std::make_unique<Simulation>(*data.model, run, *data.maps, options);
  data_ = data;
  scenario_ = scenario;
  units_per_m_ = sim->units_per_m();
  sim_ = std::move(sim);
  skeleton_ = display_skeleton(*data_.model);
  if (selected_ >= sim_->size()) selected_ = 0;
  if (!coupling_touched_) coupling_on_ = sim_->coupling_on();
  applySettings();
  if (scene_) {
    setup_scene(*scene_, *sim_, skeleton_, units_per_m_);
    scene_->clearTrails();
  }
  backlog_s_ = 0;
  ran_past_end_ = false;
  paused_at_end_ = false;
  view_time_s_ = -1;
  pushFrame();
  Q_EMIT started();
}

void SceneDriver::forgetSettings() {
  alpha_touched_ = false;
  coupling_touched_ = false;
  coupling_phase_gain_ = -1;
  emotion_.reset();
  navigation_.reset();
  omega_scale_ = 1;
}

void SceneDriver::restoreSettings(const Settings& s) {
  alpha_ = s.alpha;
  coupling_phase_gain_ = s.coupling_phase_gain;
  omega_scale_ = s.omega_scale;
  alpha_touched_ = s.alpha_touched;
  coupling_on_ = s.coupling_on;
  coupling_touched_ = s.coupling_touched;
  emotion_ = s.emotion;
  navigation_ = s.navigation;
}

void SceneDriver::applySettings() {
  if (!sim_) return;
  if (alpha_touched_) sim_->set_alpha(alpha_);
  if (emotion_) sim_->set_emotion_override(emotion_);
  if (omega_scale_ != 1) sim_->set_speed(omega_scale_);
  if (coupling_phase_gain_ >= 0) sim_->set_coupling_phase_gain(coupling_phase_gain_);
  if (coupling_touched_) sim_->set_coupling(coupling_on_);
}

bool SceneDriver::atEnd() const {
  return sim_ && sim_->time_s() >= scenario_.duration_s - 0.5 * sim_->dt_s();
}

void SceneDriver::play() {
  if (!sim_) return;
  if (atEnd()) ran_past_end_ = true;
  paused_at_end_ = false;
  clock_.restart();
  backlog_s_ = 0;
  timer_.start();
}

void SceneDriver::pause() { timer_.stop(); }

void SceneDriver::stepOnce() {
  if (!sim_) return;
  advance(sim_->dt_s());
}

void SceneDriver::reset() { restart(); }

bool SceneDriver::restart() {
  if (!sim_) return false;
  const bool was_playing = playing();
  pause();
  bool ok = true;
  try {
    start(data_, scenario_);
  } catch (const std::exception& e) {
    Q_EMIT error(QString::fromStdString(e.what()));
    ok = false;  // start() replaces nothing before the new simulation exists: the old one goes on
  }
  if (was_playing) play();
  return ok;
}

bool SceneDriver::setNavigation(Navigation mode) {
  const std::optional<Navigation> before = navigation_;
  navigation_ = mode;
  if (!sim_) return true;
  if (restart()) return true;
  navigation_ = before;
  return false;
}

Navigation SceneDriver::navigation() const {
  if (sim_) return sim_->navigation();
  return navigation_.value_or(scenario_.navigation.value_or(NavigationParams{}.mode));
}

void SceneDriver::setSpeedFactor(double factor) { speed_factor_ = std::clamp(factor, 0.05, 8.0); }

double SceneDriver::alpha() const {
  if (alpha_touched_ || !sim_ || sim_->size() == 0) return alpha_;
  return sim_->alpha(0);
}

double SceneDriver::couplingPhaseGain() const {
  if (coupling_phase_gain_ >= 0) return coupling_phase_gain_;
  if (sim_ && !sim_->couplings().empty()) return sim_->couplings().front().phase_gain;
  return Coupling{}.phase_gain;
}

void SceneDriver::setAlpha(double alpha, int avatar) {
  if (avatar < 0) {
    alpha_ = alpha;
    alpha_touched_ = true;
  }
  if (!sim_) return;
  if (avatar < 0) sim_->set_alpha(alpha);
  else if (avatar < sim_->size()) sim_->set_alpha(avatar, alpha);
}

void SceneDriver::setCoupling(bool on) {
  coupling_on_ = on;
  coupling_touched_ = true;
  if (sim_) sim_->set_coupling(on);
}

void SceneDriver::setCouplingPhaseGain(double gain) {
  coupling_phase_gain_ = gain;
  if (sim_) sim_->set_coupling_phase_gain(gain);
}

void SceneDriver::setEmotion(std::optional<double> mu, int avatar) {
  if (avatar < 0) emotion_ = mu;
  if (!sim_) return;
  if (avatar < 0) sim_->set_emotion_override(mu);
  else if (avatar < sim_->size()) sim_->set_emotion_override(avatar, mu);
}

void SceneDriver::setOmegaScale(double scale, int avatar) {
  if (avatar < 0) omega_scale_ = scale;
  if (!sim_) return;
  if (avatar < 0) sim_->set_speed(scale);
  else if (avatar < sim_->size()) sim_->set_speed(avatar, scale);
}

void SceneDriver::setStyles(const QString& from, const QString& to, int avatar) {
  if (!sim_) return;
  try {
    if (avatar < 0) sim_->set_styles(from.toStdString(), to.toStdString());
    else if (avatar < sim_->size()) sim_->set_styles(avatar, from.toStdString(), to.toStdString());
  } catch (const std::exception& e) {
    Q_EMIT error(QString::fromStdString(e.what()));
  }
  pushFrame();
}

void SceneDriver::select(int avatar) {
  if (!sim_ || avatar < 0 || avatar >= sim_->size()) return;
  selected_ = avatar;
  if (scene_) scene_->setSelected(avatar);
  pushFrame();
}

void SceneDriver::tick() {
  if (!sim_) return;
  const double wall = static_cast<double>(clock_.nsecsElapsed()) * 1e-9;
  clock_.restart();
  advance(std::min(wall * speed_factor_, kMaxBacklogS));
}

void SceneDriver::advance(double seconds) {
  if (!sim_) return;
  backlog_s_ += seconds;
  const double dt = sim_->dt_s();
  int steps = 0;
  bool ended = false;
  while (backlog_s_ >= dt * 0.999) {
    sim_->step(threads_);
    backlog_s_ -= dt;
    ++steps;
    if (!ran_past_end_ && atEnd()) {
      ended = true;
      break;
    }
  }
  if (ended) {
    backlog_s_ = 0;
    if (looping_) {
      const bool was_playing = playing();
      reset();
      if (was_playing && !playing()) play();
      return;
    }
    paused_at_end_ = playing();  // a Step the user took to the end is the user's pause
    pause();
    ran_past_end_ = true;  // a step or Play from here runs on
  }
  rate_steps_ += steps;
  if (rate_clock_.elapsed() >= 1000) {
    steps_per_s_ = static_cast<double>(rate_steps_) * 1000.0 / static_cast<double>(rate_clock_.elapsed());
    rate_steps_ = 0;
    rate_clock_.restart();
  }
  if (steps == 0) return;
  pushFrame();
  Q_EMIT stepped();
  if (ended) Q_EMIT finished();
}

void SceneDriver::pushFrame() {
  if (!sim_ || !scene_) return;
  fill_figures(*sim_, *data_.model, skeleton_, units_per_m_, positions_, colours_);
  fill_contacts(*sim_, skeleton_, stance_, scales_);
  scene_->setFigures(positions_, colours_, stance_, scales_);
  const double now = sim_->time_s();
  scene_->updateView(view_time_s_ < 0 ? 0 : now - view_time_s_);
  view_time_s_ = now;
}

}  // namespace synergy
