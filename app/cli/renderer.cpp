#include "renderer.h"

#include <stdexcept>

#ifdef SYNERGY_WITH_RENDER
#include <X11/Xlib.h>

#include <cstdlib>
#include <memory>

#include "resources.h"
#include "synthesis/synthesis.h"
#elif defined(SYNERGY_RENDER_HELPER)
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "util/resources.h"
#include "resources.h"
#endif

namespace synergy::cli {

#ifdef SYNERGY_WITH_RENDER

void parse_size(const std::string& text, int& w, int& h) {
  const size_t x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t used = 0;
    w = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("width");
    const std::string hs = text.substr(x + 1);
    h = std::stoi(hs, &used);
    if (used != hs.size()) throw std::invalid_argument("height");
  } catch (const std::exception&) {
    throw UsageError("--size: expected WxH (e.g. 1280x720), got '" + text + "'");
  }
}

FigureMode parse_figure(const std::string& text) {
  if (const auto mode = parse_figure_mode(text)) return *mode;
  throw UsageError("--figure: expected mannequin or skeleton, got '" + text + "'");
}

ModelData load_model_data(const std::string& path) {
  auto model = std::make_shared<const Model>(load_crowd_model(path));
  const int reference = neutral_style(*model);
  auto maps = std::make_shared<const std::vector<PhaseMaps>>(train_maps(*model, style_mix(*model, reference)));
  return {model, maps};
}

void require_display() {
  const std::string hint = "; on a machine without one run it as xvfb-run -a -s '-screen 0 1280x800x24' synergy ...";
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) throw std::runtime_error("no X display (DISPLAY is not set)" + hint);
  Display* d = XOpenDisplay(nullptr);
  if (!d) throw std::runtime_error("cannot open the X display " + std::string(display) + hint);
  XCloseDisplay(d);
}

#elif defined(SYNERGY_RENDER_HELPER)

// `synergy` itself links neither VTK nor OpenCV (every other command starts in milliseconds
// instead of loading some 280 shared libraries); render and bench video run in the helper
// program built with them.
void run_in_renderer(const std::vector<std::string>& command, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {SYNERGY_RENDER_HELPER};
  argv.insert(argv.end(), command.begin(), command.end());
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string here = executable_dir();
  // Beside this program in the build tree; where CMake installs it (relative to the bindir).
  const std::string candidates[] = {here + "/" SYNERGY_RENDER_HELPER,
                                    here + "/" SYNERGY_RENDER_HELPER_FROM_BINDIR "/" SYNERGY_RENDER_HELPER};
  const std::string* helper = nullptr;
  for (const std::string& c : candidates)
    if (::access(c.c_str(), X_OK) == 0) {
      helper = &c;
      break;
    }
  if (!helper)
    throw std::runtime_error("the renderer " SYNERGY_RENDER_HELPER " is not installed (looked in " + candidates[0] +
                             " and " + candidates[1] + ")");
  // The helper uses the resources this program found (its own place is elsewhere; a
  // SYNERGY_RESOURCES_DIR without the bundled model was already passed over here).
  ::setenv("SYNERGY_RESOURCES_DIR", resource_dir().c_str(), 1);
  std::vector<char*> c_argv;
  for (std::string& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  std::fflush(stdout);
  ::execv(helper->c_str(), c_argv.data());
  throw std::runtime_error("cannot run " + *helper + ": " + std::strerror(errno));
}

#else

void run_in_renderer(const std::vector<std::string>&, const std::vector<std::string>&) {
  throw std::runtime_error("this build has no renderer (configure with -DSYNERGY_BUILD_GUI=ON)");
}

#endif

}  // namespace synergy::cli
