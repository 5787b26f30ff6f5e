#include "bondline/core/mission_spec.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bondline/core/text_rules.hpp"

namespace bondline {
namespace {

using nlohmann::json;

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string schemaNumber(double value) {
  std::ostringstream text;
  text.precision(12);
  text << value;
  return text.str();
}

struct NumberField {
  const char* key;
  const char* unit;
  double low;
  double high;
  std::optional<double> default_value;  // none: required
  const char* description;
};

enum class TextRule { identifier, label, sensor_name };

struct TextField {
  const char* key;
  TextRule rule;
  const char* description;
};

struct HintField {  // an optional number under "hints"
  const char* key;
  const char* unit;
  double low;
  double high;
  const char* description;
};

// The worklife counts from the start of spraying; after the spray the sprayer
// must clear and the manipulator find the paint, approach and touch. No
// vehicle of this system does that in under kMinimumSprayToContactS (the
// preflight then checks the mission's own estimate).
constexpr double kMinimumSprayToContactS = 30.0;
constexpr std::size_t kLabelCharacters = 64;
constexpr double kShortestSprayS = 0.1;
constexpr double kLongestSprayS = 120.0;
constexpr const char* kPointShape = " in metres, world frame";
constexpr const char* kNormalShape = ", a unit vector in the world frame";

// The declaration: every field but the id and the place, in reading order.
// Reading, checking, writing and the schema all walk this one list.
template <class Spec, class Visitor>
void visitMissionFields(Spec& spec, Visitor& visit) {
  visit.number(NumberField{"force_n", "N", 0.1, 50.0, std::nullopt, "pressing force during contact and cure"},
               spec.force_n);
  visit.number(NumberField{"cure_s", "s", 1.0, 3600.0, std::nullopt, "time the force is held"}, spec.cure_s);
  visit.number(NumberField{"worklife_s", "s", kMinimumSprayToContactS, 86400.0, std::nullopt,
                           "resin open time: contact must begin within it (and at least 30 s after spraying ends)"},
               spec.worklife_s);
  visit.text(TextField{"sensor", TextRule::sensor_name, "the sensor mounted: a sensor catalog name (`sensors`)"},
             spec.sensor_type);
  visit.number(NumberField{"spray_duration_s", "s", kShortestSprayS, kLongestSprayS, kDefaultSprayDurationS, "time the nozzle sprays"},
               spec.spray_duration_s);
  visit.vehicle(TextField{"sprayer", TextRule::identifier, "id of the sprayer vehicle"}, spec.sprayer_id);
  visit.vehicle(TextField{"manipulator", TextRule::identifier, "id of the manipulator vehicle"}, spec.manipulator_id);
  visit.hint(HintField{"spray_standoff_m", "m", 0.3, 10.0, "nozzle distance from the surface (default: the policy's)"},
             spec.hints.spray_standoff_m);
  visit.hint(HintField{"detect_standoff_m", "m", 0.5, 10.0, "camera distance while searching (default: the policy's)"},
             spec.hints.detect_standoff_m);
  visit.hint(HintField{"approach_speed_mps", "m/s", 0.0, 2.0, "approach speed (0 or absent: the vehicle's)"},
             spec.hints.approach_speed_mps);
}

std::optional<std::string> rangeProblem(double value, double low, double high, const char* unit) {
  if (std::isfinite(value) && value >= low && value <= high) return std::nullopt;
  return "must be within [" + number(low) + ", " + number(high) + "] " + unit + ", got " + number(value);
}

std::optional<std::string> textProblem(const std::string& value, TextRule rule) {
  if (rule == TextRule::identifier) return isIdentifier(value) ? std::nullopt : std::optional<std::string>(kIdentifierRule);
  return labelProblem(value, kLabelCharacters);
}

// Checks a spec's values against the declaration.
class RuleChecker {
 public:
  explicit RuleChecker(std::vector<FieldIssue>& issues) : issues_(issues) {}
  void number(const NumberField& field, double value) {
    if (auto problem = rangeProblem(value, field.low, field.high, field.unit)) issues_.push_back({field.key, *problem});
  }
  void text(const TextField& field, const std::string& value) {
    if (auto problem = textProblem(value, field.rule)) issues_.push_back({field.key, *problem});
  }
  void vehicle(const TextField& field, const std::string& value) { text(field, value); }
  void hint(const HintField& field, const std::optional<double>& value) {
    if (!value) return;
    if (auto problem = rangeProblem(*value, field.low, field.high, field.unit)) {
      issues_.push_back({std::string("hints.") + field.key, *problem});
    }
  }

