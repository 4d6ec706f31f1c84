#include "util/json_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace synergy {

using json = nlohmann::json;

struct JsonDocument::Parsed {
  json doc;
};

namespace {

// JsonNode is never defined: a node pointer is the address of a json value of the document.
const json* of(const JsonNode* n) { return reinterpret_cast<const json*>(n); }
const JsonNode* node(const json* j) { return reinterpret_cast<const JsonNode*>(j); }

// A string as JSON writes it, cut (at a character boundary) after 40 bytes.
std::string quoted(std::string s) {
  constexpr size_t kMax = 40;
  const bool cut = s.size() > kMax;
  if (cut) {
    size_t k = kMax;
    while (k > 0 && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80) --k;  // UTF-8 continuation
    s.resize(k);
  }
  std::string d = json(s).dump(-1, ' ', false, json::error_handler_t::replace);
  if (cut) d.insert(d.size() - 1, "...");
  return d;
}

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::number_integer: return std::to_string(j.get<long long>());
    case json::value_t::number_unsigned: return std::to_string(j.get<unsigned long long>());
    case json::value_t::number_float: {
      // 2.0 where an integer is expected must not read "found 2".
      const double v = j.get<double>();
      std::string s = number_text(v);
      if (v == std::trunc(v) && s.find('e') == std::string::npos) s += ".0";
      return s;
    }
    case json::value_t::string: return quoted(j.get<std::string>());
    case json::value_t::array: {
      const bool short_list = j.size() <= 4 && std::all_of(j.begin(), j.end(), [](const json& e) {
        return e.is_primitive();
      });
      if (!short_list) return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
      std::string s = "[";
      for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + describe(j[i]);
      return s + "]";
    }
    case json::value_t::object: return j.empty() ? "{}" : "an object";
    default: return "a value JSON text cannot hold";  // binary, discarded
  }
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1,
// column 2: " (the line is in ours).
std::string parser_words(const std::string& what) {
  std::string s = what;
  if (!s.empty() && s[0] == '[') {
    const size_t k = s.find("] ");
    if (k != std::string::npos) s.erase(0, k + 2);
  }
  if (s.rfind("parse error", 0) == 0) {
    const size_t k = s.find(": ");
    if (k != std::string::npos) s.erase(0, k + 2);
  }
  return s;
}

int line_at(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

std::string integers_text(long long lo, long long hi) {
  return lo == hi ? std::to_string(lo) : "an integer in " + std::to_string(lo) + " .. " + std::to_string(hi);
}

std::string numbers_text(double lo, double hi) {
  return "a number in " + number_text(lo) + " .. " + number_text(hi);
}

std::string options_text(std::initializer_list<const char*> options) {
  std::string s;
  size_t i = 0;
  for (const char* o : options) {
    if (i > 0) s += i + 1 == options.size() ? " or " : ", ";
    s += quoted(o);
    ++i;
  }
  return s;
}

}  // namespace

JsonDocument::JsonDocument(const std::string& text, std::string file, FieldThrower raise)
    : parsed_(std::make_unique<Parsed>()), file_(std::move(file)), raise_(raise) {
  try {
    parsed_->doc = json::parse(text);
  } catch (const json::parse_error& e) {
    raise_(file_, e.byte > 0 ? line_at(text, e.byte - 1) : 0, "", "not valid JSON: " + parser_words(e.what()));
    throw FieldError(file_, "", "not valid JSON");  // raise_ did not throw
  } catch (const json::exception& e) {
    // A number too large for a double (out_of_range 406, "number overflow parsing '1e99999'"):
    // no position, but the number can be found.
    const std::string words = parser_words(e.what());
    int line = 0;
    const size_t q = words.find('\'');
    if (q != std::string::npos && words.size() > q + 2 && words.back() == '\'') {
      const size_t at = text.find(words.substr(q + 1, words.size() - q - 2));
      if (at != std::string::npos) line = line_at(text, at);
    }
    raise_(file_, line, "", "not valid JSON: " + words);
    throw FieldError(file_, "", "not valid JSON");
  }
  if (!parsed_->doc.is_object()) root().reject("a JSON object");
}

JsonDocument::~JsonDocument() = default;

JsonField JsonDocument::root() const { return JsonField(node(&parsed_->doc), "", this); }

void JsonDocument::fail(const std::string& field, const std::string& reason) const {
  raise_(file_, 0, field, reason);
  throw FieldError(file_, field, reason);  // raise_ did not throw
}

bool JsonField::is_null() const { return node_ && of(node_)->is_null(); }
bool JsonField::is_string() const { return node_ && of(node_)->is_string(); }
bool JsonField::is_number() const { return node_ && of(node_)->is_number(); }
bool JsonField::is_array() const { return node_ && of(node_)->is_array(); }

