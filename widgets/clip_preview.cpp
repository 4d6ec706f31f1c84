#include "clip_preview.h"

#include <QLabel>
#include <QVBoxLayout>
#include <cmath>

#include "mocap/analysis.h"
#include "mocap/kinematics.h"
#include "mocap/signals.h"
#include "render/figures.h"
#include "synthesis/synthesis.h"
#include "vtk_view.h"

namespace synergy {

namespace {
// Seen from the side, three-quarters: the gait's swing and the arms' phase show best.
constexpr double kHeading = -M_PI / 4;
}

ClipPreview::ClipPreview(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  caption_ = new QLabel(tr("Select a clip to see it beside the model's reconstruction."), this);
  caption_->setWordWrap(true);
  layout->addWidget(caption_);
  view_ = new VtkView(this);
  view_->setMinimumSize(240, 200);
  layout->addWidget(view_, 1);
  scene_ = std::make_unique<CrowdScene>(view_->renderer());
  scene_->setFloor({0, 0}, 2.5, 0.5);
  scene_->setHomeView({1.6, 1.5, 4.2}, {0, 0.85, 0});
  scene_->resetCamera();
  timer_.setInterval(33);
  connect(&timer_, &QTimer::timeout, this, &ClipPreview::tick);
}

ClipPreview::~ClipPreview() = default;

void ClipPreview::clear(const QString& why) {
  timer_.stop();
  model_.reset();
  caption_->setText(why);
  scene_->setSkeleton({}, 0);
  view_->requestRender();
}

void ClipPreview::show(std::shared_ptr<const Model> model, const CycleComparison& comparison, const StyleFit& fit) {
  model_ = std::move(model);
  comparison_ = comparison;
  fit_ = fit;
  frames_ = Clip();
  frames_.skeleton = model_->skeleton;
  frames_.up_axis = model_->up_axis;
  frames_.frame_time_s = 1.0 / 30;
  frames_.resize(2);
  skeleton_ = display_skeleton(*model_);
  scene_->setSkeleton(skeleton_.parents, 2);
  // VAF below 0: the style's cycle is further from the capture than the capture's own mean.
  const QString style_vaf = std::isnan(comparison_.vaf) ? tr("none: the model has no such style")
                            : comparison_.vaf < 0 ? tr("%1, worse than the clip's mean posture").arg(comparison_.vaf, 0, 'f', 2)
                                                : QString::number(comparison_.vaf, 'f', 3);
  caption_->setText(tr("Captured average cycle (left) and the model's synergies fitted to it (right: its sources "
                       "and delays, this clip's weights): VAF %1. With the weights of the model's style "
                       "<b>%2</b>: VAF %3. Period %4 s.")
                        .arg(fit_.vaf, 0, 'f', 3)
                        .arg(QString::fromStdString(comparison_.style).toHtmlEscaped(), style_vaf)
                        .arg(comparison_.period_s, 0, 'f', 2));
  clock_.restart();
  tick();
  timer_.start();
}

void ClipPreview::tick() {
  if (!model_) return;
  const Model& m = *model_;
  const int n = m.sample_count();
  const double phase = std::fmod(static_cast<double>(clock_.elapsed()) / 1000.0 / comparison_.period_s, 1.0);
  // Linear interpolation between the cycle's samples.
  const double at = phase * n;
  const int k0 = static_cast<int>(at) % n, k1 = (k0 + 1) % n;
  const double f = at - std::floor(at);
  const double units_per_m = 1.0 / guess_metres_per_unit(m.hip_height);
  std::vector<Eigen::Vector3f> positions;
  Pose pose;
  for (int which = 0; which < 2; ++which) {
    const Eigen::MatrixXd& cycle = which == 0 ? comparison_.captured : fit_.cycle;
    const Eigen::VectorXd x = (1 - f) * cycle.row(k0).transpose() + f * cycle.row(k1).transpose();
    // Side by side along the scene's x axis: captured left, model right.
    const Eigen::Vector3d side = (which == 0 ? -0.6 : 0.6) * units_per_m * Eigen::Vector3d::UnitX();
    Eigen::Vector3d model_side = side;  // back from the display frame to the model's axes
    if (m.up_axis == 2) model_side = Eigen::Vector3d(side.x(), -side.z(), side.y());
    if (m.up_axis == 0) model_side = Eigen::Vector3d(side.y(), side.x(), -side.z());
    const Eigen::Vector2d ground = ground_of(model_side, m.up_axis);
    pose_frame(m, x, ground, kHeading, frames_, which);
    forward_kinematics(frames_, which, pose);
    for (int j : skeleton_.joints) {
      positions.push_back((to_display(pose.positions[static_cast<size_t>(j)], m.up_axis) / units_per_m).cast<float>());
    }
  }
  // The feet may float: put the lowest joint of each figure on the floor.
  const size_t per = skeleton_.joints.size();
  for (size_t a = 0; a < 2; ++a) {
    float low = 1e9f;
    for (size_t j = 0; j < per; ++j) low = std::min(low, positions[a * per + j].y());
    for (size_t j = 0; j < per; ++j) positions[a * per + j].y() -= low;
  }
  scene_->setFigures(positions, {Rgb{90, 90, 90}, style_colour(comparison_.style)});
  view_->requestRender();
}

}  // namespace synergy
