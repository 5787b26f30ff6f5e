#pragma once
// The body of POST /v1/missions, checked before anything changes. The mission
// is read by its one declaration (core/mission_spec.hpp: the same reader and
// rules as a scenario file's `missions:`), in the request's form: the place is
// a named site or a point and normal, the id and the vehicles may be left to
// the service. Every problem is collected with the field it belongs to
// (unknown fields, wrong types, missing required fields, out-of-range values,
// an unknown site), so one 400 lists them all.
//
//   {"id": "pier-1",                     optional; the service names it otherwise
//    "site": "pier-wall" | {"point": [x, y, z], "normal": [x, y, z]},
//    "force_n": 5, "cure_s": 300, "worklife_s": 600, "sensor": "accelerometer",   a sensor catalog name
//    "spray_duration_s": 4,              optional
//    "sprayer": "sprayer", "manipulator": "manipulator",   optional when the service has a team
//    "hints": {"spray_standoff_m", "detect_standoff_m", "approach_speed_mps"}}   optional
#include <map>
#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/mission_spec.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/site_setup.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::api {

// What a service fills in for a request: the sites it may name and the
// vehicles it gets when it names none (empty: the request must name them).
struct MissionRequestContext {
  SiteCatalog sites;
  std::string default_sprayer_id;
  std::string default_manipulator_id;
  // What the world the missions run in asks of a request that passed its own
  // rules (the target on a face, the force, cure and worklife within the
  // resin's), fields as in the mission's JSON form ("target", "normal",
  // "force_n", ...); none: no world to check against.
  std::function<std::vector<FieldIssue>(const MissionSpec&)> world_issues;
  // The role of each vehicle the service knows: a "sprayer" must be a
  // sprayer (ids it does not know are left to the fleet check).
  std::map<std::string, VehicleType> vehicle_types;
  // The sensors "sensor" may name (GET /v1/sensors); an unknown name is
  // refused with the known ones. None: any label (a service without a fleet).
  std::optional<SensorCatalog> sensors;
};

struct ParsedMissionRequest {
  MissionSpec spec;  // the id is empty when the request gave none: the service names it
  std::optional<std::string> site_name;
  std::vector<FieldIssue> errors;  // empty = accepted
};

[[nodiscard]] ParsedMissionRequest readMissionRequest(const nlohmann::json& request, const MissionRequestContext& context);

// The request as the service shows it back: every field present, the site as
// the client gave it ({"name", "point", "normal"}; name null for coordinates).
nlohmann::json missionRequestJson(const MissionSpec& spec, const std::optional<std::string>& site_name);

// Bodies of POST .../pause and .../resume: empty or {}. POST .../abort:
// empty, {} or {"reason": "1 to 200 characters, no control characters"}.
[[nodiscard]] std::vector<FieldIssue> parseEmptyCommand(const nlohmann::json& body);
[[nodiscard]] std::vector<FieldIssue> parseAbortCommand(const nlohmann::json& body, std::string& reason);
// POST .../requeue: empty, {} or {"id": "the new mission's id"} (checked as a
// submission's id is; empty: the service names it).
[[nodiscard]] std::vector<FieldIssue> parseRequeueCommand(const nlohmann::json& body, std::string& new_id);

inline constexpr const char* kDefaultAbortReason = "aborted by the operator";

}  // namespace bondline::api
