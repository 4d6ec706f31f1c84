// synergy-studio: the desktop application. Everything is in widgets/StudioWindow; this file
// reads the command line and, for scripts, takes a screenshot or measures the frame rate.
//   synergy-studio [--model M] [--scenario S] [--screenshot FILE.png --quit-after SECONDS]
//                  [--benchmark [--avatars N] [--seconds S]]
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>

#include "control_panel.h"
#include "scene_driver.h"
#include "studio_window.h"
#include "synergy_version.h"
#include "util/resources.h"
#include "vtk_view.h"

namespace {

// --benchmark: the scene's frame rate with N avatars of a generated scenario, printed.
void run_benchmark(synergy::StudioWindow& window, int avatars, double seconds, const QString& resources,
                   QSize view_size) {
  window.openScenario(QDir(resources).filePath(QStringLiteral("scenarios/plaza.json")));
  QTimer::singleShot(0, &window, [&window, avatars, seconds, view_size] {
    if (!window.waitUntilReady(60000)) {
      std::fprintf(stderr, "synergy-studio: the scene did not start: %s\n", qPrintable(window.lastMessage()));
      QApplication::exit(1);
      return;
    }
    Q_EMIT window.controls()->avatarCountChosen(avatars);
    window.waitUntilReady(60000);
    // The 3D view alone at the requested size: docks hidden, the window grown around the view.
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) dock->hide();
    QApplication::processEvents();
    window.resize(view_size.width() + window.width() - window.view()->width(),
                  view_size.height() + window.height() - window.view()->height());
    QApplication::processEvents();
    auto* frames = new int(0);
    auto* clock = new QElapsedTimer;
    QObject::connect(window.view(), &synergy::VtkView::framePainted, &window, [frames] { ++*frames; });
    clock->start();
    QTimer::singleShot(static_cast<int>(seconds * 1000), &window, [&window, frames, clock] {
      const double s = static_cast<double>(clock->elapsed()) / 1000.0;
      const synergy::Simulation* sim = window.driver()->simulation();
      std::printf("{\"avatars\": %d, \"width\": %d, \"height\": %d, \"frames\": %d, \"seconds\": %.2f, "
                  "\"fps\": %.1f, \"last_frame_ms\": %.2f}\n",
                  sim ? sim->size() : 0, window.view()->width(), window.view()->height(), *frames, s, *frames / s,
                  window.view()->lastFrameMs());
      std::fflush(stdout);
      QApplication::exit(0);
    });
  });
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(synergy::VtkView::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("synergy-studio"));
  QApplication::setApplicationName(QStringLiteral("Synergy Studio"));
  QApplication::setApplicationVersion(QStringLiteral(SYNERGY_VERSION));
  // The desktop entry's id, so shells match the window to the menu entry and its icon.
  QGuiApplication::setDesktopFileName(QStringLiteral("io.github.synergy_studio.SynergyStudio"));
  QCommandLineParser cli;
  cli.setApplicationDescription(QStringLiteral(
      "Synergy Studio: self-organised character animation from synergies learned from motion capture.\n"
      "Opens the bundled default model with a bundled scenario walking."));
  cli.addHelpOption();
  cli.addVersionOption();
  const QCommandLineOption model({QStringLiteral("m"), QStringLiteral("model")},
                                 QStringLiteral("Open the model <file> (*.synergy.json)."), QStringLiteral("file"));
  const QCommandLineOption scenario({QStringLiteral("s"), QStringLiteral("scenario")},
                                    QStringLiteral("Run the scenario <file> (JSON)."), QStringLiteral("file"));
  const QCommandLineOption shot(QStringLiteral("screenshot"),
                                QStringLiteral("Save a PNG of the window to <file>, then quit."), QStringLiteral("file"));
  const QCommandLineOption quit_after(QStringLiteral("quit-after"),
                                      QStringLiteral("With --screenshot: let the scene run <seconds> first (default 3)."),
                                      QStringLiteral("seconds"), QStringLiteral("3"));
  const QCommandLineOption size(QStringLiteral("size"),
                                QStringLiteral("Window size <w>x<h> (default 1440x900); with --benchmark the 3D view's."),
                                QStringLiteral("wxh"), QStringLiteral("1440x900"));
  const QCommandLineOption bench(QStringLiteral("benchmark"),
                                 QStringLiteral("Print the scene's frame rate with --avatars avatars (plaza scenario)."));
  const QCommandLineOption avatars(QStringLiteral("avatars"), QStringLiteral("Avatars for --benchmark (default 200)."),
                                   QStringLiteral("n"), QStringLiteral("200"));
  const QCommandLineOption seconds(QStringLiteral("seconds"), QStringLiteral("Seconds for --benchmark (default 5)."),
                                   QStringLiteral("s"), QStringLiteral("5"));
  for (const auto& o : {model, scenario, shot, quit_after, size, bench, avatars, seconds}) cli.addOption(o);
  cli.process(app);

  synergy::StudioOptions options;
  options.model = cli.value(model);
  options.scenario = cli.value(scenario);
  options.resources = QString::fromStdString(
      synergy::find_resource_dir(synergy::executable_dir(), SYNERGY_BUILD_TREE_RESOURCES));
  // Scripted runs (screenshots, benchmarks) neither read nor change the user's settings.
  options.restore_settings = !cli.isSet(shot) && !cli.isSet(bench);
  synergy::StudioWindow window(options);
  const QStringList wh = cli.value(size).split(QLatin1Char('x'));
  if (!options.restore_settings && wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
  window.show();

  if (cli.isSet(shot)) {
    const QString path = cli.value(shot);
    bool ok_number = false;
    const double wait_s = cli.value(quit_after).toDouble(&ok_number);
    if (!ok_number || wait_s < 0 || wait_s > 3600) {
      std::fprintf(stderr, "synergy-studio: --quit-after: expected seconds in 0..3600, got \"%s\"\n",
                   qPrintable(cli.value(quit_after)));
      return 2;
    }
    QTimer::singleShot(0, &window, [&window, path, wait_s] {
      window.waitUntilReady(60000);
      QTimer::singleShot(static_cast<int>(wait_s * 1000), &window, [&window, path] {
        const bool ok = window.saveScreenshot(path);
        if (!ok) std::fprintf(stderr, "synergy-studio: cannot write screenshot %s\n", qPrintable(path));
        QApplication::exit(ok ? 0 : 1);
      });
    });
  } else if (cli.isSet(bench)) {
    bool ok_n = false, ok_s = false;
    const int n = cli.value(avatars).toInt(&ok_n);
    const double s = cli.value(seconds).toDouble(&ok_s);
    if (!ok_n || n < 1 || n > 10000 || !ok_s || s <= 0 || s > 600) {
      std::fprintf(stderr, "synergy-studio: --avatars must be 1..10000 and --seconds 0..600\n");
      return 2;
    }
    run_benchmark(window, n, s, options.resources, QSize(wh.value(0).toInt(), wh.value(1).toInt()));
  }
  return QApplication::exec();
}
