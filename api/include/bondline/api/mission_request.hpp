#pragma once
// The body of POST /v1/missions, checked before anything changes. Every problem
// is collected with the field it belongs to (unknown fields, wrong types,
// missing required fields, out-of-range values, an unknown site), so one 400
// lists them all. Ranges are the mission layer's own (validateMissionSpec), so
// a scenario file and an HTTP request are held to the same rules.
//
//   {"id": "pier-1",                     optional; the service names it otherwise
//    "site": "pier-wall" | {"point": [x, y, z], "normal": [x, y, z]},
//    "force_n": 5, "cure_s": 300, "worklife_s": 600, "sensor": "accelerometer",
//    "spray_duration_s": 4,              optional
//    "sprayer": "sprayer", "manipulator": "manipulator",   optional: the service's defaults
//    "hints": {"spray_standoff_m", "detect_standoff_m", "approach_speed_mps"}}   optional
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/behaviors/mission_spec.hpp"
#include "bondline/core/frames.hpp"

namespace bondline::api {

// A place on the structure a mission may name instead of giving coordinates.
struct NamedSite {
  std::string name;
  Vector3 point = Vector3::Zero();     // m, world
  Vector3 normal = -Vector3::UnitX();  // outward, unit
  std::string description;
};

class SiteCatalog {
 public:
  SiteCatalog() = default;
  explicit SiteCatalog(std::vector<NamedSite> sites) : sites_(std::move(sites)) {}
  const NamedSite* find(const std::string& name) const;
  const std::vector<NamedSite>& sites() const { return sites_; }
  // Every bad entry (name, finite point, unit normal, duplicates), as fields "sites[i]...".
  std::vector<FieldIssue> validate() const;

 private:
  std::vector<NamedSite> sites_;
};

struct MissionDefaults {
  std::string sprayer = "sprayer";
  std::string manipulator = "manipulator";
  double spray_duration_s = 4.0;
};

struct ParsedMissionRequest {
  behaviors::MissionSpec spec;
  // The request as the service shows it back: every field present, the site
  // resolved ({"name", "point", "normal"}; name null for coordinates).
  nlohmann::json normalized;
  std::vector<FieldIssue> errors;  // empty = accepted
};

// `generated_id` is used when the request has no "id".
ParsedMissionRequest parseMissionRequest(const nlohmann::json& request, const SiteCatalog& sites,
                                         const MissionDefaults& defaults, const std::string& generated_id);

// A cure must fit the manipulator's battery: the flight still needed from the
// approach to the landing (policy estimates plus the cure) times
// (1 + battery_margin) must not exceed its remaining flight time. The full
// preflight check runs again when the mission starts; this one answers at once.
std::optional<FieldIssue> checkCureFitsFlightTime(const behaviors::MissionSpec& spec,
                                                             double remaining_flight_time_s,
                                                             const behaviors::MissionPolicy& policy);

// Bodies of POST .../pause and .../resume: empty or {}. POST .../abort:
// empty, {} or {"reason": "text of at most 200 characters"}.
std::vector<FieldIssue> parseEmptyCommand(const nlohmann::json& body);
std::vector<FieldIssue> parseAbortCommand(const nlohmann::json& body, std::string& reason);

inline constexpr const char* kDefaultAbortReason = "aborted by the operator";

}  // namespace bondline::api
