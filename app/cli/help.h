// The help texts and the bash completion data, made from the commands' option tables.
#pragma once

#include <string>
#include <vector>

#include "command.h"

namespace synergy::cli {

// Text wrapped at 100 columns, every line indented by `indent`: one paragraph a line of `text`;
// a line starting with two spaces is kept as it is (indented), an empty line stays empty.
std::string wrap(const std::string& text, int indent);

// The option lines of a table: "  --sources J         Number of sources (1..16, default 3)".
std::string options_help(const Options& options, int indent);

// "synergy learn [OPTIONS] -o MODEL.synergy.json FILE..." (every optional option when there
// are at most ten, else [OPTIONS]), wrapped under its first word after `path`; `lead` is written
// before it ("Usage: ") and its width indents the continuation lines.
std::string usage_line(const std::string& lead, const std::string& path, const Command& c);

// `synergy PATH --help`: the usage, what it does and the options. `path` is "synergy learn" or
// "synergy bench io". A command of commands lists every subcommand's usage, then each one's
// description and options.
std::string help_text(const Command& c, const std::string& path);

// The "Commands:" lines of synergy --help.
std::string commands_help(const std::vector<const Command*>& commands);

// Bash functions giving the commands, their options and how their values and operands complete
// (sourced before packaging/bash-completion/synergy, which completes with them). Throws
// std::logic_error if two tables complete one option name differently.
std::string bash_completion_data(const std::vector<const Command*>& commands);

}  // namespace synergy::cli
