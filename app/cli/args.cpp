#include "args.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace synergy::cli {

namespace {
// 0.01 -> "0.01", 1e6 -> "1000000" (not std::to_string's "1000000.000000").
std::string shortest(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& flags,
           const std::vector<std::string>& options) {
  auto known = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  bool only_positional = false;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (only_positional || a.size() < 2 || a[0] != '-' ) {
      positional_.push_back(a);
      continue;
    }
    if (a == "--") {
      only_positional = true;
      continue;
    }
    std::string name = a, val;
    const size_t eq = a.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      name = a.substr(0, eq);
      val = a.substr(eq + 1);
    }
    if (known(flags, name)) {
      if (inline_value) throw UsageError(name + " takes no value");
      flags_set_.push_back(name);
    } else if (known(options, name)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError(name + " needs a value");
        val = argv[++i];
      }
      values_[name] = val;
    } else {
      throw UsageError("unknown option " + name);
    }
  }
}

bool Args::flag(const std::string& name) const {
  return std::find(flags_set_.begin(), flags_set_.end(), name) != flags_set_.end();
}

bool Args::has(const std::string& option) const { return values_.count(option) > 0; }

std::string Args::value(const std::string& option, const std::string& fallback) const {
  auto it = values_.find(option);
  return it == values_.end() ? fallback : it->second;
}

int Args::integer(const std::string& option, int fallback, int min, int max) const {
  if (!has(option)) return fallback;
  const std::string s = value(option);
  int v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size())
    throw UsageError(option + ": expected an integer, got '" + s + "'");
  if (v < min || v > max)
    throw UsageError(option + ": " + s + " is outside " + std::to_string(min) + ".." +
                     std::to_string(max));
  return v;
}

double Args::number(const std::string& option, double fallback, double min, double max) const {
  if (!has(option)) return fallback;
  const std::string s = value(option);
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(option + ": expected a number, got '" + s + "'");
  if (v < min || v > max) throw UsageError(option + ": " + s + " is outside " + shortest(min) + ".." + shortest(max));
  return v;
}

}  // namespace synergy::cli
