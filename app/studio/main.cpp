// synergy-studio: the desktop application. Everything is in widgets/StudioWindow; this file
// reads the command line and, for scripts, takes a screenshot or measures the frame rate.
//   synergy-studio [--model M] [--scenario S] [--screenshot FILE.png --quit-after SECONDS]
//                  [--benchmark [--avatars N] [--seconds S]] [--figure mannequin|skeleton] [FILE...]
// FILE...: what a file manager passes (the desktop entry's %F): a model (*.synergy.json), a
// scenario (another *.json) and capture files (*.bvh, *.amc) for the Data tab, as if dropped.
#include <QApplication>
#include <QComboBox>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <memory>
#include <string>

#include "control_panel.h"
#include "data_panel.h"
#include "render/crowd_scene.h"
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
    auto* mannequins = new long long(0);  // summed over the frames, for the mean
    auto* clock = new QElapsedTimer;
    QObject::connect(window.view(), &synergy::VtkView::framePainted, &window, [&window, frames, mannequins] {
      ++*frames;
      *mannequins += window.scene()->mannequinsDrawn();
    });
    clock->start();
    QTimer::singleShot(static_cast<int>(seconds * 1000), &window, [&window, frames, mannequins, clock] {
      const double s = static_cast<double>(clock->elapsed()) / 1000.0;
      const synergy::Simulation* sim = window.driver()->simulation();
      // "mannequins": the mean number drawn as bodies per frame (the rest as lines, by the level of detail).
      std::printf("{\"avatars\": %d, \"figure\": \"%s\", \"mannequins\": %.1f, \"width\": %d, \"height\": %d, "
                  "\"frames\": %d, \"seconds\": %.2f, \"fps\": %.1f, \"last_frame_ms\": %.2f}\n",
                  sim ? sim->size() : 0, synergy::figure_mode_name(window.driver()->figureMode()),
                  *frames > 0 ? static_cast<double>(*mannequins) / *frames : 0.0, window.view()->width(),
                  window.view()->height(), *frames, s, *frames / s, window.view()->lastFrameMs());
      std::fflush(stdout);
      QApplication::exit(0);
    });
  });
}

// The files given as operands, by kind. Throws nothing: a bad operand is returned as `error`.
struct OpenFiles {
  QString model, scenario, error;
  QStringList captures;
};

OpenFiles sort_operands(const QStringList& operands) {
  OpenFiles f;
  for (const QString& path : operands) {
    const QString name = path.toLower();
    QString* slot = nullptr;
    if (name.endsWith(QLatin1String(".synergy.json"))) slot = &f.model;
    else if (name.endsWith(QLatin1String(".json"))) slot = &f.scenario;
    if (slot) {
      if (!slot->isEmpty()) {
        f.error = QStringLiteral("%1: a second %2 (%3 is open); give one at most")
                      .arg(path, slot == &f.model ? QStringLiteral("model") : QStringLiteral("scenario"), *slot);
        return f;
      }
      *slot = path;
    } else if (name.endsWith(QLatin1String(".bvh")) || name.endsWith(QLatin1String(".amc"))) {
      f.captures << path;
    } else {
      f.error = QStringLiteral("%1: expected a model (*.synergy.json), a scenario (*.json) or capture files "
                               "(*.bvh, *.amc)").arg(path);
      return f;
    }
  }
  return f;
}

// Whether the command line asks for the help or the version (before a "--"): answered by a
// console application, so without a display.
bool asks_for_help_or_version(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--") break;
    if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(synergy::VtkView::defaultFormat());
  // --help and --version print and exit in cli.process() below; a QApplication would first need
  // a display.
  const std::unique_ptr<QCoreApplication> app = asks_for_help_or_version(argc, argv)
                                                    ? std::make_unique<QCoreApplication>(argc, argv)
                                                    : std::make_unique<QApplication>(argc, argv);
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
  const QCommandLineOption figure(QStringLiteral("figure"),
                                  QStringLiteral("Draw the figures as <mode>: mannequin (default) or skeleton."),
                                  QStringLiteral("mode"), QStringLiteral("mannequin"));
  for (const auto& o : {model, scenario, shot, quit_after, size, bench, avatars, seconds, figure}) cli.addOption(o);
  cli.addPositionalArgument(QStringLiteral("files"),
                            QStringLiteral("Open a model (*.synergy.json), a scenario (*.json) and capture files "
                                           "(*.bvh, *.amc: added to the Data tab)."),
                            QStringLiteral("[FILE...]"));
  cli.process(*app);
  const auto figure_mode = synergy::parse_figure_mode(cli.value(figure).toStdString());
  if (!figure_mode) {
    std::fprintf(stderr, "synergy-studio: --figure: expected mannequin or skeleton, got \"%s\"\n",
                 qPrintable(cli.value(figure)));
    return 2;
  }
  const OpenFiles files = sort_operands(cli.positionalArguments());
  if (!files.error.isEmpty()) {
    std::fprintf(stderr, "synergy-studio: %s\n", qPrintable(files.error));
    return 2;
  }
  if ((!files.model.isEmpty() && cli.isSet(model)) || (!files.scenario.isEmpty() && cli.isSet(scenario))) {
    std::fprintf(stderr, "synergy-studio: a model or scenario both as --model/--scenario and as FILE; give one\n");
    return 2;
  }

  synergy::StudioOptions options;
  options.model = files.model.isEmpty() ? cli.value(model) : files.model;
  options.scenario = files.scenario.isEmpty() ? cli.value(scenario) : files.scenario;
  options.resources = QString::fromStdString(
      synergy::find_resource_dir(synergy::executable_dir(), SYNERGY_BUILD_TREE_RESOURCES));
  // Scripted runs (screenshots, benchmarks) neither read nor change the user's settings.
  options.restore_settings = !cli.isSet(shot) && !cli.isSet(bench);
  synergy::StudioWindow window(options);
  const QStringList wh = cli.value(size).split(QLatin1Char('x'));
  if (!options.restore_settings && wh.size() == 2) window.resize(wh[0].toInt(), wh[1].toInt());
  if (cli.isSet(figure)) {
    QComboBox* box = window.controls()->figureMode();
    box->setCurrentIndex(box->findData(QString::fromStdString(synergy::figure_mode_name(*figure_mode))));
  }
  window.show();
  if (!files.captures.isEmpty()) window.data()->addFiles(files.captures);  // as dropped on the Data tab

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
        // What the window showed, for scripts: the scenario running and the Data tab's files.
        if (ok)
          std::printf("synergy-studio: wrote %s: scenario %s, %lld capture file(s) in the Data tab\n", qPrintable(path),
                      window.driver()->scenario().name.c_str(), static_cast<long long>(window.data()->files().size()));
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
