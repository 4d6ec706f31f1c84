// The synergy subcommands' options: each command (and each benchmark) describes its options once,
// in a table of Option. The same table parses the command line (Args), gives the --help text and
// the usage line (help.h) and the bash completion, so none of them can drift from another.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace synergy::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How bash completes an option's value or an operand.
enum class Complete { nothing, file, json, directory, capture, bvh, words };

// One option. Built with flag(), integer(), number() or text() below; the help line is `help`
// followed by the range and the default, e.g. "Number of sources (1..16, default 3)".
struct Option {
  enum class Kind { flag, integer, number, text };
  std::string name;                // "--samples"
  std::string alias;               // a short form ("-o"), or empty
  Kind kind = Kind::flag;
  std::string value;               // the value's name in the help ("N"); empty for a flag
  std::string help;
  double min = 0, max = 0;         // the accepted range of an integer or a number
  std::optional<double> fallback;  // the default of an integer or a number
  std::string text_fallback;       // the default of a text option ("" = none)
  std::string default_note;        // the default in words, when the program decides it at run time
  std::string required_message;    // non-empty: the option must be given, else this is the error
  Complete complete = Complete::nothing;
  std::string words;               // the values offered for Complete::words

  // Modifiers, for the tables: text("--model", ...).default_is("the bundled one").
  Option with_alias(std::string a) const;
  Option default_is(std::string note) const;
  Option required(std::string message) const;
  Option completes(Complete c, std::string offered = "") const;
  bool takes_value() const { return kind != Kind::flag; }
};

Option flag(std::string name, std::string help);
Option integer(std::string name, std::string value, double min, double max, std::string help);
Option integer(std::string name, std::string value, double min, double max, double fallback, std::string help);
Option number(std::string name, std::string value, double min, double max, std::string help);
Option number(std::string name, std::string value, double min, double max, double fallback, std::string help);
Option text(std::string name, std::string value, std::string help);
Option text(std::string name, std::string value, std::string fallback, std::string help);

using Options = std::vector<Option>;
// a + b, for tables that share options.
Options operator+(Options a, const Options& b);

// A command line parsed by an option table: flags (--json), options with a value (--samples 100 or
// --samples=100) and operands. Bad input throws UsageError naming the option; reading an option
// that the table lacks, or one of another kind, is the program's mistake (std::logic_error).
class Args {
 public:
  Args(const std::vector<std::string>& argv, const Options& options);

  bool flag(const std::string& name) const;
  bool has(const std::string& name) const;  // an option given on the command line
  bool accepts(const std::string& name) const;  // an option of the table
  // The value given, else the table's default ("" if it has none), else `fallback`.
  std::string value(const std::string& name) const;
  std::string value(const std::string& name, const std::string& fallback) const;
  // The value given, checked against the table's range; else the table's default, else
  // `fallback` (for a default decided at run time: the cores, a struct's field).
  int integer(const std::string& name) const;
  int integer(const std::string& name, int fallback) const;
  double number(const std::string& name) const;
  double number(const std::string& name, double fallback) const;

  const std::vector<std::string>& positional() const { return positional_; }
  const std::vector<std::string>& argv() const { return argv_; }

 private:
  const Option& option(const std::string& name, Option::Kind kind) const;
  std::optional<std::string> given(const std::string& name) const;

  Options options_;
  std::vector<std::string> argv_;
  std::map<std::string, std::string> values_;  // by the option's name (not its alias)
  std::vector<std::string> flags_set_;
  std::vector<std::string> positional_;
};

// A number as the help and the error messages write it: 0.01, 1000000, 1e-9.
std::string shortest(double v);

}  // namespace synergy::cli
