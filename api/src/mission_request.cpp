#include "bondline/api/mission_request.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "bondline/core/closest_name.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

const char* typeName(const json& value) {
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

// Reads one object's fields, remembering which failed so the range checks that
// follow do not report them twice.
class FieldReader {
 public:
  FieldReader(const json& object, std::string prefix, std::vector<FieldIssue>& errors, std::set<std::string>& failed)
      : object_(object), prefix_(std::move(prefix)), errors_(errors), failed_(failed) {}

  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void fail(const std::string& key, std::string reason) {
    errors_.push_back({name(key), std::move(reason)});
    failed_.insert(name(key));
  }

  const json* member(const std::string& key, bool required) {
    known_.insert(key);
    const auto found = object_.find(key);
    if (found == object_.end() || found->is_null()) {
      if (required) fail(key, "is required");
      return nullptr;
    }
    return &*found;
  }
  bool numberField(const std::string& key, double& out, bool required) {
    const json* value = member(key, required);
    if (!value) return false;
    if (!value->is_number()) {
      fail(key, std::string("must be a number, got ") + typeName(*value));
      return false;
    }
    out = value->get<double>();
    return true;
  }
  bool textField(const std::string& key, std::string& out, bool required) {
    const json* value = member(key, required);
    if (!value) return false;
    if (!value->is_string()) {
      fail(key, std::string("must be a string, got ") + typeName(*value));
      return false;
    }
    out = value->get<std::string>();
    return true;
  }
  bool vectorField(const std::string& key, Vector3& out) {
    const json* value = member(key, true);
    if (!value) return false;
    if (!value->is_array() || value->size() != 3 ||
        !std::all_of(value->begin(), value->end(), [](const json& item) { return item.is_number(); })) {
      fail(key, "must be an array of 3 numbers [x, y, z] in metres, world frame");
      return false;
    }
    out = Vector3((*value)[0].get<double>(), (*value)[1].get<double>(), (*value)[2].get<double>());
    return true;
  }
  void rejectUnknown() {
    for (const auto& [key, value] : object_.items()) {
      if (known_.contains(key)) continue;
      std::string reason = "unknown field";
      const std::string nearest = closestName(key, known_);
      if (!nearest.empty()) reason += " (did you mean '" + nearest + "'?)";
      fail(key, reason);
    }
  }

 private:
  const json& object_;
  std::string prefix_;
  std::vector<FieldIssue>& errors_;
  std::set<std::string>& failed_;
  std::set<std::string> known_;
};

json vectorJson(const Vector3& vector) { return json::array({vector.x(), vector.y(), vector.z()}); }

std::string siteNames(const SiteCatalog& sites) {
  std::string names;
  for (const NamedSite& site : sites.sites()) names += (names.empty() ? "" : ", ") + site.name;
  return names.empty() ? "none configured" : names;
}

}  // namespace

const NamedSite* SiteCatalog::find(const std::string& name) const {
  for (const NamedSite& site : sites_) {
    if (site.name == name) return &site;
  }
  return nullptr;
}

std::vector<FieldIssue> SiteCatalog::validate() const {
  std::vector<FieldIssue> errors;
  std::set<std::string> names;
  for (std::size_t i = 0; i < sites_.size(); ++i) {
    const NamedSite& site = sites_[i];
    const std::string field = "sites[" + std::to_string(i) + "]";
    if (site.name.empty() || site.name.size() > 64) errors.push_back({field + ".name", "must be 1 to 64 characters"});
    if (!names.insert(site.name).second) errors.push_back({field + ".name", "'" + site.name + "' is given twice"});
    if (!site.point.allFinite()) errors.push_back({field + ".point", "must be finite"});
    if (!site.normal.allFinite() || std::abs(site.normal.norm() - 1.0) > 1e-3) {
      errors.push_back({field + ".normal", "must be a finite unit vector"});
    }
  }
  return errors;
}

