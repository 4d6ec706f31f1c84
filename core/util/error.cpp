#include "util/error.h"

#include <charconv>
#include <cmath>

namespace synergy {

namespace {
std::string compose(const std::string& file, int line, const std::string& field, const std::string& reason) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!field.empty()) s += ": " + field;
  s += ": " + reason;
  return s;
}
}  // namespace

FileError::FileError(std::string file, int line, std::string reason)
    : std::runtime_error(compose(file, line, "", reason)),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}

FieldError::FieldError(std::string file, std::string field, std::string reason)
    : FieldError(std::move(file), 0, std::move(field), std::move(reason)) {}

FieldError::FieldError(std::string file, int line, std::string field, std::string reason)
    : std::runtime_error(compose(file, line, field, reason)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // std::to_chars: the shortest text that reads back as v, in the "C" locale whatever the
  // program's locale (Qt sets the user's). From 1e-4 to 1e7 in fixed notation ("7000", "0.0001",
  // where the shortest would be "7e+03", "1e-04"), elsewhere the shorter of fixed and scientific
  // ("12345678", "1e+07").
  char b[400];
  const double a = std::abs(v);
  const auto r = a == 0 || (a >= 1e-4 && a < 1e7) ? std::to_chars(b, b + sizeof b, v, std::chars_format::fixed)
                                                  : std::to_chars(b, b + sizeof b, v);
  std::string s(b, r.ptr);
  // "1e+09" -> "1e9", "1e-05" -> "1e-5".
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  size_t k = e + 1;
  const bool negative = s[k] == '-';
  if (s[k] == '+' || s[k] == '-') ++k;
  while (k + 1 < s.size() && s[k] == '0') ++k;
  return s.substr(0, e + 1) + (negative ? "-" : "") + s.substr(k);
}

}  // namespace synergy
