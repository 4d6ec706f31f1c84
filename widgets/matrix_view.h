// A heat map of a matrix with row and column labels: delays (signals x sources), weights, SVR
// residuals. Hovering a cell shows its row, column and value; hovering a row's label shows the
// row's name and values. Row labels are drawn at kLabelPt, every row when the rows are as high as a line of it, else every second (or
// n-th) row; the margins are as wide as the labels, the colour bar's range and the unit.
#pragma once

#include <Eigen/Core>
#include <QStringList>
#include <QWidget>
#include <algorithm>

namespace synergy {

class MatrixView : public QWidget {
  Q_OBJECT
 public:
  enum class Scale { Diverging, Sequential };  // blue-white-red around 0, or white-to-dark

  explicit MatrixView(QWidget* parent = nullptr);

  void setMatrix(const Eigen::MatrixXd& values, const QStringList& rows, const QStringList& columns,
                 const QString& unit, Scale scale);
  const Eigen::MatrixXd& values() const { return values_; }
  const QStringList& rowLabels() const { return rows_; }
  const QStringList& columnLabels() const { return columns_; }
  QString unit() const { return unit_; }

  // The cell under a widget position, or (-1, -1).
  QPoint cellAt(const QPoint& position) const;
  QString describeCell(int row, int column) const;

  QString describeRow(int row) const;
  // The row whose label (or cells) are at height y, or -1.
  int rowAt(int y) const;

  // Where the cells are drawn at the current size; the row labels fill the band left of it.
  QRect plotRect() const;
  // Every rowLabelStep()-th row is labelled (1: every row), in rowLabelFont().
  int rowLabelStep() const;
  QFont rowLabelFont() const;
  static constexpr double kLabelPt = 8;
  // At its minimum height (minimumSizeHint) every `step`-th row is labelled; 2 by default.
  void setMinimumLabelStep(int step) { min_label_step_ = std::max(1, step); updateGeometry(); }

  QSize sizeHint() const override { return {360, 480}; }
  QSize minimumSizeHint() const override;

 protected:
  void paintEvent(QPaintEvent*) override;
  bool event(QEvent* e) override;

 private:
  struct Margins {
    int left, top, right, bottom;
  };
  Margins margins() const;
  QColor colour(double v) const;

  Eigen::MatrixXd values_;
  QStringList rows_, columns_;
  QString unit_;
  Scale scale_ = Scale::Diverging;
  double limit_ = 1;
  int min_label_step_ = 2;
};

}  // namespace synergy
