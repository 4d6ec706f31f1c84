#include "matrix_view.h"

#include <QHelpEvent>
#include <QPainter>
#include <QToolTip>
#include <algorithm>
#include <cmath>

namespace synergy {

namespace {
constexpr int kBarGap = 10, kBarWidth = 12, kBottom = 8;
// The row labels may take at most this share of the width (longer names are elided; hovering
// them shows the whole).
constexpr double kMaxLabelShare = 0.45;
QString range_top(double limit) { return QString::number(limit, 'g', 3); }
QString range_bottom(double limit, MatrixView::Scale scale) {
  return scale == MatrixView::Scale::Diverging ? QString::number(-limit, 'g', 3) : QStringLiteral("0");
}
}  // namespace

MatrixView::MatrixView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);  // its minimum size is minimumSizeHint(): the labels' room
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
  updateGeometry();  // the margins and the minimum height follow the labels
  update();
}

QFont MatrixView::rowLabelFont() const {
  QFont f = font();
  f.setPointSizeF(kLabelPt);
  return f;
}

MatrixView::Margins MatrixView::margins() const {
  const QFontMetrics label(rowLabelFont()), text(font());
  int left = 0;
  for (const QString& r : rows_) left = std::max(left, label.horizontalAdvance(r));
  left = std::min(left + 8, static_cast<int>(kMaxLabelShare * width()));
  const int numbers = std::max(text.horizontalAdvance(range_top(limit_)), text.horizontalAdvance(range_bottom(limit_, scale_)));
  const int right = std::max(kBarGap + kBarWidth + 3 + numbers, text.horizontalAdvance(unit_)) + 6;
  return {std::max(left, 12), text.height() + 6, right, kBottom};
}

QRect MatrixView::plotRect() const {
  const Margins m = margins();
  return QRect(m.left, m.top, std::max(10, width() - m.left - m.right), std::max(10, height() - m.top - m.bottom));
}

int MatrixView::rowLabelStep() const {
  if (values_.rows() == 0) return 1;
  const double rh = static_cast<double>(plotRect().height()) / static_cast<double>(values_.rows());
  return std::max(1, static_cast<int>(std::ceil(QFontMetricsF(rowLabelFont()).height() / rh - 1e-9)));
}

QSize MatrixView::minimumSizeHint() const {
  // Room for three columns of cells and, with every min_label_step_-th row labelled, the rows'
  // labels.
  const Margins m = margins();
  const int rows = static_cast<int>(values_.rows());
  const int label_rows = (rows + min_label_step_ - 1) / min_label_step_;
  return {m.left + m.right + 90, m.top + m.bottom + std::max(64, label_rows * QFontMetrics(rowLabelFont()).height())};
}

QPoint MatrixView::cellAt(const QPoint& p) const {
  const QRect r = plotRect();
  if (!r.contains(p) || values_.size() == 0) return {-1, -1};
  const int c = static_cast<int>((p.x() - r.left()) * values_.cols() / r.width());
  const int row = static_cast<int>((p.y() - r.top()) * values_.rows() / r.height());
  if (row < 0 || row >= values_.rows() || c < 0 || c >= values_.cols()) return {-1, -1};
  return {c, row};
}

int MatrixView::rowAt(int y) const {
  const QRect r = plotRect();
  if (values_.rows() == 0 || y < r.top() || y >= r.bottom() + 1) return -1;
  const int row = static_cast<int>((y - r.top()) * values_.rows() / r.height());
  return row < values_.rows() ? row : -1;
}

QString MatrixView::describeRow(int row) const {
  if (row < 0 || row >= values_.rows()) return {};
  QStringList cells;
  for (int j = 0; j < values_.cols(); ++j)
    cells << QStringLiteral("%1 %2").arg(j < columns_.size() ? columns_[j] : QString::number(j)).arg(values_(row, j), 0, 'g', 4);
  return QStringLiteral("%1: %2 %3").arg(row < rows_.size() ? rows_[row] : QString::number(row), cells.join(QStringLiteral(", ")), unit_);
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
  const QFont label_font = rowLabelFont();
  p.setFont(label_font);
  const QFontMetricsF label(label_font);
  const int step = rowLabelStep();
  for (int i = 0; i < values_.rows(); i += step) {
    // Centred on its row, as high as a line of text (rows lower than that are labelled every
    // step-th, so the text has the room of `step` rows).
    const double centre = r.top() + (i + 0.5) * rh;
    const QString name = i < rows_.size() ? rows_[i] : QString::number(i);
    p.drawText(QRectF(0, centre - label.height() / 2, r.left() - 4, label.height()), Qt::AlignRight | Qt::AlignVCenter,
               label.elidedText(name, Qt::ElideMiddle, r.left() - 4));
    if (step > 1) p.drawLine(QPointF(r.left() - 3, centre), QPointF(r.left() - 1, centre));  // which row it names
  }
  p.setFont(font());
  for (int j = 0; j < values_.cols(); ++j)
    p.drawText(QRectF(r.left() + j * cw, 0, cw, r.top()), Qt::AlignCenter,
               j < columns_.size() ? columns_[j] : QString::number(j));
  // Colour bar with its range.
  const QRect bar(r.right() + kBarGap, r.top(), kBarWidth, r.height());
  for (int y = 0; y < bar.height(); ++y) {
    const double t = 1.0 - static_cast<double>(y) / bar.height();
    const double v = scale_ == Scale::Diverging ? (2 * t - 1) * limit_ : t * limit_;
    p.setPen(colour(v));
    p.drawLine(bar.left(), bar.top() + y, bar.right(), bar.top() + y);
  }
  p.setPen(palette().text().color());
  p.drawRect(bar);
  const QFontMetrics text(font());
  p.drawText(QPoint(bar.right() + 3, bar.top() + text.ascent()), range_top(limit_));
  p.drawText(QPoint(bar.right() + 3, bar.bottom()), range_bottom(limit_, scale_));
  // The unit over the bar, ending at the right edge (the margin is as wide as it).
  p.drawText(QRect(r.right() + 1, 0, width() - r.right() - 3, r.top()), Qt::AlignRight | Qt::AlignVCenter, unit_);
}

bool MatrixView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip) {
    auto* help = static_cast<QHelpEvent*>(e);
    const QPoint cell = cellAt(help->pos());
    const int row = help->pos().x() < plotRect().left() ? rowAt(help->pos().y()) : -1;
    if (cell.x() >= 0)
      QToolTip::showText(help->globalPos(), describeCell(cell.y(), cell.x()), this);
    else if (row >= 0)
      QToolTip::showText(help->globalPos(), describeRow(row), this);
    else
      QToolTip::hideText();
    return true;
  }
  return QWidget::event(e);
}

}  // namespace synergy
