#include "synergy_panels.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QCursor>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollArea>
#include <QSplitter>
#include <QTextStream>
#include <QToolTip>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>
#include <QtCharts/QLegendMarker>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>

#include "synergy/anechoic.h"

namespace synergy {

namespace {

const QColor kSourceColours[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),
                                 QColor(148, 103, 189), QColor(255, 127, 14), QColor(140, 86, 75),
                                 QColor(227, 119, 194), QColor(127, 127, 127)};

QColor source_colour(int j) { return kSourceColours[j % 8]; }

// Pointing at a line or a marker of `series` shows the sample nearest the pointer's phase in a
// tooltip: the series' name, the phase and the value.
void show_values_on_hover(QXYSeries* series, QChartView* view) {
  QObject::connect(series, &QXYSeries::hovered, view, [series, view](const QPointF& p, bool over) {
    if (!over || series->count() == 0) return;
    int nearest = 0;
    for (int k = 1; k < series->count(); ++k)
      if (std::abs(series->at(k).x() - p.x()) < std::abs(series->at(nearest).x() - p.x())) nearest = k;
    const QPointF q = series->at(nearest);
    QToolTip::showText(QCursor::pos(),
                       QObject::tr("%1 at phase %2: %3").arg(series->name()).arg(q.x(), 0, 'f', 3).arg(q.y(), 0, 'f', 3),
                       view);
  });
}

QChartView* make_chart_view(QWidget* parent) {
  auto* chart = new QChart;
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setMargins(QMargins(4, 4, 4, 4));
  auto* view = new QChartView(chart, parent);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(240, 180);
  return view;
}

void set_axes(QChart* chart, const QString& x_title, double x0, double x1, const QString& y_title,
              double y0, double y1) {
  for (QAbstractAxis* axis : chart->axes()) {
    chart->removeAxis(axis);
    delete axis;
  }
  auto* x = new QValueAxis;
  x->setTitleText(x_title);
  x->setRange(x0, x1);
  auto* y = new QValueAxis;
  y->setTitleText(y_title);
  if (!(y1 > y0)) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y->setRange(y0 - pad, y1 + pad);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (QAbstractSeries* s : chart->series()) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
}

// A heat map of every signal scrolls within its tab when the tab is lower than its minimum
// height (every second row labelled), so the other tabs keep the dock's height.
QScrollArea* scrolling_matrix(MatrixView* matrix, QWidget* parent) {
  auto* area = new QScrollArea(parent);
  area->setWidget(matrix);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  return area;
}

QStringList signal_labels(const Model& m) {
  QStringList out;
  for (const std::string& s : m.signal_names) out << QString::fromStdString(s);
  return out;
}

QStringList source_labels(const Model& m) {
  QStringList out;
  for (int j = 0; j < m.source_count(); ++j) out << QStringLiteral("s%1").arg(j + 1);
  return out;
}

QString matrix_csv(const MatrixView* m) {
  if (m->values().size() == 0) return {};
  QString text;
  QTextStream out(&text);
  out << "row";
  for (const QString& c : m->columnLabels()) out << ',' << c;
  out << '\n';
  for (int i = 0; i < m->values().rows(); ++i) {
    out << (i < m->rowLabels().size() ? m->rowLabels()[i] : QString::number(i));
    for (int j = 0; j < m->values().cols(); ++j) out << ',' << QString::number(m->values()(i, j), 'g', 17);
    out << '\n';
  }
  return text;
}

}  // namespace

// ---- SourcesPanel ------------------------------------------------------------------------------

SourcesPanel::SourcesPanel(QWidget* parent) : PlotPanel(tr("Sources"), parent) {
  controls()->addWidget(new QLabel(tr("delayed for"), this));
  signal_ = new QComboBox(this);
  signal_->setToolTip(tr("Show every source shifted by this signal's delays, s_j(t - tau_ij)"));
  controls()->addWidget(signal_);
  auto* canvas = new QWidget(this);
  auto* column = new QVBoxLayout(canvas);
  column->setContentsMargins(0, 0, 0, 0);
  view_ = make_chart_view(canvas);
  caption_ = new QLabel(canvas);
  caption_->setWordWrap(true);
  caption_->setAutoFillBackground(true);  // drawn into exported images too
  caption_->setContentsMargins(6, 0, 6, 4);
  caption_->hide();
  column->addWidget(view_, 1);
  column->addWidget(caption_);
  setCanvas(canvas);
  connect(signal_, &QComboBox::currentIndexChanged, this, [this] { rebuild(); });
}

