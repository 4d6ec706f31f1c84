#include "plot_panel.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QToolButton>
#include <QVBoxLayout>

#include "util/file_io.h"

namespace synergy {

PlotPanel::PlotPanel(const QString& title, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* header = new QHBoxLayout;
  title_ = new QLabel(QStringLiteral("<b>%1</b>").arg(title.toHtmlEscaped()), this);
  header->addWidget(title_);
  controls_ = new QHBoxLayout;
  header->addLayout(controls_);
  header->addStretch(1);
  export_ = new QToolButton(this);
  export_->setText(tr("Export…"));
  export_->setToolTip(tr("Save this plot as PNG or SVG, or its data as CSV"));
  connect(export_, &QToolButton::clicked, this, &PlotPanel::exportWithDialog);
  header->addWidget(export_);
  layout->addLayout(header);
  setObjectName(title);
}

QString PlotPanel::title() const { return objectName(); }

void PlotPanel::setCanvas(QWidget* canvas) { setCanvas(canvas, canvas); }

void PlotPanel::setCanvas(QWidget* canvas, QWidget* shown) {
  canvas_ = canvas;
  static_cast<QVBoxLayout*>(layout())->addWidget(shown, 1);
}

bool PlotPanel::exportTo(const QString& path, QString* error) const {
  const QString suffix = QFileInfo(path).suffix().toLower();
  auto fail = [&](const QString& reason) {
    if (error) *error = QStringLiteral("%1: %2").arg(path, reason);
    return false;
  };
  if (suffix == QLatin1String("csv")) {
    const QString data = csv();
    if (data.isEmpty()) return fail(QStringLiteral("the plot has no data yet"));
    try {
      write_file_atomic(path.toStdString(), data.toStdString());
    } catch (const std::exception& e) {
      return fail(QString::fromStdString(e.what()));
    }
    return true;
  }
  if (!canvas_) return fail(QStringLiteral("nothing to draw"));
  if (suffix == QLatin1String("png")) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return fail(file.errorString());
    if (!canvas_->grab().save(&file, "PNG")) return fail(QStringLiteral("cannot encode PNG"));
    if (!file.commit()) return fail(file.errorString());
    return true;
  }
  if (suffix == QLatin1String("svg")) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return fail(file.errorString());
    QSvgGenerator svg;
    svg.setOutputDevice(&file);
    svg.setSize(canvas_->size());
    svg.setViewBox(QRect(QPoint(0, 0), canvas_->size()));
    svg.setTitle(title());
    QPainter painter;
    if (!painter.begin(&svg)) return fail(QStringLiteral("cannot start the SVG painter"));
    canvas_->render(&painter);
    painter.end();
    if (!file.commit()) return fail(file.errorString());
    return true;
  }
  return fail(QStringLiteral("unknown format \"%1\" (use .png, .svg or .csv)").arg(suffix));
}

void PlotPanel::exportWithDialog() {
  const QString name = title().toLower().replace(QLatin1Char(' '), QLatin1Char('-'));
  const QString path = QFileDialog::getSaveFileName(
      const_cast<PlotPanel*>(this), tr("Export %1").arg(title()), name + QStringLiteral(".png"),
      tr("PNG image (*.png);;SVG drawing (*.svg);;CSV data (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  if (exportTo(path, &error))
    Q_EMIT message(tr("Saved %1").arg(path));
  else
    Q_EMIT message(error);
}

}  // namespace synergy
