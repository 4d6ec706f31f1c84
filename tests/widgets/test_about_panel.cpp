// The widgets library links Qt 6, VTK and OpenCV, and the GUI starts and draws its window.
#include <QApplication>
#include <QImage>
#include <QLabel>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "about_panel.h"

class TestAboutPanel : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void namesTheLibraries() {
    const QStringList v = synergy::library_versions();
    QCOMPARE(v.size(), 5);
    QVERIFY(v[0].startsWith("Synergy Studio "));
    QVERIFY(v[1].startsWith("Qt 6."));
    QVERIFY(v[2].startsWith("VTK 9."));
    QVERIFY(v[3].startsWith("OpenCV 4."));
    QVERIFY(v[4].startsWith("Eigen 3.4"));
    synergy::AboutPanel panel;
    auto* label = panel.findChild<QLabel*>("versions");
    QVERIFY(label);
    QVERIFY(label->text().contains("VTK 9."));
  }

  void studioTakesAScreenshot() {
    if (qEnvironmentVariableIsEmpty("DISPLAY"))
      QSKIP("no X display: run the GUI tests under xvfb-run (scripts/check does)");
    QTemporaryDir temp;
    const QString png = temp.filePath("synergy_studio_test_shot.png");
    QProcess p;
    p.start(QStringLiteral(SYNERGY_STUDIO), {"--screenshot", png, "--quit-after", "1", "--size", "1280x760"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    QImage img(png);
    QVERIFY(!img.isNull());
    QCOMPARE(img.size(), QSize(1280, 760));
    // Not blank: the text is drawn in a colour that differs from the background.
    QSet<QRgb> colours;
    for (int y = 0; y < img.height(); y += 3)
      for (int x = 0; x < img.width(); x += 3) colours.insert(img.pixel(x, y));
    QVERIFY(colours.size() > 4);
  }
};

// Without an X display (a plain `ctest` outside xvfb-run) the widget parts still run on Qt's
// offscreen platform; the GUI process test then skips, saying why.
int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
    qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  TestAboutPanel test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_about_panel.moc"