void SourcesPanel::setModel(const ModelData& data) {
  data_ = data;
  const QSignalBlocker block(signal_);
  signal_->clear();
  signal_->addItem(tr("(none)"));
  if (data_.model) signal_->addItems(signal_labels(*data_.model));
  rebuild();
}

void SourcesPanel::setSignal(int signal) { signal_->setCurrentIndex(signal + 1); }

void SourcesPanel::rebuild() {
  QChart* chart = view_->chart();
  chart->removeAllSeries();
  caption_->hide();
  if (!data_.model) return;
  const Model& m = *data_.model;
  const int n = m.sample_count();
  const int signal = signal_->currentIndex() - 1;
  double lo = 0, hi = 0;
  QStringList shifts;
  for (int j = 0; j < m.source_count(); ++j) {
    auto* s = new QLineSeries;
    s->setName(QStringLiteral("s%1").arg(j + 1));
    s->setPen(QPen(source_colour(j), 2));
    for (int t = 0; t <= n; ++t) s->append(static_cast<double>(t) / n, m.sources(t % n, j));
    show_values_on_hover(s, view_);
    lo = std::min(lo, m.sources.col(j).minCoeff());
    hi = std::max(hi, m.sources.col(j).maxCoeff());
    chart->addSeries(s);
    if (signal >= 0 && signal < m.signal_count()) {
      const Eigen::VectorXd d = delayed(m.sources.col(j), m.delays(signal, j));
      auto* ds = new QLineSeries;
      const double tau = m.delays(signal, j);
      // s(t - tau): a negative delay reads as t + |tau|, not "t - -0.1".
      const QString shifted = QStringLiteral("s%1(t %2 %3)")
                                  .arg(j + 1)
                                  .arg(tau < 0 ? QStringLiteral("+") : QStringLiteral("−"))
                                  .arg(std::abs(tau), 0, 'f', 3);
      ds->setName(shifted);
      QPen pen(source_colour(j), 1.5, Qt::DashLine);
      ds->setPen(pen);
      for (int t = 0; t <= n; ++t) ds->append(static_cast<double>(t) / n, d(t % n));
      show_values_on_hover(ds, view_);
      chart->addSeries(ds);
      chart->legend()->markers(ds).first()->setVisible(false);
      shifts << QStringLiteral("<span style=\"color:%1\">%2</span>").arg(source_colour(j).name(), shifted.toHtmlEscaped());
    }
  }
  caption_->setVisible(!shifts.isEmpty());
  if (!shifts.isEmpty())
    caption_->setText(tr("Dashed, delayed for %1 (cycles): %2")
                          .arg(QString::fromStdString(m.signal_names[static_cast<size_t>(signal)]).toHtmlEscaped(),
                               shifts.join(QStringLiteral(", "))));
  set_axes(chart, tr("phase of the gait cycle"), 0, 1, tr("source (unit RMS)"), lo, hi);
}

QString SourcesPanel::csv() const {
  if (!data_.model) return {};
  const Model& m = *data_.model;
  const int signal = signal_->currentIndex() - 1;
  QString text;
  QTextStream out(&text);
  out << "phase";
  for (int j = 0; j < m.source_count(); ++j) out << ",s" << j + 1;
  std::vector<Eigen::VectorXd> shifted;
  if (signal >= 0) {
    for (int j = 0; j < m.source_count(); ++j) {
      out << ",s" << j + 1 << "_delayed_for_" << QString::fromStdString(m.signal_names[static_cast<size_t>(signal)]);
      shifted.push_back(delayed(m.sources.col(j), m.delays(signal, j)));
    }
  }
  out << '\n';
  for (int t = 0; t < m.sample_count(); ++t) {
    out << QString::number(static_cast<double>(t) / m.sample_count(), 'g', 17);
    for (int j = 0; j < m.source_count(); ++j) out << ',' << QString::number(m.sources(t, j), 'g', 17);
    for (const Eigen::VectorXd& d : shifted) out << ',' << QString::number(d(t), 'g', 17);
    out << '\n';
  }
  return text;
}

// ---- DelaysPanel -------------------------------------------------------------------------------

