#include "bondline/behaviors/mission_spec.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "json_fields.hpp"

namespace bondline::behaviors {
namespace {

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

void checkRange(std::vector<FieldIssue>& errors, const std::string& field, double value, double low, double high,
                const char* unit) {
  if (!std::isfinite(value) || value < low || value > high) {
    errors.push_back(
        {field, "must be within [" + number(low) + ", " + number(high) + "] " + unit + ", got " + number(value)});
  }
}

void checkPositive(std::vector<FieldIssue>& errors, const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) errors.push_back({field, "must be > 0, got " + number(value)});
}

void checkNonNegative(std::vector<FieldIssue>& errors, const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) errors.push_back({field, "must be >= 0, got " + number(value)});
}

bool isIdentifier(const std::string& text) {
  if (text.empty() || text.size() > 64) return false;
  for (const char c : text) {
    const bool allowed =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!allowed) return false;
  }
  return true;
}

}  // namespace

std::vector<FieldIssue> validateMissionSpec(const MissionSpec& spec) {
  std::vector<FieldIssue> errors;
  const char* identifier_rule = "must be 1 to 64 characters of letters, digits, '_', '-' or '.'";
  if (!isIdentifier(spec.id)) errors.push_back({"id", identifier_rule});
  if (!spec.target.allFinite()) errors.push_back({"target", "must be finite"});
  if (!spec.normal.allFinite()) {
    errors.push_back({"normal", "must be finite"});
  } else if (std::abs(spec.normal.norm() - 1.0) > 1e-3) {
    errors.push_back({"normal", "must be a unit vector, got length " + number(spec.normal.norm())});
  }
  checkRange(errors, "force_n", spec.force_n, 0.1, 50.0, "N");
  checkRange(errors, "cure_s", spec.cure_s, 1.0, 3600.0, "s");
  checkRange(errors, "worklife_s", spec.worklife_s, 1.0, 86400.0, "s");
  checkRange(errors, "spray_duration_s", spec.spray_duration_s, 0.1, 120.0, "s");
  if (spec.sensor_type.empty() || spec.sensor_type.size() > 64) {
    errors.push_back({"sensor", "must be 1 to 64 characters"});
  }
  if (!isIdentifier(spec.sprayer_id)) errors.push_back({"sprayer", identifier_rule});
  if (!isIdentifier(spec.manipulator_id)) errors.push_back({"manipulator", identifier_rule});
  if (!spec.sprayer_id.empty() && spec.sprayer_id == spec.manipulator_id) {
    errors.push_back({"manipulator", "must differ from the sprayer"});
  }
  if (spec.hints.spray_standoff_m) {
    checkRange(errors, "hints.spray_standoff_m", *spec.hints.spray_standoff_m, 0.3, 10.0, "m");
  }
  if (spec.hints.detect_standoff_m) {
    checkRange(errors, "hints.detect_standoff_m", *spec.hints.detect_standoff_m, 0.5, 10.0, "m");
  }
  if (spec.hints.approach_speed_mps) {
    checkRange(errors, "hints.approach_speed_mps", *spec.hints.approach_speed_mps, 0.0, 2.0, "m/s");
  }
  return errors;
}

nlohmann::json toJson(const MissionSpec& spec) {
  nlohmann::json hints = nlohmann::json::object();
  if (spec.hints.spray_standoff_m) hints["spray_standoff_m"] = *spec.hints.spray_standoff_m;
  if (spec.hints.detect_standoff_m) hints["detect_standoff_m"] = *spec.hints.detect_standoff_m;
  if (spec.hints.approach_speed_mps) hints["approach_speed_mps"] = *spec.hints.approach_speed_mps;
  return {{"id", spec.id},
          {"target", detail::vectorToJson(spec.target)},
          {"normal", detail::vectorToJson(spec.normal)},
          {"force_n", spec.force_n},
          {"cure_s", spec.cure_s},
          {"worklife_s", spec.worklife_s},
          {"sensor", spec.sensor_type},
          {"spray_duration_s", spec.spray_duration_s},
          {"sprayer", spec.sprayer_id},
          {"manipulator", spec.manipulator_id},
          {"hints", std::move(hints)}};
}

std::vector<FieldIssue> missionSpecFromJson(const nlohmann::json& json, MissionSpec& spec) {
  std::vector<FieldIssue> errors;
  MissionSpec parsed;
  detail::JsonFields fields(json, "", errors);
  fields.text("id", parsed.id);
  fields.vector3("target", parsed.target);
  fields.vector3("normal", parsed.normal);
  fields.number("force_n", parsed.force_n);
  fields.number("cure_s", parsed.cure_s);
  fields.number("worklife_s", parsed.worklife_s);
  fields.text("sensor", parsed.sensor_type);
  fields.number("spray_duration_s", parsed.spray_duration_s);
  fields.text("sprayer", parsed.sprayer_id);
  fields.text("manipulator", parsed.manipulator_id);
  if (const nlohmann::json* hints = fields.object("hints", false)) {
    detail::JsonFields hint_fields(*hints, "hints", errors);
    hint_fields.optionalNumber("spray_standoff_m", parsed.hints.spray_standoff_m);
    hint_fields.optionalNumber("detect_standoff_m", parsed.hints.detect_standoff_m);
    hint_fields.optionalNumber("approach_speed_mps", parsed.hints.approach_speed_mps);
    hint_fields.rejectUnknown();
  }
  fields.rejectUnknown();
  if (!errors.empty()) return errors;
  errors = validateMissionSpec(parsed);
  if (errors.empty()) spec = std::move(parsed);
  return errors;
}

