#include "bondline/api/mission_request.hpp"


#include <tuple>

#include "bondline/core/field_reader.hpp"
#include "bondline/core/text_rules.hpp"

namespace bondline::api {
namespace {

using nlohmann::json;

json vectorJson(const Vector3& vector) { return json::array({vector.x(), vector.y(), vector.z()}); }

// A body that must be a JSON object: the issue when it is not.
std::optional<FieldIssue> notAnObject(const json& body, const char* what) {
  if (body.is_object()) return std::nullopt;
  return FieldIssue{"body", std::string(what) + ", got " + describeKind(fieldValueFromJson(body))};
}

// The vehicles' roles, when the service knows its team (the world's checks
// are the service's: MissionRequestContext::world_issues).
void checkRoles(const MissionRequestContext& context, ParsedMissionRequest& parsed) {
  for (const auto& [field, id, role] : {std::tuple{"sprayer", parsed.spec.sprayer_id, VehicleType::sprayer},
                                        std::tuple{"manipulator", parsed.spec.manipulator_id, VehicleType::manipulator}}) {
    // A known id is well formed; its role is worth saying even beside "must differ".
    const auto known = context.vehicle_types.find(id);
    if (known == context.vehicle_types.end() || known->second == role) continue;
    parsed.errors.push_back({field, "vehicle '" + id + "' is a " + toString(known->second) + ", not a " + toString(role)});
  }
}

}  // namespace

ParsedMissionRequest readMissionRequest(const json& request, const MissionRequestContext& context) {
  ParsedMissionRequest parsed;
  if (auto issue = notAnObject(request, "must be a JSON object")) {
    parsed.errors.push_back(std::move(*issue));
    return parsed;
  }
  MissionReadOptions options;
  options.place = MissionReadOptions::Place::site;
  options.sites = &context.sites;
  if (context.sensors) options.sensors = &*context.sensors;
  options.id = MissionReadOptions::Id::optional;
  options.default_sprayer_id = context.default_sprayer_id;
  options.default_manipulator_id = context.default_manipulator_id;
  const FieldValue body = fieldValueFromJson(request);
  FieldReader reader(body, "", parsed.errors);
  MissionReading reading = readMission(reader, options);
  parsed.spec = std::move(reading.spec);
  parsed.site_name = std::move(reading.site_name);
  checkRoles(context, parsed);
  return parsed;
}

json missionRequestJson(const MissionSpec& spec, const std::optional<std::string>& site_name) {
  json shown = missionSpecToJson(spec);
  shown.erase("target");
  shown.erase("normal");
  shown["site"] = {{"name", site_name ? json(*site_name) : json()},
                   {"point", vectorJson(spec.target)},
                   {"normal", vectorJson(spec.normal)}};
  return shown;
}

std::vector<FieldIssue> parseEmptyCommand(const json& body) {
  if (body.is_null()) return {};
  if (auto issue = notAnObject(body, "must be empty or a JSON object")) return {*issue};
  std::vector<FieldIssue> errors;
  for (const auto& [key, value] : body.items()) errors.push_back({key, "unknown field"});
  return errors;
}

std::vector<FieldIssue> parseRequeueCommand(const json& body, std::string& new_id) {
  new_id.clear();
  if (body.is_null()) return {};
  if (auto issue = notAnObject(body, "must be empty or a JSON object")) return {*issue};
  std::vector<FieldIssue> errors;
  const FieldValue value = fieldValueFromJson(body);
  FieldReader fields(value, "", errors);
  if (const auto given = fields.text("id", false)) new_id = *given;
  fields.rejectUnknown();
  return errors;
}

std::vector<FieldIssue> parseAbortCommand(const json& body, std::string& reason) {
  reason = kDefaultAbortReason;
  if (body.is_null()) return {};
  if (auto issue = notAnObject(body, "must be empty or a JSON object")) return {*issue};
  std::vector<FieldIssue> errors;
  const FieldValue value = fieldValueFromJson(body);
  FieldReader fields(value, "", errors);
  if (const auto given = fields.text("reason", false)) {
    if (const auto problem = labelProblem(*given, 200)) {
      fields.fail("reason", *problem);
    } else {
      reason = *given;
    }
  }
  fields.rejectUnknown();
  return errors;
}

}  // namespace bondline::api