DelaysPanel::DelaysPanel(QWidget* parent) : PlotPanel(tr("Delays"), parent) {
  matrix_ = new MatrixView(this);
  setCanvas(matrix_, scrolling_matrix(matrix_, this));
}

void DelaysPanel::setModel(const ModelData& data) {
  if (!data.model) {
    matrix_->setMatrix({}, {}, {}, {}, MatrixView::Scale::Diverging);
    return;
  }
  matrix_->setMatrix(data.model->delays, signal_labels(*data.model), source_labels(*data.model),
                     tr("cycles"), MatrixView::Scale::Diverging);
}

QString DelaysPanel::csv() const { return matrix_csv(matrix_); }

// ---- WeightsPanel ------------------------------------------------------------------------------

WeightsPanel::WeightsPanel(QWidget* parent) : PlotPanel(tr("Weights"), parent) {
  style_ = new QComboBox(this);
  controls()->addWidget(style_);
  difference_ = new QCheckBox(tr("− neutral"), this);
  difference_->setToolTip(tr("Show the difference to the neutral style's weights"));
  controls()->addWidget(difference_);
  matrix_ = new MatrixView(this);
  setCanvas(matrix_, scrolling_matrix(matrix_, this));
  connect(style_, &QComboBox::currentIndexChanged, this, [this] { rebuild(); });
  connect(difference_, &QCheckBox::toggled, this, [this] { rebuild(); });
}

void WeightsPanel::setModel(const ModelData& data) {
  data_ = data;
  const QSignalBlocker block(style_);
  style_->clear();
  if (data_.model)
    for (const StyleModel& s : data_.model->styles) style_->addItem(QString::fromStdString(s.name));
  if (data_.model && !data_.model->styles.empty()) {
    const int happy = data_.model->find_style("happy");
    style_->setCurrentIndex(happy >= 0 ? happy : 0);
  }
  rebuild();
}

void WeightsPanel::setStyle(int style) { style_->setCurrentIndex(style); }
void WeightsPanel::setDifference(bool difference) { difference_->setChecked(difference); }

void WeightsPanel::rebuild() {
  const int s = style_->currentIndex();
  if (!data_.model || s < 0 || s >= static_cast<int>(data_.model->styles.size())) {
    matrix_->setMatrix({}, {}, {}, {}, MatrixView::Scale::Diverging);
    return;
  }
  const Model& m = *data_.model;
  Eigen::MatrixXd w = m.styles[static_cast<size_t>(s)].weights;
  QString unit = tr("rad");
  if (difference_->isChecked()) {
    w -= m.styles[static_cast<size_t>(neutral_style(m))].weights;
    unit = tr("rad vs %1").arg(QString::fromStdString(m.styles[static_cast<size_t>(neutral_style(m))].name));
  }
  matrix_->setMatrix(w, signal_labels(m), source_labels(m), unit, MatrixView::Scale::Diverging);
}

QString WeightsPanel::csv() const { return matrix_csv(matrix_); }

// ---- VafPanel ----------------------------------------------------------------------------------

VafPanel::VafPanel(QWidget* parent) : PlotPanel(tr("Variance accounted for"), parent) {
  // The chart (what Export writes) with a readout line under it.
  auto* shown = new QWidget(this);
  auto* column = new QVBoxLayout(shown);
  column->setContentsMargins(0, 0, 0, 0);
  view_ = make_chart_view(shown);
  readout_ = new QLabel(tr("Point at a marker for its value"), shown);
  // The readout takes the width there is (the tooltip says it whole): it must not widen the dock.
  readout_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  column->addWidget(view_, 1);
  column->addWidget(readout_);
  setCanvas(view_, shown);
}

QString VafPanel::readout() const { return readout_->text(); }

