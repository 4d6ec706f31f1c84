// The inspection panels hold the model's data and export it as PNG, SVG and CSV.
#include <QApplication>
#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QToolTip>
#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <QtCharts/QScatterSeries>
#include <QtTest>

#include "model/model.h"
#include "phase_portrait.h"
#include "synergy_panels.h"
#include "synthesis/synthesis.h"

using namespace synergy;

class TestPlots : public QObject {
  Q_OBJECT
  ModelData data_;

 private Q_SLOTS:
  void initTestCase() {
    auto model = std::make_shared<const Model>(load_model(SYNERGY_RESOURCES_DIR "/models/default.synergy.json"));
    auto maps = std::make_shared<const std::vector<PhaseMaps>>(train_maps(*model, style_mix(*model, neutral_style(*model))));
    data_ = {model, maps};
  }

  void sourcesShowEveryCycleSampleAndTheDelayedCopies() {
    SourcesPanel panel;
    panel.setModel(data_);
    const Model& m = *data_.model;
    QCOMPARE(panel.chart()->series().size(), m.source_count());
    auto* s1 = qobject_cast<QLineSeries*>(panel.chart()->series().first());
    QVERIFY(s1);
    QCOMPARE(s1->count(), m.sample_count() + 1);  // the cycle closed
    QCOMPARE(s1->at(5).y(), m.sources(5, 0));
    panel.setSignal(10);
    QCOMPARE(panel.chart()->series().size(), 2 * m.source_count());
    const QStringList lines = panel.csv().split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), m.sample_count() + 1);
    QVERIFY(lines[0].startsWith("phase,s1,s2,s3,s1_delayed_for_"));
    // Pointing at a line says which it is and its value at the nearest sample.
    panel.show();
    s1 = qobject_cast<QLineSeries*>(panel.chart()->series().first());  // setSignal made the series anew
    QVERIFY(s1 && s1->name() == "s1");
    Q_EMIT s1->hovered(QPointF(s1->at(5).x() + 0.2 / m.sample_count(), 0), true);
    QCOMPARE(QToolTip::text(), QString("s1 at phase %1: %2").arg(s1->at(5).x(), 0, 'f', 3).arg(m.sources(5, 0), 0, 'f', 3));
    auto* delayed = qobject_cast<QLineSeries*>(panel.chart()->series().at(1));
    QVERIFY(delayed && delayed->name().startsWith("s1(t "));
    Q_EMIT delayed->hovered(delayed->at(7), true);
    QVERIFY2(QToolTip::text().startsWith(delayed->name() + " at phase "), qPrintable(QToolTip::text()));
  }

  void delaysAndWeightsAreTheModelsMatrices() {
    const Model& m = *data_.model;
    DelaysPanel delays;
    delays.setModel(data_);
    QCOMPARE(delays.matrix()->values().rows(), m.signal_count());
    QCOMPARE(delays.matrix()->values()(7, 2), m.delays(7, 2));
    QVERIFY(delays.matrix()->describeCell(7, 2).startsWith(QString::fromStdString(m.signal_names[7]) + ", s3: "));

    WeightsPanel weights;
    weights.setModel(data_);
    const int sad = m.find_style("sad");
    QVERIFY(sad >= 0);
    weights.setStyle(sad);
    QCOMPARE(weights.matrix()->values()(3, 1), m.styles[static_cast<size_t>(sad)].weights(3, 1));
    weights.setDifference(true);
    const int neutral = neutral_style(m);
    QCOMPARE(weights.matrix()->values()(3, 1),
             m.styles[static_cast<size_t>(sad)].weights(3, 1) - m.styles[static_cast<size_t>(neutral)].weights(3, 1));
  }

  void vafHasFourModels() {
    VafPanel vaf;
    vaf.setModel(data_);
    const QStringList lines = vaf.csv().split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines[0], QString("components,anechoic,pca,ica,fourier"));
    QCOMPARE(lines.size(), 1 + static_cast<int>(data_.model->vaf_table.pca.size()));
    QCOMPARE(lines[3].split(',')[1].toDouble(), data_.model->vaf_table.anechoic[2]);
    // Whole numbers of components on the x axis, one tick per count; the VAF axis ends just
    // above 1 (its largest possible value), not at 1.04.
    auto* x = qobject_cast<QValueAxis*>(vaf.chart()->axes(Qt::Horizontal).value(0));
    auto* y = qobject_cast<QValueAxis*>(vaf.chart()->axes(Qt::Vertical).value(0));
    QVERIFY(x && y);
    QCOMPARE(x->tickType(), QValueAxis::TicksDynamic);
    QCOMPARE(x->tickAnchor(), 1.0);
    QCOMPARE(x->tickInterval(), 1.0);
    QCOMPARE(x->labelFormat(), QString("%d"));
    QVERIFY2(y->max() > 1 && y->max() < 1.02, qPrintable(QString::number(y->max())));
    const VafTable& t = data_.model->vaf_table;
    for (const std::vector<double>* row : {&t.anechoic, &t.pca, &t.ica, &t.fourier})
      for (double v : *row) QVERIFY(y->min() <= v);  // every value in view
    // Pointing at a marker says its model, count and value.
    QScatterSeries* pca_dots = nullptr;
    for (QAbstractSeries* series : vaf.chart()->series())
      if (series->name() == "PCA" && qobject_cast<QScatterSeries*>(series)) pca_dots = qobject_cast<QScatterSeries*>(series);
    QVERIFY(pca_dots);
    Q_EMIT pca_dots->hovered(pca_dots->at(2), true);
    QCOMPARE(vaf.readout(), QString("PCA, 3 components: VAF %1").arg(t.pca[2], 0, 'f', 4));
  }

  void svrShowsTargetPredictionAndAllResiduals() {
    SvrPanel svr;
    svr.setModel(data_);
    svr.select(12, 1);
    QCOMPARE(svr.chart()->series().size(), 2);
    QCOMPARE(svr.residuals()->values().rows(), data_.model->signal_count());
    QCOMPARE(svr.residuals()->values()(12, 1), (*data_.maps)[1].residual_rms()(12));
    const QStringList lines = svr.csv().split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 1 + (*data_.maps)[1].cycle_samples());
    // The prediction column is libsvm's fit: close to the target, within 10 % of the unit-RMS
    // source at every sample (its RMS residual is below 2 %: test_phase_map).
    double worst = 0;
    for (int l = 1; l < lines.size(); ++l) {
      const QStringList c = lines[l].split(',');
      worst = std::max(worst, std::abs(c[1].toDouble() - c[2].toDouble()));
    }
    QVERIFY2(worst < 0.1, qPrintable(QString::number(worst)));
    // Pointing at a prediction marker gives its value.
    svr.show();
    auto* target = qobject_cast<QLineSeries*>(svr.chart()->series().at(0));
    QVERIFY(target);
    Q_EMIT target->hovered(target->at(3), true);
    QCOMPARE(QToolTip::text(), QString("%1 at phase %2: %3")
                                   .arg(target->name())
                                   .arg(target->at(3).x(), 0, 'f', 3)
                                   .arg(lines[4].split(',')[1].toDouble(), 0, 'f', 3));
    auto* prediction = qobject_cast<QScatterSeries*>(svr.chart()->series().at(1));
    QVERIFY(prediction);
    Q_EMIT prediction->hovered(prediction->at(3), true);
    QCOMPARE(QToolTip::text(), QString("SVR prediction at phase %1: %2")
                                   .arg(prediction->at(3).x(), 0, 'f', 3)
                                   .arg(lines[4].split(',')[2].toDouble(), 0, 'f', 3));
  }

  void phasePortraitKeepsNormalisedStates() {
    PhasePortraitPanel panel;
    panel.setModel(data_);
    QVERIFY(panel.csv().isEmpty());
    const std::vector<PhaseMaps>& maps = *data_.maps;
    const double w = 6.0;
    const int sample[3] = {0, 10, 20};
    panel.pushStates({maps[0].cycle_state(sample[0], w), maps[1].cycle_state(sample[1], w),
                      maps[2].cycle_state(sample[2], w)},
                     {w, w, w});
    // On the cycle, the normalised state is the cycle's own input: each oscillator's state at a
    // cycle sample, normalised by its own map, is that sample's input (to rounding: the state is
    // the input times the amplitude and omega0, divided by them again).
    for (int j = 0; j < 3; ++j) {
      QCOMPARE(panel.history(j).size(), size_t{1});
      const double off = (panel.history(j).back() - maps[static_cast<size_t>(j)].cycle_input(sample[j])).norm();
      QVERIFY2(off < 1e-12, qPrintable(QString("oscillator %1: %2 from the cycle's input").arg(j).arg(off)));
    }
    QVERIFY(panel.csv().startsWith("sample,y1,v1,y2,v2,y3,v3\n0,"));
  }

  void exportsPngSvgCsvAndNamesTheFileOnFailure() {
    QTemporaryDir dir;
    SourcesPanel panel;
    panel.setModel(data_);
    panel.resize(500, 400);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel) || QGuiApplication::platformName() == "offscreen");
    QString error;
    QVERIFY2(panel.exportTo(dir.filePath("s.png"), &error), qPrintable(error));
    QVERIFY(!QImage(dir.filePath("s.png")).isNull());
    QVERIFY2(panel.exportTo(dir.filePath("s.svg"), &error), qPrintable(error));
    QFile svg(dir.filePath("s.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray text = svg.readAll();
    QVERIFY(text.contains("<svg"));
    QVERIFY(text.contains("<path") || text.contains("<polyline"));
    QVERIFY2(panel.exportTo(dir.filePath("s.csv"), &error), qPrintable(error));
    QFile csv(dir.filePath("s.csv"));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QCOMPARE(QString::fromUtf8(csv.readAll()), panel.csv());

    QVERIFY(!panel.exportTo(dir.filePath("s.gif"), &error));
    QVERIFY(error.contains("s.gif") && error.contains("unknown format"));
    QVERIFY(!panel.exportTo(dir.filePath("missing/dir/s.csv"), &error));
    QVERIFY2(error.startsWith(dir.filePath("missing/dir/s.csv") + ": "), qPrintable(error));
    QVERIFY(!panel.exportTo(dir.filePath("missing/dir/s.png"), &error));
    QVERIFY(error.contains("missing/dir/s.png"));
  }
};

int main(int argc, char** argv) {
  // Charts draw without OpenGL: the offscreen platform serves when there is no display.
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  TestPlots test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_plots.moc"
