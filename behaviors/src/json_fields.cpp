#include "json_fields.hpp"

#include <cmath>
#include <limits>

namespace bondline::behaviors::detail {

nlohmann::json vectorToJson(const Vector3& vector) {
  return nlohmann::json::array({vector.x(), vector.y(), vector.z()});
}

nlohmann::json optionalToJson(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

nlohmann::json optionalToJson(const std::optional<Vector3>& value) {
  return value ? vectorToJson(*value) : nlohmann::json();
}

JsonFields::JsonFields(const nlohmann::json& object, std::string prefix, std::vector<FieldIssue>& errors)
    : prefix_(std::move(prefix)), errors_(errors) {
  if (object.is_object()) {
    object_ = &object;
  } else {
    errors_.push_back({prefix_.empty() ? "(root)" : prefix_, "must be a JSON object"});
  }
}

const nlohmann::json* JsonFields::member(const char* key, bool required) {
  if (object_ == nullptr) return nullptr;
  seen_.insert(key);
  const auto found = object_->find(key);
  if (found == object_->end() || found->is_null()) {
    if (required) error(key, "is required");
    return nullptr;
  }
  return &*found;
}

void JsonFields::number(const char* key, double& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_number() || !std::isfinite(value->get<double>())) {
    error(key, "must be a finite number");
    return;
  }
  out = value->get<double>();
}

void JsonFields::optionalNumber(const char* key, std::optional<double>& out) {
  out.reset();
  double value = 0.0;
  const std::size_t before = errors_.size();
  if (member(key, false) == nullptr) return;
  number(key, value, false);
  if (errors_.size() == before) out = value;
}

void JsonFields::integer(const char* key, int& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_number_integer() || value->get<std::int64_t>() < std::numeric_limits<int>::min() ||
      value->get<std::int64_t>() > std::numeric_limits<int>::max()) {
    error(key, "must be an integer");
    return;
  }
  out = value->get<int>();
}

void JsonFields::unsignedInteger(const char* key, std::uint64_t& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_number_unsigned()) {
    error(key, "must be a non-negative integer");
    return;
  }
  out = value->get<std::uint64_t>();
}

void JsonFields::boolean(const char* key, bool& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_boolean()) {
    error(key, "must be true or false");
    return;
  }
  out = value->get<bool>();
}

void JsonFields::text(const char* key, std::string& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_string()) {
    error(key, "must be a string");
    return;
  }
  out = value->get<std::string>();
}

void JsonFields::vector3(const char* key, Vector3& out, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return;
  if (!value->is_array() || value->size() != 3) {
    error(key, "must be an array of 3 numbers");
    return;
  }
  Vector3 result;
  for (int axis = 0; axis < 3; ++axis) {
    const nlohmann::json& component = (*value)[static_cast<std::size_t>(axis)];
    if (!component.is_number() || !std::isfinite(component.get<double>())) {
      error(key, "must be an array of 3 finite numbers");
      return;
    }
    result[axis] = component.get<double>();
  }
  out = result;
}

void JsonFields::optionalVector3(const char* key, std::optional<Vector3>& out) {
  out.reset();
  Vector3 value = Vector3::Zero();
  const std::size_t before = errors_.size();
  if (member(key, false) == nullptr) return;
  vector3(key, value, false);
  if (errors_.size() == before) out = value;
}

const nlohmann::json* JsonFields::object(const char* key, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return nullptr;
  if (!value->is_object()) {
    error(key, "must be a JSON object");
    return nullptr;
  }
  return value;
}

const nlohmann::json* JsonFields::array(const char* key, bool required) {
  const nlohmann::json* value = member(key, required);
  if (value == nullptr) return nullptr;
  if (!value->is_array()) {
    error(key, "must be an array");
    return nullptr;
  }
  return value;
}

void JsonFields::rejectUnknown() {
  if (object_ == nullptr) return;
  for (const auto& [key, value] : object_->items()) {
    if (!seen_.contains(key)) error(key, "unknown field");
  }
}

}  // namespace bondline::behaviors::detail