void VafPanel::setModel(const ModelData& data) {
  data_ = data;
  readout_->setText(tr("Point at a marker for its value"));
  QChart* chart = view_->chart();
  chart->removeAllSeries();
  if (!data_.model) return;
  const VafTable& t = data_.model->vaf_table;
  const std::pair<const char*, const std::vector<double>*> rows[] = {
      {"anechoic", &t.anechoic}, {"PCA", &t.pca}, {"ICA", &t.ica}, {"Fourier", &t.fourier}};
  int k_max = 1;
  double lo = 1;
  int colour = 0;
  for (const auto& [name, values] : rows) {
    auto* line = new QLineSeries;
    line->setName(QString::fromLatin1(name));
    line->setPen(QPen(source_colour(colour), 2));
    auto* dots = new QScatterSeries;
    dots->setName(QString::fromLatin1(name));  // its legend marker is hidden: the line's shows
    dots->setMarkerSize(7);
    dots->setColor(source_colour(colour++));
    for (size_t k = 0; k < values->size(); ++k) {
      line->append(static_cast<double>(k + 1), (*values)[k]);
      dots->append(static_cast<double>(k + 1), (*values)[k]);
      lo = std::min(lo, (*values)[k]);
    }
    k_max = std::max(k_max, static_cast<int>(values->size()));
    chart->addSeries(line);
    chart->addSeries(dots);
    chart->legend()->markers(dots).first()->setVisible(false);
    const QString model = QString::fromLatin1(name);
    connect(dots, &QScatterSeries::hovered, this, [this, model](const QPointF& p, bool over) {
      if (!over) return;
      const int k = static_cast<int>(std::lround(p.x()));
      const QString count = k == 1 ? tr("1 component") : tr("%1 components").arg(k);
      readout_->setText(tr("%1, %2: VAF %3").arg(model, count).arg(p.y(), 0, 'f', 4));
      QToolTip::showText(QCursor::pos(), readout_->text(), view_);
    });
  }
  set_axes(chart, tr("number of components"), 0.5, k_max + 0.5, tr("VAF"), std::max(0.0, lo), 1.0);
  // Components are counted: a tick and a whole-number label at each count, none between. VAF
  // is at most 1: ticks every 0.1 from 1 down, the top just above 1 so the markers there show
  // whole, and no label above 1.
  auto* x = qobject_cast<QValueAxis*>(chart->axes(Qt::Horizontal).value(0));
  auto* y = qobject_cast<QValueAxis*>(chart->axes(Qt::Vertical).value(0));
  if (x && y) {
    x->setTickType(QValueAxis::TicksDynamic);
    x->setTickAnchor(1);
    x->setTickInterval(1);
    x->setLabelFormat(QStringLiteral("%d"));
    const double bottom = std::max(0.0, std::floor((std::max(0.0, lo) - 0.02) * 10) / 10);
    y->setRange(bottom, 1.015);
    y->setTickType(QValueAxis::TicksDynamic);
    y->setTickAnchor(1.0);
    y->setTickInterval(bottom < 0.5 ? 0.2 : 0.1);
    y->setLabelFormat(QStringLiteral("%.1f"));
  }
}

QString VafPanel::csv() const {
  if (!data_.model) return {};
  const VafTable& t = data_.model->vaf_table;
  const size_t k_max = std::max({t.anechoic.size(), t.pca.size(), t.ica.size(), t.fourier.size()});
  QString text;
  QTextStream out(&text);
  out << "components,anechoic,pca,ica,fourier\n";
  auto cell = [](const std::vector<double>& v, size_t k) {
    return k < v.size() ? QString::number(v[k], 'g', 17) : QString();
  };
  for (size_t k = 0; k < k_max; ++k)
    out << k + 1 << ',' << cell(t.anechoic, k) << ',' << cell(t.pca, k) << ',' << cell(t.ica, k) << ','
        << cell(t.fourier, k) << '\n';
  return text;
}

// ---- SvrPanel ----------------------------------------------------------------------------------