 private:
  std::vector<FieldIssue>& issues_;
};

void checkPlace(const MissionSpec& spec, std::vector<FieldIssue>& issues) {
  if (!spec.target.allFinite()) issues.push_back({"target", "must be finite"});
  if (!spec.normal.allFinite()) {
    issues.push_back({"normal", "must be finite"});
  } else if (std::abs(spec.normal.norm() - 1.0) > 1e-3) {
    issues.push_back({"normal", "must be a unit vector, got length " + number(spec.normal.norm())});
  }
}

// `vehicles_read`: both vehicle ids are what was asked for (not a fallback
// after a field failed), so whether they differ means something.
std::vector<FieldIssue> rulesOf(const MissionSpec& spec, bool vehicles_read = true) {
  std::vector<FieldIssue> issues;
  if (!isIdentifier(spec.id)) issues.push_back({"id", kIdentifierRule});
  checkPlace(spec, issues);
  RuleChecker checker(issues);
  visitMissionFields(spec, checker);
  const double shortest_worklife = spec.spray_duration_s + kMinimumSprayToContactS;
  const bool spray_valid = spec.spray_duration_s >= kShortestSprayS && spec.spray_duration_s <= kLongestSprayS;
  if (spray_valid && spec.worklife_s >= kMinimumSprayToContactS && spec.worklife_s < shortest_worklife) {
    issues.push_back({"worklife_s", "must be at least spray_duration_s + " + number(kMinimumSprayToContactS) + " s = " +
                                        number(shortest_worklife) +
                                        " s: it starts with the spray, and reaching contact after it takes longer"});
  }
  if (vehicles_read && !spec.sprayer_id.empty() && spec.sprayer_id == spec.manipulator_id) {
    issues.push_back({"manipulator", "must differ from the sprayer"});
  }
  return issues;
}

// Reads the declared fields' values (presence and kind; the rules come after).
class FieldsFromDocument {
 public:
  FieldsFromDocument(FieldReader& reader, const MissionReadOptions& options) : reader_(reader), options_(options) {}
  void number(const NumberField& field, double& out) {
    if (const auto value = reader_.number(field.key, !field.default_value)) {
      out = *value;
    } else if (field.default_value) {
      out = *field.default_value;
    }
  }
  void text(const TextField& field, std::string& out) {
    if (const auto value = reader_.text(field.key, true)) out = *value;
  }
  void vehicle(const TextField& field, std::string& out) {
    const std::string& fallback =
        std::string_view(field.key) == "sprayer" ? options_.default_sprayer_id : options_.default_manipulator_id;
    out = fallback;
    if (const auto value = reader_.text(field.key, fallback.empty())) out = *value;
  }
  void hint(const HintField& field, std::optional<double>& out) {
    out.reset();
    if (!hints_opened_) {
      hints_opened_ = true;
      hints_ = reader_.mapping("hints", false);
    }
    if (hints_) out = hints_->number(field.key, false);
  }
  void finish() {
    if (hints_) hints_->rejectUnknown();
  }

 private:
  FieldReader& reader_;
  const MissionReadOptions& options_;
  bool hints_opened_ = false;
  std::optional<FieldReader> hints_;
};

std::optional<std::string> readPlace(FieldReader& reader, const MissionReadOptions& options, MissionSpec& spec) {
  if (options.place == MissionReadOptions::Place::coordinates) {
    if (const auto target = reader.vector3("target", true, kPointShape)) spec.target = *target;
    if (const auto normal = reader.vector3("normal", true, kNormalShape)) spec.normal = *normal;
    return std::nullopt;
  }
  const FieldValue* site = reader.member("site", true);
  if (site == nullptr) return std::nullopt;
  if (site->kind() == FieldValue::Kind::text) {
    const std::string& name = site->textValue();
    const SiteSetup* found = options.sites ? options.sites->find(name) : nullptr;
    if (!found) {
      reader.fail("site", "unknown site '" + name + "' (known: " + (options.sites ? options.sites->names() : "none configured") +
                              ")");
      return std::nullopt;
    }
    spec.target = found->point;
    spec.normal = found->normal;
    return name;
  }
  if (site->kind() == FieldValue::Kind::mapping) {
    FieldReader site_fields(*site, reader.field("site"), reader.issues());
    if (const auto point = site_fields.vector3("point", true, kPointShape)) spec.target = *point;
    if (const auto normal = site_fields.vector3("normal", true, kNormalShape)) spec.normal = *normal;
    site_fields.rejectUnknown();
    return std::nullopt;
  }
  reader.fail("site", std::string("must be a site name or {\"point\": [x, y, z], \"normal\": [x, y, z]}, got ") +
                          describeKind(*site));
  return std::nullopt;
}

// The place's rules under the names the document used for it.
std::optional<std::string> placeField(const std::string& field, const MissionReadOptions& options,
                                      const std::optional<std::string>& site_name, const FieldReader& reader) {
  if (field != "target" && field != "normal") return field;
  if (options.place == MissionReadOptions::Place::coordinates) return field;
  if (reader.failed("site")) return std::nullopt;  // nothing usable was read for it
  if (site_name) return std::string("site");
  return std::string(field == "target" ? "site.point" : "site.normal");
}

class JsonWriter {
 public:
  explicit JsonWriter(json& out) : out_(out) {}
  void number(const NumberField& field, double value) { out_[field.key] = value; }
  void text(const TextField& field, const std::string& value) { out_[field.key] = value; }
  void vehicle(const TextField& field, const std::string& value) { out_[field.key] = value; }
  void hint(const HintField& field, const std::optional<double>& value) {
    if (!out_.contains("hints")) out_["hints"] = json::object();
    if (value) out_["hints"][field.key] = *value;
  }

