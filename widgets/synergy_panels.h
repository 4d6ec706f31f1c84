// The inspection panels of a learned model (paper section 2.2 and 3.1):
//   SourcesPanel  the sources over one cycle and, for a chosen signal, their delayed copies
//   DelaysPanel   the delays tau_ij (signals x sources) as a heat map
//   WeightsPanel  the weights w_ij of a style, or their difference to the neutral style
//   VafPanel      VAF versus number of components: anechoic, PCA, ICA, Fourier
//   SvrPanel      target vs SVR prediction of one map over the cycle, and all maps' residuals
#pragma once

#include <QComboBox>
#include <QtCharts/QChartView>

#include "matrix_view.h"
#include "plot_panel.h"
#include "render/model_data.h"

class QCheckBox;
class QLabel;

namespace synergy {

class SourcesPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit SourcesPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  void setSignal(int signal);  // -1: sources only
  QString csv() const override;
  QChart* chart() const { return view_->chart(); }
  // The delayed copies' delays, under the chart (their legend entries would not fit in one row).
  QLabel* delaysCaption() const { return caption_; }

 private:
  void rebuild();
  ModelData data_;
  QComboBox* signal_;
  QChartView* view_;
  QLabel* caption_;
};

class DelaysPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit DelaysPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  QString csv() const override;
  MatrixView* matrix() const { return matrix_; }

 private:
  MatrixView* matrix_;
};

class WeightsPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit WeightsPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  void setStyle(int style);
  void setDifference(bool difference);
  QString csv() const override;
  MatrixView* matrix() const { return matrix_; }

 private:
  void rebuild();
  ModelData data_;
  QComboBox* style_;
  QCheckBox* difference_;
  MatrixView* matrix_;
};

class VafPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit VafPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  QString csv() const override;
  QChart* chart() const { return view_->chart(); }
  // What the pointer is over: "PCA, 3 components: VAF 0.9412" (also as a tooltip), or the hint.
  QString readout() const;

 private:
  ModelData data_;
  QChartView* view_;
  QLabel* readout_;
};

class SvrPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit SvrPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  void select(int signal, int source);
  QString csv() const override;
  QChart* chart() const { return view_->chart(); }
  MatrixView* residuals() const { return residuals_; }
  QLabel* caption() const { return caption_; }  // the signal and source shown, and the fit's residual

 private:
  void rebuild();
  ModelData data_;
  QComboBox* signal_;
  QComboBox* source_;
  QLabel* caption_;
  QChartView* view_;
  MatrixView* residuals_;
};

}  // namespace synergy
