#include "bondline/core/parameter_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "bondline/core/closest_name.hpp"

namespace bondline {
namespace {

std::string formatNumber(double value) {
  std::ostringstream stream;
  stream.precision(12);
  stream << value;
  return stream.str();
}

std::string nodeKindName(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "an undefined value";
  }
}

std::optional<double> parseNumber(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  const std::string& text = node.Scalar();
  if (text.empty()) return std::nullopt;
  if (text == ".inf" || text == "-.inf" || text == ".nan" || text == ".NaN") {
    return std::numeric_limits<double>::quiet_NaN();  // reported as non-finite
  }
  std::size_t consumed = 0;
  try {
    const double value = std::stod(text, &consumed);
    if (consumed != text.size()) return std::nullopt;
    return value;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}


}  // namespace

void SchemaRecorder::record(SchemaEntry entry) {
  if (seen_.insert(entry.path).second) entries_.push_back(std::move(entry));
}

std::string describeRange(const NumberRule& rule) {
  std::vector<std::string> parts;
  if (rule.greater_than) parts.push_back("> " + formatNumber(*rule.greater_than));
  if (rule.at_least) parts.push_back(">= " + formatNumber(*rule.at_least));
  if (rule.less_than) parts.push_back("< " + formatNumber(*rule.less_than));
  if (rule.at_most) parts.push_back("<= " + formatNumber(*rule.at_most));
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) text += (i ? " and " : "") + parts[i];
  return text;
}

ParameterReader::ParameterReader(YAML::Node node, std::string path, std::string schema_path,
                                 ConfigErrors& errors, SchemaRecorder* schema)
    : node_(std::move(node)),
      path_(std::move(path)),
      schema_path_(std::move(schema_path)),
      errors_(&errors),
      schema_(schema) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    errors_->add(path_, "expected a mapping, got " + nodeKindName(node_));
    node_ = YAML::Node();
  }
}

ParameterReader::ParameterReader(ParameterReader&& other) noexcept
    : node_(std::move(other.node_)),
      path_(std::move(other.path_)),
      schema_path_(std::move(other.schema_path_)),
      errors_(other.errors_),
      schema_(other.schema_),
      consumed_(std::move(other.consumed_)),
      active_(other.active_) {
  other.active_ = false;
}

ParameterReader::~ParameterReader() {
  if (!active_ || !node_ || !node_.IsMap()) return;
  std::vector<std::string> known(consumed_.begin(), consumed_.end());
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>("");
    if (consumed_.count(key)) continue;
    std::string reason = "unknown key";
    const std::string best = closestName(key, known);
    if (!best.empty()) reason += " (did you mean '" + best + "'?)";
    errors_->add(childPath(key), reason);
  }
}

std::string ParameterReader::childPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string ParameterReader::childSchemaPath(std::string_view key) const {
  return schema_path_.empty() ? std::string(key) : schema_path_ + "." + std::string(key);
}

void ParameterReader::fail(std::string_view key, std::string reason) {
  errors_->add(key.empty() ? path_ : childPath(key), std::move(reason));
}

void ParameterReader::moved(std::string_view key, std::string_view new_path) {
  consumed_.insert(std::string(key));
  if (has(key)) errors_->add(childPath(key), "moved to " + std::string(new_path));
}

bool ParameterReader::has(std::string_view key) const {
  return node_ && node_.IsMap() && node_[std::string(key)] && !node_[std::string(key)].IsNull();
}

std::optional<YAML::Node> ParameterReader::take(std::string_view key, bool required, std::string_view type) {
  consumed_.insert(std::string(key));
  if (!has(key)) {
    if (required) errors_->add(childPath(key), "missing required " + std::string(type));
    return std::nullopt;
  }
  return node_[std::string(key)];
}

void ParameterReader::declare(std::string_view key, std::string type, const NumberRule* rule,
                              std::string default_text, std::string range_text, std::string_view description) {
  if (!schema_) return;
  schema_->record(SchemaEntry{childSchemaPath(key), std::move(type), rule ? std::string(rule->unit) : "",
                              std::move(default_text), std::move(range_text), std::string(description)});
}

bool ParameterReader::checkRange(std::string_view key, double value, const NumberRule& rule) {
  const std::string got = ", got " + formatNumber(value);
  if (!std::isfinite(value)) {
    fail(key, "must be a finite number, got " + formatNumber(value));
    return false;
  }
  if (rule.greater_than && !(value > *rule.greater_than)) {
    fail(key, "must be > " + formatNumber(*rule.greater_than) + got);
    return false;
  }
  if (rule.at_least && !(value >= *rule.at_least)) {
    fail(key, "must be >= " + formatNumber(*rule.at_least) + got);
    return false;
  }
  if (rule.less_than && !(value < *rule.less_than)) {
    fail(key, "must be < " + formatNumber(*rule.less_than) + got);
    return false;
  }
  if (rule.at_most && !(value <= *rule.at_most)) {
    fail(key, "must be <= " + formatNumber(*rule.at_most) + got);
    return false;
  }
  return true;
}

