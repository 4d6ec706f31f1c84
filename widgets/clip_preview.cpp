#include "clip_preview.h"

#include <QLabel>
#include <QVBoxLayout>
#include <cmath>

#include "vtk_view.h"

namespace synergy {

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
  scene_->setHomeView({1.6, 1.5, 4.2}, {0, 0.85, 0});  // as ComparisonFigures::setup
  scene_->resetCamera();
  timer_.setInterval(33);
  connect(&timer_, &QTimer::timeout, this, &ClipPreview::tick);
}

ClipPreview::~ClipPreview() = default;

void ClipPreview::clear(const QString& why) {
  timer_.stop();
  figures_.reset();
  model_.reset();
  caption_->setText(why);
  scene_->setSkeleton({}, 0);
  view_->requestRender();
}

void ClipPreview::show(std::shared_ptr<const Model> model, const CycleComparison& comparison, const StyleFit& fit) {
  figures_.reset();
  model_ = std::move(model);
  figures_ = std::make_unique<ComparisonFigures>(*model_, ClipComparison{comparison, fit});
  figures_->setup(*scene_);
  // VAF below 0: the style's cycle is further from the capture than the capture's own mean.
  const QString style_vaf = std::isnan(comparison.vaf) ? tr("none: the model has no such style")
                            : comparison.vaf < 0 ? tr("%1, worse than the clip's mean posture").arg(comparison.vaf, 0, 'f', 2)
                                               : QString::number(comparison.vaf, 'f', 3);
  caption_->setText(tr("Captured average cycle (left) and the model's synergies fitted to it (right: its sources "
                       "and delays, this clip's weights): VAF %1. With the weights of the model's style "
                       "<b>%2</b>: VAF %3. Period %4 s.")
                        .arg(fit.vaf, 0, 'f', 3)
                        .arg(QString::fromStdString(comparison.style).toHtmlEscaped(), style_vaf)
                        .arg(comparison.period_s, 0, 'f', 2));
  clock_.restart();
  tick();
  timer_.start();
}

const CycleComparison& ClipPreview::comparison() const {
  static const CycleComparison none;
  return figures_ ? figures_->comparison().cycle : none;
}

const StyleFit& ClipPreview::fit() const {
  static const StyleFit none;
  return figures_ ? figures_->comparison().fit : none;
}

void ClipPreview::tick() {
  if (!model_ || !figures_) return;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb> colours;
  figures_->pose(static_cast<double>(clock_.elapsed()) / 1000.0, positions, colours);
  scene_->setFigures(positions, colours);
  view_->requestRender();
}

}  // namespace synergy
