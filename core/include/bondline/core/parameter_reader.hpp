#pragma once
// Reads one YAML mapping against declared parameters. Every value is declared
// where it is read, with its unit, default and allowed range; the same
// declarations feed `bondline config schema`, so documentation cannot drift.
// Include this only from loader .cpp files: it brings in yaml-cpp.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/core/config_error.hpp"
#include "bondline/core/field_reader.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/core/schema_entry.hpp"

namespace bondline {

struct NumberRule {
  std::string_view unit;
  std::optional<double> default_value;  // absent: the key is required
  std::optional<double> greater_than;
  std::optional<double> at_least;
  std::optional<double> at_most;
  std::optional<double> less_than;
  std::string_view description;
};


// Collects declarations as loaders run; keyed by path so repeated sections
// (one per vehicle) are listed once under a wildcard such as vehicles.<id>.
class SchemaRecorder {
 public:
  void record(SchemaEntry entry);
  const std::vector<SchemaEntry>& entries() const { return entries_; }

 private:
  std::vector<SchemaEntry> entries_;
  std::set<std::string> seen_;
};

class ParameterReader {
 public:
  // `schema_path` is the path shown in the schema (may contain <id> wildcards);
  // `path` is the concrete path used in error messages.
  ParameterReader(YAML::Node node, std::string path, std::string schema_path, ConfigErrors& errors,
                  SchemaRecorder* schema);
  ParameterReader(ParameterReader&& other) noexcept;
  ParameterReader& operator=(ParameterReader&&) = delete;
  ParameterReader(const ParameterReader&) = delete;
  ParameterReader& operator=(const ParameterReader&) = delete;
  // Reports every key that no reader asked for as "unknown key".
  ~ParameterReader();

  double number(std::string_view key, const NumberRule& rule);
  int integer(std::string_view key, const NumberRule& rule);
  bool boolean(std::string_view key, std::optional<bool> default_value, std::string_view description);
  std::string text(std::string_view key, std::optional<std::string> default_value,
                   const std::vector<std::string>& allowed, std::string_view description);
  // A three-element list; the rule applies to each component.
  Vector3 vector3(std::string_view key, const NumberRule& rule, std::optional<Vector3> default_value);
  // A list of numbers of any length >= minimum_count, each checked against the rule.
  std::vector<double> numberList(std::string_view key, const NumberRule& rule, std::size_t minimum_count,
                                 std::optional<std::vector<double>> default_value);

  bool has(std::string_view key) const;
  // A nested mapping; an absent optional section reads as an empty mapping so
  // that its defaults apply.
  ParameterReader section(std::string_view key, bool required, std::string_view description);
  // A mapping whose keys are user-chosen ids (vehicles by id, for instance).
  std::vector<std::pair<std::string, ParameterReader>> entries(std::string_view key, bool required,
                                                               std::string_view id_placeholder,
                                                               std::string_view description);
  // A list of mappings.
  std::vector<ParameterReader> list(std::string_view key, bool required, std::string_view description);
  // The value under `key` as a format-free tree (null when absent), for a
  // section read by a declaration of its own through FieldReader (the
  // missions), which also checks its keys. Declared with `type`.
  FieldValue fieldValue(std::string_view key, std::string type, std::string_view description);
  // Adds a declaration of a key below this reader's path (entry.path relative
  // to it) that a FieldReader declaration reads, for the schema.
  void declareEntry(SchemaEntry entry);

  const std::string& path() const { return path_; }
  void fail(std::string_view key, std::string reason);
  // A key that used to be read here: when given, "moved to <new_path>" (not
  // "unknown key"), so an older file gets the fix in its error.
  void moved(std::string_view key, std::string_view new_path);
  ConfigErrors& errors() { return *errors_; }

 private:
  std::string childPath(std::string_view key) const;
  std::string childSchemaPath(std::string_view key) const;
  std::optional<YAML::Node> take(std::string_view key, bool required, std::string_view type);
  void declare(std::string_view key, std::string type, const NumberRule* rule, std::string default_text,
               std::string range_text, std::string_view description);
  bool checkRange(std::string_view key, double value, const NumberRule& rule);

  YAML::Node node_;
  std::string path_;
  std::string schema_path_;
  ConfigErrors* errors_;
  SchemaRecorder* schema_;
  std::set<std::string, std::less<>> consumed_;
  bool active_ = true;
};

// Parses YAML text into a reader for its top-level mapping. Syntax errors are
// reported with the line and column.
std::optional<YAML::Node> parseYaml(std::string_view text, std::string_view source_name, ConfigErrors& errors);

std::string describeRange(const NumberRule& rule);

// A YAML node as a FieldValue: plain scalars that read as numbers are numbers
// (.inf and .nan too), true/false/yes/no booleans, ~ and null nothing; quoted
// scalars are always text.
FieldValue fieldValueFromYaml(const YAML::Node& node);

}  // namespace bondline
