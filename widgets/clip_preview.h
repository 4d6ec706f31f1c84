// A captured style beside its model in 3D: the averaged gait cycle of the selected clip (left)
// and the model's reconstruction of that style (eq. 1, right), both walking in place and
// looping at the captured period — how much of the walk the few synergies carry.
#pragma once

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>
#include <memory>

#include "model/model.h"
#include "render/crowd_scene.h"
#include "render/figures.h"
#include "synthesis/evaluate.h"
#include "synthesis/synthesis.h"

class QLabel;

namespace synergy {

class VtkView;

class ClipPreview : public QWidget {
  Q_OBJECT
 public:
  explicit ClipPreview(QWidget* parent = nullptr);
  ~ClipPreview() override;

  // Shows the captured cycle of `comparison` beside `fit`, the model's best fit of it on its
  // sources and delays (fit_style_onto), with the VAF of both that fit and the model's own
  // style of the clip's label (comparison.vaf); stops and clears with a null model.
  void show(std::shared_ptr<const Model> model, const CycleComparison& comparison, const StyleFit& fit);
  void clear(const QString& why);
  bool showing() const { return model_ != nullptr; }
  const CycleComparison& comparison() const { return comparison_; }
  const StyleFit& fit() const { return fit_; }
  VtkView* view() const { return view_; }

 private:
  void tick();

  VtkView* view_;
  QLabel* caption_;
  std::unique_ptr<CrowdScene> scene_;
  std::shared_ptr<const Model> model_;
  CycleComparison comparison_;
  StyleFit fit_;
  Clip frames_;
  DisplaySkeleton skeleton_;
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace synergy
