// A synergy subcommand as data: its name, what it does, its option table and the function that
// runs it. main.cpp dispatches on these, and the help, the usage lines and the bash completion
// are made from them (help.h).
#pragma once

#include <string>
#include <vector>

#include "args.h"

namespace synergy::cli {

struct Command {
  // Every member has an initializer, so a table names only the members it sets (and GCC's
  // -Wmissing-field-initializers stays quiet about the others).
  std::string name{};    // "learn"; a benchmark's own name ("io")
  std::string summary{};  // one line, for the list of commands
  std::string operands{};  // the usage line after the options: "FILE...", "[FILE.bvh...]"
  // What it does, for --help: paragraphs separated by "\n", wrapped by the help; a line starting
  // with two spaces is kept as it is; "\n\n" leaves a blank line.
  std::string about{};
  Options options{};
  // Returns the exit status; UsageError becomes "synergy COMMAND: MESSAGE (see ... --help)".
  int (*run)(const Args&) = nullptr;
  std::vector<Complete> operand_completion{};  // how bash completes each operand; the last repeats
  // A command of commands (`synergy bench BENCHMARK ...`): the subcommands and what they are.
  std::vector<const Command*> subcommands{};
  std::string subcommand_kind{};  // "benchmark"
};

}  // namespace synergy::cli