JsonField JsonField::operator[](const char* key) const {
  const json* j = of(node_);
  if (!j || !j->is_object()) reject("an object");
  const auto it = j->find(key);
  return JsonField(it == j->end() ? nullptr : node(&*it), path_.empty() ? key : path_ + "." + key, doc_);
}

JsonField JsonField::at(size_t i) const {
  const json* j = of(node_);
  if (!j || !j->is_array()) reject("an array");
  if (i >= j->size()) fail("at least " + std::to_string(i + 1) + " elements", std::to_string(j->size()));
  return JsonField(node(&(*j)[i]), path_ + "[" + std::to_string(i) + "]", doc_);
}

size_t JsonField::size() const {
  if (!is_array()) reject("an array");
  return of(node_)->size();
}

size_t JsonField::size(size_t expected, const char* what) const {
  // "1 value", "1 rotation (one per rotating joint)": the plural's first word without its s.
  std::string noun = what;
  if (expected == 1) {
    const size_t end = std::min(noun.find(' '), noun.size());
    if (end > 0 && noun[end - 1] == 's') noun.erase(end - 1, 1);
  }
  const std::string want = std::to_string(expected) + " " + noun;
  if (!is_array()) reject(want);
  const size_t n = of(node_)->size();
  if (n != expected) fail(want, std::to_string(n));
  return n;
}

double JsonField::number() const {
  if (!is_number()) reject("a number");
  return of(node_)->get<double>();
}

double JsonField::number(double lo, double hi) const {
  if (!is_number()) reject(numbers_text(lo, hi));
  const double v = of(node_)->get<double>();
  if (!std::isfinite(v) || v < lo || v > hi) fail(numbers_text(lo, hi), number_text(v));
  return v;
}

double JsonField::number_or(double fallback, double lo, double hi) const {
  return present() ? number(lo, hi) : fallback;
}

std::vector<double> JsonField::numbers(size_t n, double lo, double hi) const {
  size(n, "values");
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = at(i).number(lo, hi);
  return v;
}

long long JsonField::integer(long long lo, long long hi) const { return integer(lo, hi, ""); }

long long JsonField::integer(long long lo, long long hi, const std::string& what) const {
  const std::string want = what.empty() ? integers_text(lo, hi) : what + " (" + integers_text(lo, hi) + ")";
  const json* j = of(node_);
  if (!j || !j->is_number_integer()) reject(want);
  // An unsigned number past the range of long long (found() prints it as it is).
  if (j->is_number_unsigned() && j->get<unsigned long long>() > std::numeric_limits<long long>::max()) reject(want);
  const long long v = j->get<long long>();
  if (v < lo || v > hi) fail(want, std::to_string(v));
  return v;
}

long long JsonField::integer_or(long long fallback, long long lo, long long hi) const {
  return present() ? integer(lo, hi) : fallback;
}

std::string JsonField::string() const {
  if (!is_string()) reject("a string");
  return of(node_)->get<std::string>();
}

std::string JsonField::nonempty_string() const {
  if (!is_string() || of(node_)->get_ref<const std::string&>().empty()) reject("a non-empty string");
  return of(node_)->get<std::string>();
}

std::string JsonField::nonempty_string_or(const std::string& fallback) const {
  return present() ? nonempty_string() : fallback;
}

std::string JsonField::choice(std::initializer_list<const char*> options) const {
  if (is_string()) {
    const std::string& s = of(node_)->get_ref<const std::string&>();
    for (const char* o : options)
      if (s == o) return s;
  }
  reject(options_text(options));
}

std::string JsonField::choice_or(const char* fallback, std::initializer_list<const char*> options) const {
  return present() ? choice(options) : fallback;
}

bool JsonField::boolean() const {
  if (!node_ || !of(node_)->is_boolean()) reject("true or false");
  return of(node_)->get<bool>();
}

bool JsonField::boolean_or(bool fallback) const { return present() ? boolean() : fallback; }

std::string JsonField::found() const { return node_ ? describe(*of(node_)) : "nothing"; }

void JsonField::reject(const std::string& expected) const { fail(expected, found()); }

void JsonField::fail(const std::string& expected, const std::string& found) const {
  doc_->fail(path_, "expected " + expected + ", found " + found);
}

long long read_format_version(const JsonField& root, const char* format, long long newest) {
  root["format"].choice({format});
  const JsonField v = root["version"];
  const long long version = v.integer(1, 1000000);
  if (version > newest)
    v.fail("at most " + std::to_string(newest) + " (the newest version this program reads)",
           std::to_string(version) + "; update Synergy Studio");
  return version;
}

}  // namespace synergy