ParsedMissionRequest parseMissionRequest(const json& request, const SiteCatalog& sites,
                                         const MissionDefaults& defaults, const std::string& generated_id) {
  ParsedMissionRequest parsed;
  std::vector<FieldIssue>& errors = parsed.errors;
  if (!request.is_object()) {
    errors.push_back({"body", std::string("must be a JSON object, got ") + typeName(request)});
    return parsed;
  }
  std::set<std::string> failed;
  FieldReader fields(request, "", errors, failed);
  behaviors::MissionSpec& spec = parsed.spec;
  spec.id = generated_id;
  spec.sprayer_id = defaults.sprayer;
  spec.manipulator_id = defaults.manipulator;
  spec.spray_duration_s = defaults.spray_duration_s;
  fields.textField("id", spec.id, false);

  json site_json;
  if (const json* site = fields.member("site", true)) {
    if (site->is_string()) {
      const std::string name = site->get<std::string>();
      if (const NamedSite* found = sites.find(name)) {
        spec.target = found->point;
        spec.normal = found->normal;
        site_json = {{"name", name}, {"point", vectorJson(found->point)}, {"normal", vectorJson(found->normal)}};
      } else {
        fields.fail("site", "unknown site '" + name + "' (known: " + siteNames(sites) + ")");
      }
    } else if (site->is_object()) {
      FieldReader site_fields(*site, "site", errors, failed);
      site_fields.vectorField("point", spec.target);
      site_fields.vectorField("normal", spec.normal);
      site_fields.rejectUnknown();
      site_json = {{"name", nullptr}, {"point", vectorJson(spec.target)}, {"normal", vectorJson(spec.normal)}};
    } else {
      fields.fail("site", std::string("must be a site name or {\"point\": [x, y, z], \"normal\": [x, y, z]}, got ") +
                              typeName(*site));
    }
  }
  fields.numberField("force_n", spec.force_n, true);
  fields.numberField("cure_s", spec.cure_s, true);
  fields.numberField("worklife_s", spec.worklife_s, true);
  fields.textField("sensor", spec.sensor_type, true);
  fields.numberField("spray_duration_s", spec.spray_duration_s, false);
  fields.textField("sprayer", spec.sprayer_id, spec.sprayer_id.empty());
  fields.textField("manipulator", spec.manipulator_id, spec.manipulator_id.empty());
  if (const json* hints = fields.member("hints", false)) {
    if (!hints->is_object()) {
      fields.fail("hints", std::string("must be an object, got ") + typeName(*hints));
    } else {
      FieldReader hint_fields(*hints, "hints", errors, failed);
      double value = 0.0;
      if (hint_fields.numberField("spray_standoff_m", value, false)) spec.hints.spray_standoff_m = value;
      if (hint_fields.numberField("detect_standoff_m", value, false)) spec.hints.detect_standoff_m = value;
      if (hint_fields.numberField("approach_speed_mps", value, false)) spec.hints.approach_speed_mps = value;
      hint_fields.rejectUnknown();
    }
  }
  fields.rejectUnknown();

  // The mission layer's ranges, for every field that was read.
  for (FieldIssue error : behaviors::validateMissionSpec(spec)) {
    if (error.field == "target") error.field = "site.point";
    if (error.field == "normal") error.field = "site.normal";
    const bool site_failed = failed.contains("site") && error.field.rfind("site", 0) == 0;
    if (failed.contains(error.field) || site_failed) continue;
    if (error.field == "site.point" || error.field == "site.normal") {
      if (site_json.is_object() && !site_json["name"].is_null()) error.field = "site";
    }
    errors.push_back(std::move(error));
  }
  if (!errors.empty()) return parsed;

  // The mission as behaviors keeps it, with the site as the client named it
  // in place of the resolved target and normal.
  parsed.normalized = behaviors::toJson(spec);
  parsed.normalized.erase("target");
  parsed.normalized.erase("normal");
  parsed.normalized["site"] = site_json;
  return parsed;
}

std::optional<FieldIssue> checkCureFitsFlightTime(const behaviors::MissionSpec& spec, double remaining_flight_time_s,
                                                  const behaviors::MissionPolicy& policy) {
  if (!std::isfinite(remaining_flight_time_s)) return std::nullopt;
  const double needed = (policy.approach_estimate_s + policy.contact_estimate_s + spec.cure_s +
                         policy.detach_estimate_s + policy.land_estimate_s) *
                        (1.0 + policy.battery_margin);
  if (needed <= remaining_flight_time_s) return std::nullopt;
  return FieldIssue{"cure_s", "a cure of " + number(spec.cure_s) + " s needs about " + number(std::round(needed)) +
                                  " s of flight with the approach, detach, landing and margin; manipulator '" +
                                  spec.manipulator_id + "' has " + number(std::round(remaining_flight_time_s)) +
                                  " s left"};
}

std::vector<FieldIssue> parseEmptyCommand(const json& body) {
  std::vector<FieldIssue> errors;
  if (body.is_null()) return errors;
  if (!body.is_object()) return {{"body", std::string("must be empty or a JSON object, got ") + typeName(body)}};
  for (const auto& [key, value] : body.items()) errors.push_back({key, "unknown field"});
  return errors;
}

std::vector<FieldIssue> parseAbortCommand(const json& body, std::string& reason) {
  std::vector<FieldIssue> errors;
  reason = kDefaultAbortReason;
  if (body.is_null()) return errors;
  if (!body.is_object()) return {{"body", std::string("must be empty or a JSON object, got ") + typeName(body)}};
  std::set<std::string> failed;
  FieldReader fields(body, "", errors, failed);
  std::string given;
  if (fields.textField("reason", given, false)) {
    if (given.empty() || given.size() > 200) {
      fields.fail("reason", "must be 1 to 200 characters");
    } else {
      reason = given;
    }
  }
  fields.rejectUnknown();
  return errors;
}

}  // namespace bondline::api
