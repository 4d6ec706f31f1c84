// A titled panel around one plot, with controls on its header row and an Export button that
// writes the plot as PNG or SVG, or its data as CSV (every plot of the studio exports all three).
#pragma once

#include <QString>
#include <QWidget>

class QHBoxLayout;
class QLabel;
class QToolButton;

namespace synergy {

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPanel(const QString& title, QWidget* parent = nullptr);

  // The plot's data as CSV (a header row, then one row per sample), empty when there is none.
  virtual QString csv() const = 0;

  // Writes the plot to `path`: .png (raster of the canvas), .svg (vector) or .csv (data).
  // Returns false and sets `error` (naming the file and the reason) on failure; the write of
  // CSV is atomic, PNG and SVG are written to a temporary file and renamed.
  bool exportTo(const QString& path, QString* error) const;

  // The widget that is drawn into PNG/SVG files.
  QWidget* canvas() const { return canvas_; }
  QString title() const;

 Q_SIGNALS:
  void message(const QString& text);

 protected:
  void setCanvas(QWidget* canvas);
  // `canvas` is drawn into files, `shown` (holding it, e.g. a scroll area) goes into the panel.
  void setCanvas(QWidget* canvas, QWidget* shown);
  QHBoxLayout* controls() const { return controls_; }

 private:
  void exportWithDialog();

  QLabel* title_;
  QHBoxLayout* controls_;
  QToolButton* export_;
  QWidget* canvas_ = nullptr;
};

}  // namespace synergy