std::vector<FieldIssue> validateMissionPolicy(const MissionPolicy& policy) {
  std::vector<FieldIssue> errors;
  using Named = std::pair<const char*, double>;
  const Named positive[] = {{"preflight_timeout_s", policy.preflight_timeout_s},
                            {"state_freshness_s", policy.state_freshness_s},
                            {"cruise_speed_mps", policy.cruise_speed_mps},
                            {"spray_standoff_m", policy.spray_standoff_m},
                            {"detect_standoff_m", policy.detect_standoff_m},
                            {"search_timeout_s", policy.search_timeout_s},
                            {"lock_timeout_s", policy.lock_timeout_s},
                            {"lock_tolerance_m", policy.lock_tolerance_m},
                            {"max_blob_offset_m", policy.max_blob_offset_m},
                            {"max_blob_normal_error_rad", policy.max_blob_normal_error_rad},
                            {"take_off_timeout_s", policy.take_off_timeout_s},
                            {"transit_timeout_s", policy.transit_timeout_s},
                            {"approach_timeout_s", policy.approach_timeout_s},
                            {"contact_timeout_s", policy.contact_timeout_s},
                            {"detach_timeout_s", policy.detach_timeout_s},
                            {"contact_debounce_s", policy.contact_debounce_s},
                            {"max_out_of_contact_s", policy.max_out_of_contact_s}};
  for (const auto& [field, value] : positive) checkPositive(errors, field, value);
  const Named non_negative[] = {{"battery_margin", policy.battery_margin},
                                {"take_off_estimate_s", policy.take_off_estimate_s},
                                {"land_estimate_s", policy.land_estimate_s},
                                {"search_estimate_s", policy.search_estimate_s},
                                {"approach_estimate_s", policy.approach_estimate_s},
                                {"contact_estimate_s", policy.contact_estimate_s},
                                {"detach_estimate_s", policy.detach_estimate_s},
                                {"clear_distance_m", policy.clear_distance_m},
                                {"return_altitude_m", policy.return_altitude_m},
                                {"spray_timeout_margin_s", policy.spray_timeout_margin_s},
                                {"cure_margin_s", policy.cure_margin_s}};
  for (const auto& [field, value] : non_negative) checkNonNegative(errors, field, value);
  if (policy.max_blob_normal_error_rad > std::numbers::pi) {
    errors.push_back({"max_blob_normal_error_rad", "must be <= pi"});
  }
  if (policy.lock_detections < 1) errors.push_back({"lock_detections", "must be >= 1"});
  if (policy.max_recoveries < 0) errors.push_back({"max_recoveries", "must be >= 0"});
  return errors;
}

namespace {

// One table for both directions keeps the JSON names and the struct in step.
template <class Visitor>
void visitPolicy(MissionPolicy& policy, Visitor&& visit) {
  visit("preflight_timeout_s", policy.preflight_timeout_s);
  visit("state_freshness_s", policy.state_freshness_s);
  visit("battery_margin", policy.battery_margin);
  visit("cruise_speed_mps", policy.cruise_speed_mps);
  visit("take_off_estimate_s", policy.take_off_estimate_s);
  visit("land_estimate_s", policy.land_estimate_s);
  visit("search_estimate_s", policy.search_estimate_s);
  visit("approach_estimate_s", policy.approach_estimate_s);
  visit("contact_estimate_s", policy.contact_estimate_s);
  visit("detach_estimate_s", policy.detach_estimate_s);
  visit("spray_standoff_m", policy.spray_standoff_m);
  visit("detect_standoff_m", policy.detect_standoff_m);
  visit("clear_distance_m", policy.clear_distance_m);
  visit("return_altitude_m", policy.return_altitude_m);
  visit("search_timeout_s", policy.search_timeout_s);
  visit("lock_timeout_s", policy.lock_timeout_s);
  visit("lock_detections", policy.lock_detections);
  visit("lock_tolerance_m", policy.lock_tolerance_m);
  visit("max_blob_offset_m", policy.max_blob_offset_m);
  visit("max_blob_normal_error_rad", policy.max_blob_normal_error_rad);
  visit("take_off_timeout_s", policy.take_off_timeout_s);
  visit("transit_timeout_s", policy.transit_timeout_s);
  visit("spray_timeout_margin_s", policy.spray_timeout_margin_s);
  visit("approach_timeout_s", policy.approach_timeout_s);
  visit("contact_timeout_s", policy.contact_timeout_s);
  visit("detach_timeout_s", policy.detach_timeout_s);
  visit("cure_margin_s", policy.cure_margin_s);
  visit("contact_debounce_s", policy.contact_debounce_s);
  visit("max_recoveries", policy.max_recoveries);
  visit("max_out_of_contact_s", policy.max_out_of_contact_s);
}

}  // namespace

nlohmann::json toJson(const MissionPolicy& policy) {
  nlohmann::json json = nlohmann::json::object();
  MissionPolicy copy = policy;
  visitPolicy(copy, [&](const char* key, const auto& value) { json[key] = value; });
  return json;
}

std::vector<FieldIssue> missionPolicyFromJson(const nlohmann::json& json, MissionPolicy& policy) {
  std::vector<FieldIssue> errors;
  MissionPolicy parsed = policy;
  detail::JsonFields fields(json, "policy", errors);
  visitPolicy(parsed, [&](const char* key, auto& value) {
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, int>) {
      fields.integer(key, value, false);
    } else {
      fields.number(key, value, false);
    }
  });
  fields.rejectUnknown();
  if (!errors.empty()) return errors;
  errors = validateMissionPolicy(parsed);
  for (FieldIssue& error : errors) error.field = "policy." + error.field;
  if (errors.empty()) policy = parsed;
  return errors;
}

}  // namespace bondline::behaviors