double ParameterReader::number(std::string_view key, const NumberRule& rule) {
  declare(key, "number", &rule, rule.default_value ? formatNumber(*rule.default_value) : "required",
          describeRange(rule), rule.description);
  const double fallback = rule.default_value.value_or(0.0);
  const auto node = take(key, !rule.default_value.has_value(), "number");
  if (!node) return fallback;
  const auto value = parseNumber(*node);
  if (!value) {
    fail(key, "expected a number, got " + nodeKindName(*node));
    return fallback;
  }
  return checkRange(key, *value, rule) ? *value : fallback;
}

int ParameterReader::integer(std::string_view key, const NumberRule& rule) {
  declare(key, "integer", &rule, rule.default_value ? formatNumber(*rule.default_value) : "required",
          describeRange(rule), rule.description);
  const int fallback = static_cast<int>(rule.default_value.value_or(0.0));
  const auto node = take(key, !rule.default_value.has_value(), "integer");
  if (!node) return fallback;
  const auto value = parseNumber(*node);
  if (!value || !std::isfinite(*value) || std::floor(*value) != *value || std::fabs(*value) > 2e9) {
    fail(key, "expected a whole number, got " + nodeKindName(*node));
    return fallback;
  }
  return checkRange(key, *value, rule) ? static_cast<int>(*value) : fallback;
}

bool ParameterReader::boolean(std::string_view key, std::optional<bool> default_value,
                              std::string_view description) {
  declare(key, "boolean", nullptr, default_value ? (*default_value ? "true" : "false") : "required", "",
          description);
  const auto node = take(key, !default_value.has_value(), "true/false value");
  if (!node) return default_value.value_or(false);
  if (node->IsScalar()) {
    const std::string& text = node->Scalar();
    if (text == "true" || text == "True" || text == "yes") return true;
    if (text == "false" || text == "False" || text == "no") return false;
  }
  fail(key, "expected true or false, got " + nodeKindName(*node));
  return default_value.value_or(false);
}

std::string ParameterReader::text(std::string_view key, std::optional<std::string> default_value,
                                  const std::vector<std::string>& allowed, std::string_view description) {
  std::string allowed_text;
  for (std::size_t i = 0; i < allowed.size(); ++i) allowed_text += (i ? " | " : "") + allowed[i];
  declare(key, "text", nullptr, default_value ? *default_value : "required", allowed_text, description);
  const auto node = take(key, !default_value.has_value(), "text value");
  if (!node) return default_value.value_or("");
  if (!node->IsScalar()) {
    fail(key, "expected text, got " + nodeKindName(*node));
    return default_value.value_or("");
  }
  const std::string value = node->Scalar();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    fail(key, "must be one of " + allowed_text + ", got '" + value + "'");
    return default_value.value_or(allowed.front());
  }
  return value;
}

Vector3 ParameterReader::vector3(std::string_view key, const NumberRule& rule,
                                 std::optional<Vector3> default_value) {
  std::optional<std::vector<double>> fallback;
  if (default_value) fallback = std::vector<double>{default_value->x(), default_value->y(), default_value->z()};
  const std::vector<double> values = numberList(key, rule, 3, fallback);
  if (values.size() != 3) {
    // Fewer than three: numberList has already said why (or the key is missing).
    if (values.size() > 3) fail(key, "expected exactly 3 numbers, got " + std::to_string(values.size()));
    return default_value.value_or(Vector3::Zero());
  }
  return Vector3(values[0], values[1], values[2]);
}

std::vector<double> ParameterReader::numberList(std::string_view key, const NumberRule& rule,
                                                std::size_t minimum_count,
                                                std::optional<std::vector<double>> default_value) {
  std::string default_text = "required";
  if (default_value) {
    default_text = "[";
    for (std::size_t i = 0; i < default_value->size(); ++i)
      default_text += (i ? ", " : "") + formatNumber((*default_value)[i]);
    default_text += "]";
  }
  declare(key, "list of numbers", &rule, default_text, describeRange(rule), rule.description);
  const auto node = take(key, !default_value.has_value(), "list of numbers");
  if (!node) return default_value.value_or(std::vector<double>{});
  if (!node->IsSequence()) {
    fail(key, "expected a list of numbers, got " + nodeKindName(*node));
    return default_value.value_or(std::vector<double>{});
  }
  std::vector<double> values;
  bool ok = true;
  for (std::size_t i = 0; i < node->size(); ++i) {
    const std::string element_key = std::string(key) + "[" + std::to_string(i) + "]";
    const auto value = parseNumber((*node)[i]);
    if (!value) {
      fail(element_key, "expected a number, got " + nodeKindName((*node)[i]));
      ok = false;
      continue;
    }
    if (!checkRange(element_key, *value, rule)) ok = false;
    values.push_back(*value);
  }
  if (values.size() < minimum_count && ok) {
    fail(key, "expected at least " + std::to_string(minimum_count) + " numbers, got " +
                  std::to_string(values.size()));
    ok = false;
  }
  if (!ok) return default_value.value_or(std::vector<double>{});
  return values;
}

