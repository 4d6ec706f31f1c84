// synergy: the headless front end. One file per subcommand (commands.h); this file only
// dispatches and turns errors into one line on stderr with a non-zero exit status.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "help.h"
#include "synergy_version.h"

namespace {

using synergy::cli::Command;

const std::vector<const Command*>& commands() {
  static const std::vector<const Command*> list = {
      &synergy::cli::info_command(),     &synergy::cli::learn_command(),    &synergy::cli::compare_command(),
      &synergy::cli::export_csv_command(), &synergy::cli::evaluate_command(), &synergy::cli::simulate_command(),
      &synergy::cli::synthesize_command(),      &synergy::cli::render_command(),   &synergy::cli::bench_command()};
  return list;
}

std::string help() {
  return "Usage: synergy COMMAND [OPTIONS] [ARGS]\n"
         "\n"
         "Synergy Studio's command line: learn synergies from motion capture and animate with them.\n"
         "\n"
         "Commands:\n" +
         synergy::cli::commands_help(commands()) +
         "\n"
         "Options:\n"
         "  -h, --help     Show this help (synergy COMMAND --help for a command's own)\n"
         "  --version      Print the version\n"
         "\n"
         "Environment:\n"
         "  SYNERGY_RESOURCES_DIR  Directory with the bundled models/ and scenarios/ (default: the\n"
         "                         installed share/synergy-studio beside the program's bin/)\n";
}

bool asks_help(const std::string& a) { return a == "-h" || a == "--help"; }

const Command* find(const std::vector<const Command*>& list, const std::string& name) {
  for (const Command* c : list)
    if (c->name == name) return c;
  return nullptr;
}

std::string names(const std::vector<const Command*>& list) {
  std::string s;
  for (const Command* c : list) s += (s.empty() ? "(" : ", ") + c->name;
  return s + ")";
}

// Runs `synergy PATH ARGS`: a command of commands picks its subcommand from the first argument;
// --help anywhere shows the help of what was named.
int run(const Command& command, std::vector<std::string> args) {
  const Command* c = &command;
  std::string path = c->name;
  try {
    if (!c->subcommands.empty()) {
      const Command* s = args.empty() ? nullptr : find(c->subcommands, args[0]);
      if (!s) {
        for (const auto& a : args)
          if (asks_help(a)) {
            std::fputs(synergy::cli::help_text(*c, "synergy " + path).c_str(), stdout);
            return 0;
          }
        if (args.empty() || args[0].empty() || args[0][0] == '-')
          throw synergy::cli::UsageError("which " + c->subcommand_kind + "? " + names(c->subcommands));
        throw synergy::cli::UsageError("unknown " + c->subcommand_kind + " '" + args[0] + "' " + names(c->subcommands));
      }
      c = s;
      path += " " + s->name;
      args.erase(args.begin());
    }
    for (const auto& a : args)
      if (asks_help(a)) {
        std::fputs(synergy::cli::help_text(*c, "synergy " + path).c_str(), stdout);
        return 0;
      }
    return c->run(synergy::cli::Args(args, c->options));
  } catch (const synergy::cli::UsageError& e) {
    std::fprintf(stderr, "synergy %s: %s (see synergy %s --help)\n", path.c_str(), e.what(), path.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synergy %s: %s\n", path.c_str(), e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fputs(help().c_str(), stderr);
    return 2;
  }
  const std::string cmd = args[0];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(help().c_str(), stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("synergy %s\n", SYNERGY_VERSION);
    return 0;
  }
  if (cmd == "--bash-completion") {  // for the build (packaging/make-completion.cmake), not in the help
    std::fputs(synergy::cli::bash_completion_data(commands()).c_str(), stdout);
    return 0;
  }
  if (const Command* c = find(commands(), cmd)) return run(*c, {args.begin() + 1, args.end()});
  std::fprintf(stderr, "synergy: unknown command '%s' (see synergy --help)\n", cmd.c_str());
  return 2;
}
