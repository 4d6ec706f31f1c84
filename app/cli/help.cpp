#include "help.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>

namespace synergy::cli {

namespace {

constexpr int kWidth = 100;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Greedy word wrap of one paragraph: the first line starts at column `first`, the others at
// `indent`; the result has no trailing newline.
std::string wrap_paragraph(const std::string& paragraph, int first, int indent) {
  std::string out, word;
  int column = first;
  bool line_empty = true;
  std::istringstream words(paragraph);
  while (words >> word) {
    const int w = static_cast<int>(word.size());
    if (!line_empty && column + 1 + w > kWidth) {
      out += "\n" + std::string(static_cast<size_t>(indent), ' ');
      column = indent;
      line_empty = true;
    }
    if (!line_empty) {
      out += ' ';
      ++column;
    }
    out += word;
    column += w;
    line_empty = false;
  }
  return out;
}

std::string integer_text(double v) { return std::to_string(static_cast<long long>(v)); }

std::string label(const Option& o) {
  return (o.alias.empty() ? "" : o.alias + ", ") + o.name + (o.value.empty() ? "" : " " + o.value);
}

// The help line's text: the help, then the range and the default in parentheses.
std::string described(const Option& o) {
  std::vector<std::string> parts;
  if (!o.required_message.empty()) parts.push_back("required");
  if (o.kind == Option::Kind::integer) parts.push_back(integer_text(o.min) + ".." + integer_text(o.max));
  if (o.kind == Option::Kind::number) parts.push_back(shortest(o.min) + ".." + shortest(o.max));
  if (!o.default_note.empty())
    parts.push_back("default: " + o.default_note);
  else if (o.fallback)
    parts.push_back("default " + (o.kind == Option::Kind::integer ? integer_text(*o.fallback) : shortest(*o.fallback)));
  else if (!o.text_fallback.empty())
    parts.push_back("default " + o.text_fallback);
  std::string s = o.help;
  if (!parts.empty()) {
    s += " (";
    for (size_t k = 0; k < parts.size(); ++k) s += (k ? ", " : "") + parts[k];
    s += ")";
  }
  return s;
}

std::string usage_item(const Option& o) { return (o.alias.empty() ? o.name : o.alias) + (o.value.empty() ? "" : " " + o.value); }

const char* completion_name(Complete c) {
  switch (c) {
    case Complete::nothing: return "nothing";
    case Complete::file: return "file";
    case Complete::json: return "json";
    case Complete::directory: return "directory";
    case Complete::capture: return "capture";
    case Complete::bvh: return "bvh";
    case Complete::words: return "words";
  }
  return "nothing";
}

std::string option_names(const Options& options) {
  std::string s;
  for (const Option& o : options) {
    if (!o.alias.empty()) s += o.alias + " ";
    s += o.name + " ";
  }
  return s + "--help";
}

std::string operand_cases(const std::vector<Complete>& operands) {
  if (operands.empty()) return "";
  if (operands.size() == 1) return std::string("echo ") + completion_name(operands[0]);
  std::string s = "case \"$3\" in ";
  for (size_t k = 0; k + 1 < operands.size(); ++k)
    s += std::to_string(k) + ") echo " + completion_name(operands[k]) + " ;; ";
  return s + "*) echo " + completion_name(operands.back()) + " ;; esac";
}

}  // namespace

std::string wrap(const std::string& text, int indent) {
  std::string out;
  const std::string pad(static_cast<size_t>(indent), ' ');
  for (const std::string& line : lines_of(text)) {
    if (line.empty())
      out += "\n";
    else if (line.rfind("  ", 0) == 0)
      out += pad + line + "\n";
    else
      out += pad + wrap_paragraph(line, indent, indent) + "\n";
  }
  return out;
}

std::string options_help(const Options& options, int indent) {
  size_t widest = 0;
  for (const Option& o : options) widest = std::max(widest, label(o).size());
  const int column = indent + static_cast<int>(std::min<size_t>(widest, 22)) + 2;
  std::string out;
  for (const Option& o : options) {
    std::string line = std::string(static_cast<size_t>(indent), ' ') + label(o);
    if (static_cast<int>(line.size()) + 2 > column)
      line += "\n" + std::string(static_cast<size_t>(column), ' ');
    else
      line += std::string(static_cast<size_t>(column) - line.size(), ' ');
    out += line + wrap_paragraph(described(o), column, column) + "\n";
  }
  return out;
}

std::string usage_line(const std::string& lead, const std::string& path, const Command& c) {
  std::vector<std::string> items;
  if (!c.subcommands.empty()) {
    std::string kind = c.subcommand_kind.empty() ? "command" : c.subcommand_kind;
    std::transform(kind.begin(), kind.end(), kind.begin(), [](unsigned char ch) { return std::toupper(ch); });
    items.push_back(kind);
  }
  size_t optional = 0;
  for (const Option& o : c.options) optional += o.required_message.empty();
  if (optional > 10) items.push_back("[OPTIONS]");
  for (const Option& o : c.options)
    if (o.required_message.empty() && optional <= 10) items.push_back("[" + usage_item(o) + "]");
  for (const Option& o : c.options)
    if (!o.required_message.empty()) items.push_back(usage_item(o));
  if (!c.operands.empty()) items.push_back(c.operands);
  std::string out = lead + path;
  const size_t indent = lead.size() + path.size() + 1;
  size_t column = out.size();
  for (const std::string& item : items) {
    if (column + 1 + item.size() > kWidth && column > indent) {
      out += "\n" + std::string(indent, ' ') + item;
      column = indent + item.size();
    } else {
      out += " " + item;
      column += 1 + item.size();
    }
  }
  return out + "\n";
}

std::string help_text(const Command& c, const std::string& path) {
  std::string out;
  if (c.subcommands.empty()) {
    out = usage_line("Usage: ", path, c) + "\n" + wrap(c.about, 0);
    if (!c.options.empty()) out += "\nOptions:\n" + options_help(c.options, 2);
    return out;
  }
  for (size_t k = 0; k < c.subcommands.size(); ++k)
    out += usage_line(k == 0 ? "Usage: " : "       ", path + " " + c.subcommands[k]->name, *c.subcommands[k]);
  out += "\n" + wrap(c.about, 0);
  for (const Command* s : c.subcommands) {
    out += "\n" + path + " " + s->name + ":\n" + wrap(s->about, 2);
    if (!s->options.empty()) out += options_help(s->options, 4);
  }
  return out;
}

std::string commands_help(const std::vector<const Command*>& commands) {
  std::string out;
  for (const Command* c : commands) {
    std::string summary = c->summary;
    if (!c->subcommands.empty()) {
      summary += " (";
      for (size_t k = 0; k < c->subcommands.size(); ++k) summary += (k ? ", " : "") + c->subcommands[k]->name;
      summary += ")";
    }
    std::string name = "  " + c->name;
    name += std::string(name.size() < 14 ? 14 - name.size() : 1, ' ');
    out += name + wrap_paragraph(summary, 14, 14) + "\n";
  }
  return out;
}

std::string bash_completion_data(const std::vector<const Command*>& commands) {
  std::string names, subcommands, options, operands;
  std::map<std::string, std::string> values;  // option -> how its value completes
  auto note_values = [&](const Command& c) {
    for (const Option& o : c.options) {
      std::string how = o.takes_value() ? completion_name(o.complete) : "";
      if (o.complete == Complete::words) how += ":" + o.words;
      for (const std::string& n : {o.name, o.alias}) {
        if (n.empty()) continue;
        auto [it, added] = values.emplace(n, how);
        if (!added && it->second != how)
          throw std::logic_error("option " + n + " completes as '" + it->second + "' in one table and '" + how +
                                 "' in another (" + c.name + ")");
      }
    }
  };
  auto add = [&](const Command& c, const std::string& key) {
    note_values(c);
    options += "    \"" + key + "\") echo \"" + option_names(c.options) + "\" ;;\n";
    const std::string cases = operand_cases(c.operand_completion);
    if (!cases.empty()) operands += "    \"" + key + "\") " + cases + " ;;\n";
  };
  for (const Command* c : commands) {
    names += (names.empty() ? "" : " ") + c->name;
    add(*c, c->name);
    if (c->subcommands.empty()) continue;
    std::string subs;
    for (const Command* s : c->subcommands) {
      subs += (subs.empty() ? "" : " ") + s->name;
      add(*s, c->name + " " + s->name);
    }
    subcommands += "    " + c->name + ") echo \"" + subs + "\" ;;\n";
  }
  std::string value_cases;
  for (const auto& [name, how] : values)
    if (!how.empty()) value_cases += "    " + name + ") echo \"" + how + "\" ;;\n";
  return "# The commands, their options and what their values and operands are, from the option tables\n"
         "# of the synergy program (synergy --bash-completion).\n"
         "_synergy_commands() { echo \"" + names + "\"; }\n"
         "# _synergy_subcommands COMMAND: the subcommands (bench's benchmarks), or nothing.\n"
         "_synergy_subcommands() {\n  case \"$1\" in\n" + subcommands + "  esac\n}\n"
         "# _synergy_options COMMAND [SUBCOMMAND]: the options it takes.\n"
         "_synergy_options() {\n  case \"$1${2:+ $2}\" in\n" + options + "  esac\n}\n"
         "# _synergy_value OPTION: how its value completes (nothing, file, json, directory, capture, bvh,\n"
         "# words:LIST); nothing printed for a flag.\n"
         "_synergy_value() {\n  case \"$1\" in\n" + value_cases + "  esac\n}\n"
         "# _synergy_operand COMMAND SUBCOMMAND N: how its operand N (from 0) completes.\n"
         "_synergy_operand() {\n  case \"$1${2:+ $2}\" in\n" + operands + "  esac\n}\n";
}

}  // namespace synergy::cli
