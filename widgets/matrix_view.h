// A heat map of a matrix with row and column labels: delays (signals x sources), weights, SVR
// residuals. Hovering a cell shows its row, column and value.
#pragma once

#include <Eigen/Core>
#include <QStringList>
#include <QWidget>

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

  QSize sizeHint() const override { return {360, 480}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  bool event(QEvent* e) override;

 private:
  QRect plotRect() const;
  QColor colour(double v) const;

  Eigen::MatrixXd values_;
  QStringList rows_, columns_;
  QString unit_;
  Scale scale_ = Scale::Diverging;
  double limit_ = 1;
};

}  // namespace synergy
