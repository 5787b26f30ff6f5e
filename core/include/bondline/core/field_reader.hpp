#pragma once
// One reader for a document's fields, whichever format it came in. A YAML
// mapping (a scenario's `missions:` entry) and a JSON object (a mission
// request, a journaled spec) are both turned into a FieldValue tree first, so
// the same declaration reads both and a bad value gets the same FieldIssue,
// word for word, from either: "force_n: must be a number, got a string".
//
// The reader checks presence and kind only; the declarations that use it (e.g.
// the mission's, mission_spec.hpp) check ranges and rules.
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/field_issue.hpp"
#include "bondline/core/frames.hpp"

namespace bondline {

// A parsed document value without its format: null, a boolean, a number, a
// text, a list or a mapping (keys in document order).
class FieldValue {
 public:
  enum class Kind { null, boolean, number, text, list, mapping };

  FieldValue() = default;
  static FieldValue boolean(bool value);
  static FieldValue number(double value);
  static FieldValue text(std::string value);
  static FieldValue list(std::vector<FieldValue> items);
  static FieldValue mapping(std::vector<std::string> keys, std::vector<FieldValue> values);

  Kind kind() const { return kind_; }
  bool isNull() const { return kind_ == Kind::null; }
  bool booleanValue() const { return boolean_; }
  double numberValue() const { return number_; }
  const std::string& textValue() const { return text_; }
  const std::vector<FieldValue>& items() const { return items_; }
  const std::vector<std::string>& keys() const { return keys_; }
  // The member under `key` of a mapping, nullptr when there is none.
  const FieldValue* find(std::string_view key) const;

 private:
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0.0;
  std::string text_;
  std::vector<FieldValue> items_;  // list items, or mapping values in the order of keys_
  std::vector<std::string> keys_;
};

// A JSON value as a FieldValue (numbers of every JSON kind are numbers).
FieldValue fieldValueFromJson(const nlohmann::json& json);

// "a boolean", "a number", "a string", "an array", "an object", "null": what a
// value is, as the issues say it.
const char* describeKind(const FieldValue& value);

// Reads the members of one mapping. Every problem is appended to `issues`
// under its dotted field name (`prefix` + key); the rules checked after
// reading ask failed() so as not to report a member twice.
class FieldReader {
 public:
  // A value that is not a mapping reads as an empty one; the caller, which
  // knows how its format names a mapping, reports that.
  FieldReader(const FieldValue& value, std::string prefix, std::vector<FieldIssue>& issues);

  std::string field(std::string_view key) const;
  void fail(std::string_view key, std::string reason);
  // Whether an issue names this member ("hints.detect_standoff_m" reaches into a nested mapping).
  bool failed(std::string_view key) const;
  // Marks the key as known; absent or null is nullptr ("is required" when required).
  const FieldValue* member(std::string_view key, bool required);
  std::optional<double> number(std::string_view key, bool required);
  std::optional<std::string> text(std::string_view key, bool required);
  // An array of three numbers; `shape` completes "must be an array of 3 numbers [x, y, z]<shape>".
  std::optional<Vector3> vector3(std::string_view key, bool required, std::string_view shape);
  // A nested mapping, read with a reader of its own under "prefix.key".
  std::optional<FieldReader> mapping(std::string_view key, bool required);
  // Every member no read above asked for: "unknown field (did you mean 'x'?)".
  void rejectUnknown();

  std::vector<FieldIssue>& issues() { return *issues_; }

 private:
  const FieldValue* value_;
  std::string prefix_;
  std::vector<FieldIssue>* issues_;
  std::set<std::string> known_;
};

}  // namespace bondline