 private:
  json& out_;
};

class SchemaWriter {
 public:
  SchemaWriter(std::string prefix, std::vector<SchemaEntry>& entries) : prefix_(std::move(prefix)), entries_(entries) {}
  void number(const NumberField& field, double) {
    entries_.push_back({prefix_ + "." + field.key, "number", field.unit,
                        field.default_value ? schemaNumber(*field.default_value) : "required", range(field.low, field.high),
                        field.description});
  }
  void text(const TextField& field, const std::string&) {
    entries_.push_back({prefix_ + "." + field.key, "text", "", "required",
                        field.rule == TextRule::identifier    ? "1 to 64 of a-z A-Z 0-9 _ - ., not . or .."
                        : field.rule == TextRule::sensor_name ? "a name in the sensor catalog (accelerometer, "
                                                                "strain_gauge, tilt_meter or a sensors.<name>)"
                                                              : "1 to 64 characters, no control characters",
                        field.description});
  }
  void vehicle(const TextField& field, const std::string& value) { text(field, value); }
  void hint(const HintField& field, const std::optional<double>&) {
    if (!hints_declared_) {
      hints_declared_ = true;
      entries_.push_back({prefix_ + ".hints", "section", "", "optional", "", "overrides of the policy for this mission"});
    }
    entries_.push_back({prefix_ + ".hints." + field.key, "number", field.unit, "", range(field.low, field.high),
                        field.description});
  }

 private:
  static std::string range(double low, double high) { return ">= " + schemaNumber(low) + " and <= " + schemaNumber(high); }
  std::string prefix_;
  std::vector<SchemaEntry>& entries_;
  bool hints_declared_ = false;
};

}  // namespace

std::vector<FieldIssue> validateMissionSpec(const MissionSpec& spec) { return rulesOf(spec); }

MissionReading readMission(FieldReader& reader, const MissionReadOptions& options) {
  MissionReading reading;
  MissionSpec& spec = reading.spec;
  const std::size_t first_issue = reader.issues().size();
  bool id_absent = false;
  switch (options.id) {
    case MissionReadOptions::Id::field:
    case MissionReadOptions::Id::optional:
      if (const auto id = reader.text("id", options.id == MissionReadOptions::Id::field)) {
        spec.id = *id;
      } else {
        id_absent = !reader.failed("id");
      }
      break;
    case MissionReadOptions::Id::given: spec.id = options.given_id; break;
  }
  reading.site_name = readPlace(reader, options, spec);
  FieldsFromDocument fields(reader, options);
  visitMissionFields(spec, fields);
  fields.finish();
  reader.rejectUnknown();

  const bool vehicle_failed = reader.failed("sprayer") || reader.failed("manipulator");
  for (FieldIssue issue : rulesOf(spec, !vehicle_failed)) {
    if (issue.field == "id" && id_absent) continue;
    const std::optional<std::string> field = placeField(issue.field, options, reading.site_name, reader);
    if (!field || reader.failed(*field)) continue;
    reader.fail(*field, std::move(issue.reason));
  }
  if (options.sensors && !reader.failed("sensor") && !spec.sensor_type.empty() &&
      !options.sensors->find(spec.sensor_type)) {
    reader.fail("sensor", "unknown sensor '" + spec.sensor_type + "' (known: " + options.sensors->names() + ")");
  }
  reading.issues.assign(reader.issues().begin() + static_cast<std::ptrdiff_t>(first_issue), reader.issues().end());
  return reading;
}

json missionSpecToJson(const MissionSpec& spec) {
  json out = {{"id", spec.id},
              {"target", json::array({spec.target.x(), spec.target.y(), spec.target.z()})},
              {"normal", json::array({spec.normal.x(), spec.normal.y(), spec.normal.z()})}};
  JsonWriter writer(out);
  visitMissionFields(spec, writer);
  return out;
}

std::vector<FieldIssue> missionSpecFromJson(const json& document, MissionSpec& spec) {
  if (!document.is_object()) {
    return {{"", std::string("must be a JSON object, got ") + describeKind(fieldValueFromJson(document))}};
  }
  const FieldValue value = fieldValueFromJson(document);
  std::vector<FieldIssue> issues;
  FieldReader reader(value, "", issues);
  MissionReading reading = readMission(reader, MissionReadOptions{});
  if (reading.issues.empty()) spec = std::move(reading.spec);
  return reading.issues;
}

std::vector<SchemaEntry> missionSchema(const std::string& prefix) {
  std::vector<SchemaEntry> entries{
      {prefix + ".target", "list of numbers", "m", "required", "finite", "where the sensor goes: a point on the surface, world"},
      {prefix + ".normal", "list of numbers", "", "required", "unit length", "outward surface normal, world"}};
  const MissionSpec example;
  SchemaWriter writer(prefix, entries);
  visitMissionFields(example, writer);
  return entries;
}

}  // namespace bondline
