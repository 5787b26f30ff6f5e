#pragma once
// Reading a JSON object field by field with every problem collected under its
// dotted field name. Used for mission specs (errors go back to a user) and for
// snapshots (errors say which part of a journal entry is broken).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bondline/behaviors/mission_policy.hpp"

namespace bondline::behaviors::detail {

nlohmann::json vectorToJson(const Vector3& vector);
nlohmann::json optionalToJson(const std::optional<double>& value);
nlohmann::json optionalToJson(const std::optional<Vector3>& value);

class JsonFields {
 public:
  // A non-object records one error and reads nothing.
  JsonFields(const nlohmann::json& object, std::string prefix, std::vector<FieldIssue>& errors);

  void number(const char* key, double& out, bool required = true);
  void optionalNumber(const char* key, std::optional<double>& out);  // absent or null = none
  void integer(const char* key, int& out, bool required = true);
  void unsignedInteger(const char* key, std::uint64_t& out, bool required = true);
  void boolean(const char* key, bool& out, bool required = true);
  void text(const char* key, std::string& out, bool required = true);
  void vector3(const char* key, Vector3& out, bool required = true);
  void optionalVector3(const char* key, std::optional<Vector3>& out);
  // The member if it is present and of the kind asked for, else nullptr (and an
  // error when it was required or of the wrong kind).
  const nlohmann::json* object(const char* key, bool required = true);
  const nlohmann::json* array(const char* key, bool required = true);
  // Every key that no reader above asked for is an unknown field.
  void rejectUnknown();

  std::string field(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void error(const std::string& key, std::string reason) { errors_.push_back({field(key), std::move(reason)}); }

 private:
  const nlohmann::json* member(const char* key, bool required);

  const nlohmann::json* object_ = nullptr;
  std::string prefix_;
  std::vector<FieldIssue>& errors_;
  std::set<std::string> seen_;
};

}  // namespace bondline::behaviors::detail