SvrPanel::SvrPanel(QWidget* parent) : PlotPanel(tr("SVR fit"), parent) {
  signal_ = new QComboBox(this);
  source_ = new QComboBox(this);
  controls()->addWidget(signal_);
  controls()->addWidget(source_);
  // The fit's caption above the chart (a chart title is elided to the chart's width), the chart
  // with the larger share, and the residuals of the 64 maps labelled every few rows (hover one
  // for its name and values).
  auto* canvas = new QWidget(this);
  auto* column = new QVBoxLayout(canvas);
  column->setContentsMargins(0, 0, 0, 0);
  caption_ = new QLabel(canvas);
  caption_->setWordWrap(true);
  caption_->setAutoFillBackground(true);
  caption_->setContentsMargins(6, 2, 6, 0);
  auto* split = new QSplitter(Qt::Vertical, canvas);
  view_ = make_chart_view(split);
  view_->setMinimumHeight(220);  // room for the axes' titles and tick labels, whole
  residuals_ = new MatrixView(split);
  residuals_->setToolTip(tr("Residual RMS of every map, relative to its source's standard deviation"));
  residuals_->setMinimumLabelStep(16);
  split->addWidget(view_);
  split->addWidget(residuals_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  column->addWidget(caption_);
  column->addWidget(split, 1);
  setCanvas(canvas);
  connect(signal_, &QComboBox::currentIndexChanged, this, [this] { rebuild(); });
  connect(source_, &QComboBox::currentIndexChanged, this, [this] { rebuild(); });
}

void SvrPanel::setModel(const ModelData& data) {
  data_ = data;
  {
    const QSignalBlocker b1(signal_), b2(source_);
    signal_->clear();
    source_->clear();
    if (data_.model) {
      signal_->addItems(signal_labels(*data_.model));
      source_->addItems(source_labels(*data_.model));
    }
  }
  if (data_.model && data_.maps && static_cast<int>(data_.maps->size()) == data_.model->source_count()) {
    const Model& m = *data_.model;
    Eigen::MatrixXd r(m.signal_count(), m.source_count());
    for (int j = 0; j < m.source_count(); ++j) r.col(j) = (*data_.maps)[static_cast<size_t>(j)].residual_rms();
    residuals_->setMatrix(r, signal_labels(m), source_labels(m), tr("rel. RMS"), MatrixView::Scale::Sequential);
  } else {
    residuals_->setMatrix({}, {}, {}, {}, MatrixView::Scale::Sequential);
  }
  rebuild();
}

void SvrPanel::select(int signal, int source) {
  const QSignalBlocker b(signal_);
  signal_->setCurrentIndex(signal);
  source_->setCurrentIndex(source);
  rebuild();
}

void SvrPanel::rebuild() {
  QChart* chart = view_->chart();
  chart->removeAllSeries();
  const int i = signal_->currentIndex(), j = source_->currentIndex();
  if (!data_.model || !data_.maps || i < 0 || j < 0 || j >= static_cast<int>(data_.maps->size())) {
    caption_->setText(data_.model ? tr("maps not trained yet") : QString());
    return;
  }
  const PhaseMaps& maps = (*data_.maps)[static_cast<size_t>(j)];
  const Eigen::MatrixXd target = maps.targets(), predicted = maps.predictions();
  const int n = maps.cycle_samples();
  auto* t = new QLineSeries;
  t->setName(tr("target s%1(t − τ)").arg(j + 1));
  t->setPen(QPen(source_colour(j), 2));
  auto* p = new QScatterSeries;
  p->setName(tr("SVR prediction"));
  p->setMarkerSize(6);
  p->setColor(Qt::black);
  for (int l = 0; l <= n; ++l) t->append(static_cast<double>(l) / n, target(l % n, i));
  for (int l = 0; l < n; ++l) p->append(static_cast<double>(l) / n, predicted(l, i));
  show_values_on_hover(t, view_);
  show_values_on_hover(p, view_);
  chart->addSeries(t);
  chart->addSeries(p);
  caption_->setText(tr("%1, source %2: residual %3 %")
                      .arg(signal_->currentText())
                      .arg(j + 1)
                      .arg(100 * maps.residual_rms()(i), 0, 'f', 2));
  set_axes(chart, tr("oscillator phase (cycles)"), 0, 1, tr("delayed source"),
           std::min(target.col(i).minCoeff(), predicted.col(i).minCoeff()),
           std::max(target.col(i).maxCoeff(), predicted.col(i).maxCoeff()));
}

QString SvrPanel::csv() const {
  const int i = signal_->currentIndex(), j = source_->currentIndex();
  if (!data_.model || !data_.maps || i < 0 || j < 0 || j >= static_cast<int>(data_.maps->size())) return {};
  const PhaseMaps& maps = (*data_.maps)[static_cast<size_t>(j)];
  const Eigen::MatrixXd target = maps.targets(), predicted = maps.predictions();
  QString text;
  QTextStream out(&text);
  out << "phase,target,prediction\n";
  for (int l = 0; l < maps.cycle_samples(); ++l)
    out << QString::number(static_cast<double>(l) / maps.cycle_samples(), 'g', 17) << ','
        << QString::number(target(l, i), 'g', 17) << ',' << QString::number(predicted(l, i), 'g', 17) << '\n';
  return text;
}

}  // namespace synergy
