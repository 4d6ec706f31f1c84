// Reading a JSON file field by field, for the model and scenario parsers: one message style for
// every mistake, "file: field: expected E, found F", with the field's path ("avatars[3].scale")
// and what it holds printed as a person writes it:
//   crossing.json: avatars[3].scale: expected a number in 0.2 .. 5, found 7000
//   m.json: samples: expected an integer, found "many"
//   m.json: styles[0].weights[2]: expected 3 values, found null
//   crossing.json: avatars[0].start: expected [x, y], found nothing      (a missing field)
//   m.json:3: not valid JSON: syntax error while parsing object key - ...  (the parser's words)
// The caller says which FieldError type (util/error.h) to throw. The header shows no JSON
// library: util links nlohmann_json privately and its users see only these classes.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "util/error.h"

namespace synergy {

// Throws the caller's FieldError type; throw_field_error<ModelError> is one.
using FieldThrower = void (*)(const std::string& file, int line, const std::string& field,
                              const std::string& reason);
template <class Error>
[[noreturn]] void throw_field_error(const std::string& file, int line, const std::string& field,
                                    const std::string& reason) {
  throw Error(file, line, field, reason);
}

class JsonField;
struct JsonNode;  // a value of the parsed document (opaque)

// A parsed document. Text that is not JSON, or whose top level is not an object, throws at
// construction. `file` names it in every message. Its fields refer to it: keep it alive.
class JsonDocument {
 public:
  JsonDocument(const std::string& text, std::string file, FieldThrower raise);
  ~JsonDocument();
  JsonDocument(const JsonDocument&) = delete;
  JsonDocument& operator=(const JsonDocument&) = delete;

  JsonField root() const;
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const;

 private:
  struct Parsed;
  std::unique_ptr<Parsed> parsed_;
  std::string file_;
  FieldThrower raise_;
};

// One field: present (a value in the document) or absent (a member the document lacks). Every
// read checks type and range and throws "file: path: expected E, found F" otherwise; an absent
// field is "found nothing". The *_or reads give the fallback for an absent field instead.
class JsonField {
 public:
  bool present() const { return node_ != nullptr; }
  bool is_null() const;
  bool is_string() const;
  bool is_number() const;
  bool is_array() const;
  const std::string& path() const { return path_; }

  // The member `key` (absent if there is none); fails unless this is an object.
  JsonField operator[](const char* key) const;
  // Element i (fails unless this is an array of more than i elements).
  JsonField at(size_t i) const;
  // The element count of an array; with `expected`, fails unless it is that ("expected 64 rows,
  // found 63", `what` naming the elements in the plural: "1 row" for one).
  size_t size() const;
  size_t size(size_t expected, const char* what) const;

  double number() const;  // any number (JSON has no infinities)
  double number(double lo, double hi) const;
  double number_or(double fallback, double lo, double hi) const;
  std::vector<double> numbers(size_t n, double lo, double hi) const;  // an array of n
  long long integer(long long lo, long long hi) const;
  // With what the number is: "expected the index of an earlier joint (an integer in 0 .. 2)".
  long long integer(long long lo, long long hi, const std::string& what) const;
  long long integer_or(long long fallback, long long lo, long long hi) const;
  std::string string() const;  // any string, "" too
  std::string nonempty_string() const;
  std::string nonempty_string_or(const std::string& fallback) const;
  // One of `options` ("expected \"symmetric\" or \"leader\", found \"sideways\"").
  std::string choice(std::initializer_list<const char*> options) const;
  std::string choice_or(const char* fallback, std::initializer_list<const char*> options) const;
  bool boolean() const;
  bool boolean_or(bool fallback) const;

  // What the field holds, as the messages print it: 7, 2.0, "text", null, true, [1, 2],
  // "an array of 64 values", "an object", "nothing" (absent). Long strings are shortened.
  std::string found() const;
  // Throw "expected <expected>, found <found()>"...
  [[noreturn]] void reject(const std::string& expected) const;
  // ... or with the caller's account of what was found ("found 3 joints").
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const;

 private:
  friend class JsonDocument;
  JsonField(const JsonNode* node, std::string path, const JsonDocument* doc)
      : node_(node), path_(std::move(path)), doc_(doc) {}
  const JsonNode* node_;
  std::string path_;
  const JsonDocument* doc_;
};

// The "format" and "version" every Synergy Studio JSON file starts with: `format` exactly, a
// version from 1 to `newest` (a newer one: "expected at most 1 (the newest version this program
// reads), found 2; update Synergy Studio"). Returns the version.
long long read_format_version(const JsonField& root, const char* format, long long newest);

}  // namespace synergy
