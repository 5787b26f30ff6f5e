#include "bondline/behaviors/mission_policy.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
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

void checkPositive(std::vector<FieldIssue>& errors, const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) errors.push_back({field, "must be > 0, got " + number(value)});
}

void checkNonNegative(std::vector<FieldIssue>& errors, const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) errors.push_back({field, "must be >= 0, got " + number(value)});
}

}  // namespace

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
                                {"min_altitude_m", policy.min_altitude_m},
                                {"spray_timeout_margin_s", policy.spray_timeout_margin_s},
                                {"cure_margin_s", policy.cure_margin_s}};
  for (const auto& [field, value] : non_negative) checkNonNegative(errors, field, value);
  if (policy.max_blob_normal_error_rad > std::numbers::pi) {
    errors.push_back({"max_blob_normal_error_rad", "must be <= pi"});
  }
  if (policy.lock_detections < 1) errors.push_back({"lock_detections", "must be >= 1"});
  if (policy.max_recoveries < 0) errors.push_back({"max_recoveries", "must be >= 0"});
  if (policy.contact_retries < 0) errors.push_back({"contact_retries", "must be >= 0"});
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
  visit("min_altitude_m", policy.min_altitude_m);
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
  visit("contact_retries", policy.contact_retries);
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

nlohmann::json toJson(const MissionPolicy::ResinWindow& resin) {
  const auto bound = [](double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); };
  return {{"force_min_n", resin.force_min_n},
          {"force_max_n", bound(resin.force_max_n)},
          {"max_interruption_s", bound(resin.max_interruption_s)},
          {"required_overlap", resin.required_overlap}};
}

std::vector<FieldIssue> resinWindowFromJson(const nlohmann::json& json, MissionPolicy::ResinWindow& resin) {
  std::vector<FieldIssue> errors;
  if (!json.is_object()) return {{"resin", "must be an object"}};
  MissionPolicy::ResinWindow parsed;
  const auto read = [&](const char* key, double& out, bool null_is_infinite) {
    const auto found = json.find(key);
    if (found == json.end()) {
      errors.push_back({std::string("resin.") + key, "is required"});
    } else if (found->is_null() && null_is_infinite) {
      out = std::numeric_limits<double>::infinity();
    } else if (!found->is_number() || !std::isfinite(found->get<double>()) || found->get<double>() < 0.0) {
      errors.push_back({std::string("resin.") + key, "must be a number >= 0"});
    } else {
      out = found->get<double>();
    }
  };
  read("force_min_n", parsed.force_min_n, false);
  read("force_max_n", parsed.force_max_n, true);
  read("max_interruption_s", parsed.max_interruption_s, true);
  read("required_overlap", parsed.required_overlap, false);
  for (const auto& [key, value] : json.items()) {
    if (key != "force_min_n" && key != "force_max_n" && key != "max_interruption_s" && key != "required_overlap") {
      errors.push_back({"resin." + key, "unknown field"});
    }
  }
  if (errors.empty()) resin = parsed;
  return errors;
}

}  // namespace bondline::behaviors
