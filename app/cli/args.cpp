#include "args.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace synergy::cli {

std::string shortest(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  const std::string s = b;
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);  // "-09" -> "-9", "+06" -> "6"
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return s.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
}

Option Option::with_alias(std::string a) const {
  Option o = *this;
  o.alias = std::move(a);
  return o;
}
Option Option::default_is(std::string note) const {
  Option o = *this;
  o.default_note = std::move(note);
  return o;
}
Option Option::required(std::string message) const {
  Option o = *this;
  o.required_message = std::move(message);
  return o;
}
Option Option::completes(Complete c, std::string offered) const {
  Option o = *this;
  o.complete = c;
  o.words = std::move(offered);
  return o;
}

Option flag(std::string name, std::string help) {
  Option o;
  o.name = std::move(name);
  o.help = std::move(help);
  return o;
}
Option integer(std::string name, std::string value, double min, double max, std::string help) {
  Option o = flag(std::move(name), std::move(help));
  o.kind = Option::Kind::integer;
  o.value = std::move(value);
  o.min = min;
  o.max = max;
  return o;
}
Option integer(std::string name, std::string value, double min, double max, double fallback, std::string help) {
  Option o = integer(std::move(name), std::move(value), min, max, std::move(help));
  o.fallback = fallback;
  return o;
}
Option number(std::string name, std::string value, double min, double max, std::string help) {
  Option o = integer(std::move(name), std::move(value), min, max, std::move(help));
  o.kind = Option::Kind::number;
  return o;
}
Option number(std::string name, std::string value, double min, double max, double fallback, std::string help) {
  Option o = number(std::move(name), std::move(value), min, max, std::move(help));
  o.fallback = fallback;
  return o;
}
Option text(std::string name, std::string value, std::string help) {
  Option o = flag(std::move(name), std::move(help));
  o.kind = Option::Kind::text;
  o.value = std::move(value);
  return o;
}
Option text(std::string name, std::string value, std::string fallback, std::string help) {
  Option o = text(std::move(name), std::move(value), std::move(help));
  o.text_fallback = std::move(fallback);
  return o;
}

Options operator+(Options a, const Options& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

namespace {

std::string integer_text(double v) { return std::to_string(static_cast<long long>(v)); }

// The value of an integer or number option, checked against its range.
double checked(const Option& o, const std::string& s) {
  if (o.kind == Option::Kind::integer) {
    int v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size())
      throw UsageError(o.name + ": expected an integer, got '" + s + "'");
    if (v < o.min || v > o.max)
      throw UsageError(o.name + ": " + s + " is outside " + integer_text(o.min) + ".." + integer_text(o.max));
    return v;
  }
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw UsageError(o.name + ": expected a number, got '" + s + "'");
  if (v < o.min || v > o.max)
    throw UsageError(o.name + ": " + s + " is outside " + shortest(o.min) + ".." + shortest(o.max));
  return v;
}

}  // namespace

Args::Args(const std::vector<std::string>& argv, const Options& options) : options_(options), argv_(argv) {
  auto find = [&](const std::string& s) -> const Option* {
    for (const Option& o : options_)
      if (s == o.name || (!o.alias.empty() && s == o.alias)) return &o;
    return nullptr;
  };
  bool only_positional = false;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (only_positional || a.size() < 2 || a[0] != '-') {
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
    const Option* o = find(name);
    if (!o) throw UsageError("unknown option " + name);
    if (!o->takes_value()) {
      if (inline_value) throw UsageError(name + " takes no value");
      flags_set_.push_back(o->name);
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= argv.size()) throw UsageError(name + " needs a value");
      val = argv[++i];
    }
    if (o->kind == Option::Kind::integer || o->kind == Option::Kind::number) checked(*o, val);
    values_[o->name] = val;
  }
  for (const Option& o : options_)
    if (!o.required_message.empty() && value(o.name).empty())
      throw UsageError(o.required_message + " (" + (o.alias.empty() ? o.name : o.alias) + " " + o.value + ")");
}

const Option& Args::option(const std::string& name, Option::Kind kind) const {
  for (const Option& o : options_)
    if (o.name == name) {
      if (o.kind != kind) throw std::logic_error("option " + name + " is read as another kind than its table's");
      return o;
    }
  throw std::logic_error("option " + name + " is read but not in the command's option table");
}

std::optional<std::string> Args::given(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

bool Args::flag(const std::string& name) const {
  option(name, Option::Kind::flag);
  return std::find(flags_set_.begin(), flags_set_.end(), name) != flags_set_.end();
}

bool Args::has(const std::string& name) const {
  if (!accepts(name)) throw std::logic_error("option " + name + " is read but not in the command's option table");
  return values_.count(name) > 0;
}

bool Args::accepts(const std::string& name) const {
  return std::any_of(options_.begin(), options_.end(), [&](const Option& o) { return o.name == name; });
}

std::string Args::value(const std::string& name) const { return given(name).value_or(option(name, Option::Kind::text).text_fallback); }

std::string Args::value(const std::string& name, const std::string& fallback) const {
  const Option& o = option(name, Option::Kind::text);
  return given(name).value_or(o.text_fallback.empty() ? fallback : o.text_fallback);
}

int Args::integer(const std::string& name) const {
  const Option& o = option(name, Option::Kind::integer);
  if (!given(name) && !o.fallback) throw std::logic_error("option " + name + " has no default");
  return integer(name, 0);
}

int Args::integer(const std::string& name, int fallback) const {
  const Option& o = option(name, Option::Kind::integer);
  if (const auto s = given(name)) return static_cast<int>(checked(o, *s));
  return o.fallback ? static_cast<int>(*o.fallback) : fallback;
}

double Args::number(const std::string& name) const {
  const Option& o = option(name, Option::Kind::number);
  if (!given(name) && !o.fallback) throw std::logic_error("option " + name + " has no default");
  return number(name, 0);
}

double Args::number(const std::string& name, double fallback) const {
  const Option& o = option(name, Option::Kind::number);
  if (const auto s = given(name)) return checked(o, *s);
  return o.fallback ? *o.fallback : fallback;
}

}  // namespace synergy::cli