ParameterReader ParameterReader::section(std::string_view key, bool required, std::string_view description) {
  declare(key, "section", nullptr, required ? "required" : "optional", "", description);
  const auto node = take(key, required, "section");
  return ParameterReader(node ? *node : YAML::Node(), childPath(key), childSchemaPath(key), *errors_, schema_);
}

std::vector<std::pair<std::string, ParameterReader>> ParameterReader::entries(std::string_view key, bool required,
                                                                              std::string_view id_placeholder,
                                                                              std::string_view description) {
  declare(key, "mapping of " + std::string(id_placeholder), nullptr, required ? "required" : "optional", "",
          description);
  std::vector<std::pair<std::string, ParameterReader>> result;
  const auto node = take(key, required, "section");
  if (!node) return result;
  if (!node->IsMap()) {
    fail(key, "expected a mapping of " + std::string(id_placeholder) + " to settings, got " + nodeKindName(*node));
    return result;
  }
  for (const auto& item : *node) {
    const std::string id = item.first.as<std::string>("");
    result.emplace_back(id, ParameterReader(item.second, childPath(key) + "." + id,
                                            childSchemaPath(key) + ".<" + std::string(id_placeholder) + ">",
                                            *errors_, schema_));
  }
  return result;
}

std::vector<ParameterReader> ParameterReader::list(std::string_view key, bool required, std::string_view description) {
  declare(key, "list", nullptr, required ? "required" : "optional", "", description);
  std::vector<ParameterReader> result;
  const auto node = take(key, required, "list");
  if (!node) return result;
  if (!node->IsSequence()) {
    fail(key, "expected a list, got " + nodeKindName(*node));
    return result;
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    result.emplace_back((*node)[i], childPath(key) + "[" + std::to_string(i) + "]", childSchemaPath(key) + "[]",
                        *errors_, schema_);
  }
  return result;
}

FieldValue ParameterReader::fieldValue(std::string_view key, std::string type, std::string_view description) {
  declare(key, std::move(type), nullptr, "optional", "", description);
  const auto node = take(key, false, "section");
  return node ? fieldValueFromYaml(*node) : FieldValue();
}

void ParameterReader::declareEntry(SchemaEntry entry) {
  if (!schema_) return;
  entry.path = childSchemaPath(entry.path);
  schema_->record(std::move(entry));
}

FieldValue fieldValueFromYaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: {
      const std::string& text = node.Scalar();
      if (node.Tag() == "!") return FieldValue::text(text);  // quoted: text whatever it reads like
      if (text == "~" || text == "null" || text == "Null" || text == "NULL") return FieldValue();
      if (text == "true" || text == "True" || text == "yes") return FieldValue::boolean(true);
      if (text == "false" || text == "False" || text == "no") return FieldValue::boolean(false);
      if (text == ".inf" || text == "+.inf") return FieldValue::number(std::numeric_limits<double>::infinity());
      if (text == "-.inf") return FieldValue::number(-std::numeric_limits<double>::infinity());
      if (const auto value = parseNumber(node)) return FieldValue::number(*value);
      return FieldValue::text(text);
    }
    case YAML::NodeType::Sequence: {
      std::vector<FieldValue> items;
      for (const YAML::Node& item : node) items.push_back(fieldValueFromYaml(item));
      return FieldValue::list(std::move(items));
    }
    case YAML::NodeType::Map: {
      std::vector<std::string> keys;
      std::vector<FieldValue> values;
      for (const auto& item : node) {
        keys.push_back(item.first.as<std::string>(""));
        values.push_back(fieldValueFromYaml(item.second));
      }
      return FieldValue::mapping(std::move(keys), std::move(values));
    }
    default: return FieldValue();
  }
}

std::optional<YAML::Node> parseYaml(std::string_view text, std::string_view source_name, ConfigErrors& errors) {
  try {
    YAML::Node node = YAML::Load(std::string(text));
    if (!node.IsMap()) {
      errors.add(std::string(source_name), "expected a YAML mapping at the top level");
      return std::nullopt;
    }
    return node;
  } catch (const YAML::Exception& error) {
    errors.add(std::string(source_name), "YAML syntax error at line " + std::to_string(error.mark.line + 1) +
                                             ", column " + std::to_string(error.mark.column + 1) + ": " + error.msg);
    return std::nullopt;
  }
}

}  // namespace bondline
