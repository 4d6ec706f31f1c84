#include "matrix_view.h"

#include <QHelpEvent>
#include <QPainter>
#include <QToolTip>
#include <algorithm>
#include <cmath>

namespace synergy {

namespace {
constexpr int kLeft = 90, kTop = 22, kRight = 70, kBottom = 8;
}

MatrixView::MatrixView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setMinimumSize(200, 160);
}

void MatrixView::setMatrix(const Eigen::MatrixXd& values, const QStringList& rows,
                           const QStringList& columns, const QString& unit, Scale scale) {
  values_ = values;
  rows_ = rows;
  columns_ = columns;
  unit_ = unit;
  scale_ = scale;
  limit_ = values_.size() ? values_.cwiseAbs().maxCoeff() : 1.0;
  if (!(limit_ > 0) || !std::isfinite(limit_)) limit_ = 1.0;
  update();
}

QRect MatrixView::plotRect() const {
  return QRect(kLeft, kTop, std::max(10, width() - kLeft - kRight), std::max(10, height() - kTop - kBottom));
}

QPoint MatrixView::cellAt(const QPoint& p) const {
  const QRect r = plotRect();
  if (!r.contains(p) || values_.size() == 0) return {-1, -1};
  const int c = static_cast<int>((p.x() - r.left()) * values_.cols() / r.width());
  const int row = static_cast<int>((p.y() - r.top()) * values_.rows() / r.height());
  if (row < 0 || row >= values_.rows() || c < 0 || c >= values_.cols()) return {-1, -1};
  return {c, row};
}

QString MatrixView::describeCell(int row, int column) const {
  if (row < 0 || row >= values_.rows() || column < 0 || column >= values_.cols()) return {};
  return QStringLiteral("%1, %2: %3 %4")
      .arg(row < rows_.size() ? rows_[row] : QString::number(row),
           column < columns_.size() ? columns_[column] : QString::number(column))
      .arg(values_(row, column), 0, 'g', 4)
      .arg(unit_);
}

QColor MatrixView::colour(double v) const {
  if (!std::isfinite(v)) return Qt::black;
  if (scale_ == Scale::Diverging) {
    const double t = std::clamp(v / limit_, -1.0, 1.0);
    const QColor lo(33, 102, 172), mid(247, 247, 247), hi(178, 24, 43);
    const QColor& end = t < 0 ? lo : hi;
    const double a = std::abs(t);
    return QColor::fromRgbF(static_cast<float>(mid.redF() + a * (end.redF() - mid.redF())),
                            static_cast<float>(mid.greenF() + a * (end.greenF() - mid.greenF())),
                            static_cast<float>(mid.blueF() + a * (end.blueF() - mid.blueF())));
  }
  const double t = std::clamp(v / limit_, 0.0, 1.0);
  return QColor::fromRgbF(static_cast<float>(1 - 0.85 * t), static_cast<float>(1 - 0.6 * t),
                          static_cast<float>(1 - 0.25 * t));
}

void MatrixView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().base());
  if (values_.size() == 0) {
    p.drawText(rect(), Qt::AlignCenter, tr("no data"));
    return;
  }
  const QRect r = plotRect();
  const double cw = static_cast<double>(r.width()) / static_cast<double>(values_.cols());
  const double rh = static_cast<double>(r.height()) / static_cast<double>(values_.rows());
  for (int i = 0; i < values_.rows(); ++i)
    for (int j = 0; j < values_.cols(); ++j)
      p.fillRect(QRectF(r.left() + j * cw, r.top() + i * rh, cw + 0.5, rh + 0.5), colour(values_(i, j)));
  p.setPen(palette().text().color());
  QFont small = font();
  small.setPointSizeF(std::max(5.0, std::min(9.0, rh * 0.75)));
  p.setFont(small);
  const int step = std::max(1, static_cast<int>(std::ceil(9.0 / rh)));
  for (int i = 0; i < values_.rows(); i += step)
    p.drawText(QRectF(0, r.top() + i * rh, kLeft - 4, rh), Qt::AlignRight | Qt::AlignVCenter,
               i < rows_.size() ? rows_[i] : QString::number(i));
  p.setFont(font());
  for (int j = 0; j < values_.cols(); ++j)
    p.drawText(QRectF(r.left() + j * cw, 0, cw, kTop), Qt::AlignCenter,
               j < columns_.size() ? columns_[j] : QString::number(j));
  // Colour bar with its range.
  const QRect bar(r.right() + 12, r.top(), 14, r.height());
  for (int y = 0; y < bar.height(); ++y) {
    const double t = 1.0 - static_cast<double>(y) / bar.height();
    const double v = scale_ == Scale::Diverging ? (2 * t - 1) * limit_ : t * limit_;
    p.setPen(colour(v));
    p.drawLine(bar.left(), bar.top() + y, bar.right(), bar.top() + y);
  }
  p.setPen(palette().text().color());
  p.drawRect(bar);
  const QString top = QString::number(limit_, 'g', 3);
  const QString bottom = scale_ == Scale::Diverging ? QString::number(-limit_, 'g', 3) : QStringLiteral("0");
  p.drawText(QPoint(bar.right() + 3, bar.top() + 10), top);
  p.drawText(QPoint(bar.right() + 3, bar.bottom()), bottom);
  p.drawText(QRect(bar.left() - 4, 0, kRight, kTop), Qt::AlignLeft | Qt::AlignVCenter, unit_);
}

bool MatrixView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(e);
    const QPoint cell = cellAt(help->pos());
    if (cell.x() >= 0)
      QToolTip::showText(help->globalPos(), describeCell(cell.y(), cell.x()), this);
    else
      QToolTip::hideText();
    return true;
  }
  return QWidget::event(e);
}

}  // namespace synergy
