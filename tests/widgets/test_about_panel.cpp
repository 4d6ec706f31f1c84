// The widgets library links Qt 6, VTK and OpenCV, and the GUI starts and draws its window.
#include <QApplication>
#include <QImage>
#include <QLabel>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "about_panel.h"
#include "synergy_version.h"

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

  void namesTheLicences() {
    // The code's licence and holder, and the bundled model's licence with the attribution the
    // motion data asks for, word for word (LICENSE, .reuse/dep5, packaging/debian/copyright).
    synergy::AboutPanel panel;
    auto* label = panel.findChild<QLabel*>("licence");
    QVERIFY(label);
    const QString text = label->text();
    QVERIFY(text.contains("Copyright \u00a9 2026 The Synergy Studio developers"));
    QVERIFY(text.contains("(BSD-3-Clause)"));
    QVERIFY(text.contains("Motion data: Bandai Namco Research Motion Dataset, Bandai Namco Research Inc., CC BY-NC 4.0."));
    QVERIFY(text.contains("non-commercial"));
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

  void helpAndVersionNeedNoDisplay() {
    // synergy-studio --help and --version print and exit 0 with no display to connect to (no
    // DISPLAY, no WAYLAND_DISPLAY, no QT_QPA_PLATFORM): a console application answers them.
    for (const QString& option : {QStringLiteral("--help"), QStringLiteral("--version")}) {
      QProcess p;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) env.remove(QString::fromLatin1(v));
      p.setProcessEnvironment(env);
      p.start(QStringLiteral(SYNERGY_STUDIO), {option});
      QVERIFY(p.waitForFinished(30000));
      const QString out = QString::fromUtf8(p.readAllStandardOutput());
      QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0,
               qPrintable(option + ": " + QString::fromUtf8(p.readAllStandardError())));
      QVERIFY2(out.contains(option == QStringLiteral("--help") ? QStringLiteral("Usage:") : QStringLiteral(SYNERGY_VERSION)),
               qPrintable(out));
    }
  }

  void studioOpensFilesGivenOnTheCommandLine() {
    // What a file manager passes through the desktop entry's %F: a model, a scenario and
    // captures open (and the screenshot is taken); a file of another kind, or a second model,
    // is refused before any window opens, naming the file.
    const auto studio = [](const QStringList& args) {
      QProcess p;
      QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
      if (!env.contains("DISPLAY")) env.insert("QT_QPA_PLATFORM", "offscreen");
      p.setProcessEnvironment(env);
      p.start(QStringLiteral(SYNERGY_STUDIO), args);
      p.waitForFinished(60000);
      return std::make_pair(p.exitCode(), QString::fromUtf8(p.readAllStandardError() + p.readAllStandardOutput()));
    };
    const auto [bad, bad_err] = studio({"notes.txt"});
    QCOMPARE(bad, 2);
    // The last line: Qt may say something of its own first (XDG_RUNTIME_DIR not set).
    QCOMPARE(bad_err.trimmed().split('\n').last(), QString("synergy-studio: notes.txt: expected a model (*.synergy.json), a scenario (*.json) "
                                        "or capture files (*.bvh, *.amc)"));
    const QString model = QStringLiteral(SYNERGY_RESOURCES_DIR "/models/default.synergy.json");
    const auto [two, two_err] = studio({model, "other.synergy.json"});
    QCOMPARE(two, 2);
    QVERIFY2(two_err.contains("other.synergy.json: a second model (" + model + " is open); give one at most"),
             qPrintable(two_err));
    if (qEnvironmentVariableIsEmpty("DISPLAY"))
      QSKIP("no X display: run the GUI tests under xvfb-run (scripts/check does)");
    QTemporaryDir temp;
    const QString png = temp.filePath("shot.png");
    const auto [ok, ok_err] = studio({model, QStringLiteral(SYNERGY_RESOURCES_DIR "/scenarios/plaza.json"),
                                      QStringLiteral(SYNERGY_TEST_DATA_DIR "/good/small_crlf_tabs.bvh"), "--screenshot",
                                      png, "--quit-after", "0", "--size", "800x500"});
    QVERIFY2(ok == 0, qPrintable(ok_err));
    QCOMPARE(QImage(png).size(), QSize(800, 500));
    QVERIFY2(ok_err.contains(": scenario plaza, 1 capture file(s) in the Data tab"), qPrintable(ok_err));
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
