#include "bondline/core/field_reader.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "bondline/core/closest_name.hpp"

namespace bondline {

FieldValue FieldValue::boolean(bool value) {
  FieldValue result;
  result.kind_ = Kind::boolean;
  result.boolean_ = value;
  return result;
}

FieldValue FieldValue::number(double value) {
  FieldValue result;
  result.kind_ = Kind::number;
  result.number_ = value;
  return result;
}

FieldValue FieldValue::text(std::string value) {
  FieldValue result;
  result.kind_ = Kind::text;
  result.text_ = std::move(value);
  return result;
}

FieldValue FieldValue::list(std::vector<FieldValue> items) {
  FieldValue result;
  result.kind_ = Kind::list;
  result.items_ = std::move(items);
  return result;
}

FieldValue FieldValue::mapping(std::vector<std::string> keys, std::vector<FieldValue> values) {
  FieldValue result;
  result.kind_ = Kind::mapping;
  result.keys_ = std::move(keys);
  result.items_ = std::move(values);
  return result;
}

const FieldValue* FieldValue::find(std::string_view key) const {
  if (kind_ != Kind::mapping) return nullptr;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return &items_[i];
  }
  return nullptr;
}

FieldValue fieldValueFromJson(const nlohmann::json& json) {
  switch (json.type()) {
    case nlohmann::json::value_t::boolean: return FieldValue::boolean(json.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return FieldValue::number(json.get<double>());
    case nlohmann::json::value_t::string: return FieldValue::text(json.get<std::string>());
    case nlohmann::json::value_t::array: {
      std::vector<FieldValue> items;
      items.reserve(json.size());
      for (const nlohmann::json& item : json) items.push_back(fieldValueFromJson(item));
      return FieldValue::list(std::move(items));
    }
    case nlohmann::json::value_t::object: {
      std::vector<std::string> keys;
      std::vector<FieldValue> values;
      for (const auto& [key, value] : json.items()) {
        keys.push_back(key);
        values.push_back(fieldValueFromJson(value));
      }
      return FieldValue::mapping(std::move(keys), std::move(values));
    }
    default: return FieldValue();
  }
}

const char* describeKind(const FieldValue& value) {
  switch (value.kind()) {
    case FieldValue::Kind::boolean: return "a boolean";
    case FieldValue::Kind::number: return "a number";
    case FieldValue::Kind::text: return "a string";
    case FieldValue::Kind::list: return "an array";
    case FieldValue::Kind::mapping: return "an object";
    case FieldValue::Kind::null: break;
  }
  return "null";
}

FieldReader::FieldReader(const FieldValue& value, std::string prefix, std::vector<FieldIssue>& issues)
    : value_(&value), prefix_(std::move(prefix)), issues_(&issues) {}

std::string FieldReader::field(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
}

void FieldReader::fail(std::string_view key, std::string reason) { issues_->push_back({field(key), std::move(reason)}); }

bool FieldReader::failed(std::string_view key) const {
  const std::string name = field(key);
  return std::any_of(issues_->begin(), issues_->end(), [&](const FieldIssue& issue) { return issue.field == name; });
}

const FieldValue* FieldReader::member(std::string_view key, bool required) {
  known_.insert(std::string(key));
  const FieldValue* found = value_->find(key);
  if (found == nullptr || found->isNull()) {
    if (required) fail(key, "is required");
    return nullptr;
  }
  return found;
}

std::optional<double> FieldReader::number(std::string_view key, bool required) {
  const FieldValue* value = member(key, required);
  if (value == nullptr) return std::nullopt;
  if (value->kind() != FieldValue::Kind::number) {
    fail(key, std::string("must be a number, got ") + describeKind(*value));
    return std::nullopt;
  }
  return value->numberValue();
}

std::optional<std::string> FieldReader::text(std::string_view key, bool required) {
  const FieldValue* value = member(key, required);
  if (value == nullptr) return std::nullopt;
  if (value->kind() != FieldValue::Kind::text) {
    fail(key, std::string("must be a string, got ") + describeKind(*value));
    return std::nullopt;
  }
  return value->textValue();
}

std::optional<Vector3> FieldReader::vector3(std::string_view key, bool required, std::string_view shape) {
  const FieldValue* value = member(key, required);
  if (value == nullptr) return std::nullopt;
  const auto is_number = [](const FieldValue& item) { return item.kind() == FieldValue::Kind::number; };
  if (value->kind() != FieldValue::Kind::list || value->items().size() != 3 ||
      !std::all_of(value->items().begin(), value->items().end(), is_number)) {
    fail(key, "must be an array of 3 numbers [x, y, z]" + std::string(shape));
    return std::nullopt;
  }
  const std::vector<FieldValue>& items = value->items();
  return Vector3(items[0].numberValue(), items[1].numberValue(), items[2].numberValue());
}

std::optional<FieldReader> FieldReader::mapping(std::string_view key, bool required) {
  const FieldValue* value = member(key, required);
  if (value == nullptr) return std::nullopt;
  if (value->kind() != FieldValue::Kind::mapping) {
    fail(key, std::string("must be an object, got ") + describeKind(*value));
    return std::nullopt;
  }
  return FieldReader(*value, field(key), *issues_);
}

void FieldReader::rejectUnknown() {
  for (const std::string& key : value_->keys()) {
    if (known_.contains(key)) continue;
    std::string reason = "unknown field";
    const std::string nearest = closestName(key, known_);
    if (!nearest.empty()) reason += " (did you mean '" + nearest + "'?)";
    fail(key, reason);
  }
}

}  // namespace bondline
