// A captured style beside its model in 3D: the averaged gait cycle of the selected clip (left)
// and the model's synergies fitted to it (right), both walking in place and looping at the
// captured period (ComparisonFigures, as synergy render --compare) — how much of the walk the
// few synergies carry.
#pragma once

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>
#include <memory>

#include "model/model.h"
#include "render/comparison.h"
#include "render/crowd_scene.h"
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
  // style of the clip's label (comparison.vaf). `model` must not be null (clear() empties the view).
  void show(std::shared_ptr<const Model> model, const CycleComparison& comparison, const StyleFit& fit);
  void clear(const QString& why);
  bool showing() const { return model_ != nullptr; }
  const CycleComparison& comparison() const;
  const StyleFit& fit() const;
  VtkView* view() const { return view_; }

 private:
  void tick();

  VtkView* view_;
  QLabel* caption_;
  std::unique_ptr<CrowdScene> scene_;
  std::shared_ptr<const Model> model_;
  std::unique_ptr<ComparisonFigures> figures_;  // on model_, which it refers to
  QTimer timer_;
  QElapsedTimer clock_;
};

}  // namespace synergy
