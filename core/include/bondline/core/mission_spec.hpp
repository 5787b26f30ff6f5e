#pragma once
// One sensor-mount mission: where the sensor goes, with what force, for how
// long, and which two vehicles do it. The one type every layer uses: the
// scenario loader (`missions:`), the HTTP API (POST /v1/missions), the
// orchestrator and the mission machine, the journal and the snapshots.
//
// Its fields, their defaults and ranges are declared once (mission_spec.cpp)
// and that declaration reads a YAML entry and a JSON object alike (through
// FieldReader), checks a spec built in code, writes the JSON form and lists
// the keys for `bondline config schema`; so a scenario file, a request and a
// spec restored from a journal are held to the same rules in the same words.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/field_issue.hpp"
#include "bondline/core/field_reader.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/core/schema_entry.hpp"
#include "bondline/core/sensor_catalog.hpp"
#include "bondline/core/site_setup.hpp"

namespace bondline {

inline constexpr double kDefaultSprayDurationS = 4.0;

// Optional overrides of the mission policy's geometry for one site.
struct MissionHints {
  std::optional<double> spray_standoff_m;    // sprayer nozzle distance from the surface
  std::optional<double> detect_standoff_m;   // manipulator camera distance while searching
  std::optional<double> approach_speed_mps;  // passed to the approach skill (0 = the vehicle's default)
};

struct MissionSpec {
  std::string id;
  Vector3 target = Vector3::Zero();    // m, world: where the sensor goes (and the resin)
  Vector3 normal = -Vector3::UnitX();  // outward surface normal, unit
  double force_n = 0.0;                // N, pressing force during contact and cure
  double cure_s = 0.0;                 // s the force must be held
  double worklife_s = 0.0;             // s, resin open time: contact must begin within it
  std::string sensor_type;             // a sensor catalog name (core/sensor_catalog.hpp)
  double spray_duration_s = kDefaultSprayDurationS;
  std::string sprayer_id;
  std::string manipulator_id;
  MissionHints hints;
};

// Every broken rule of a spec built in code (fields as in the JSON form, e.g.
// "force_n", "hints.detect_standoff_m"); empty when it can run.
[[nodiscard]] std::vector<FieldIssue> validateMissionSpec(const MissionSpec& spec);

// How a document gives the mission's place and identity, and what the reader
// fills in when a field is absent.
struct MissionReadOptions {
  enum class Place {
    coordinates,  // "target": [x, y, z], "normal": [x, y, z] (scenario files, journaled specs)
    site,         // "site": a name from `sites`, or {"point": [...], "normal": [...]} (mission requests)
  };
  Place place = Place::coordinates;
  const SiteCatalog* sites = nullptr;  // names a Place::site mission may give; none when null
  // The sensors "sensor" may name: an unknown name is refused, naming the
  // known ones. Null: any label is read (a journaled spec, checked when it
  // was submitted; what runs it resolves the name again).
  const SensorCatalog* sensors = nullptr;
  enum class Id {
    field,     // "id" is required
    optional,  // "id" may be absent: the spec's id stays empty and its owner names it
    given,     // the id is `given_id` (a scenario's mapping key); no "id" field
  };
  Id id = Id::field;
  std::string given_id;
  // The vehicles a mission gets when it names none (a service configured with
  // its team); empty: the field is required.
  std::string default_sprayer_id;
  std::string default_manipulator_id;
};

struct MissionReading {
  MissionSpec spec;                       // meaningful only when `issues` is empty
  std::optional<std::string> site_name;   // Place::site with a name
  std::vector<FieldIssue> issues;
};

// Reads the mission's fields from `reader`'s mapping, rejects the fields
// nobody asked for (a caller reads its own extra fields, e.g. a schedule's,
// from the same reader first), then checks the rules of every field that was
// read. Problems go to the reader's issues and to the result, in that order:
// presence and kind, unknown fields, ranges and rules.
[[nodiscard]] MissionReading readMission(FieldReader& reader, const MissionReadOptions& options);

// The JSON form (Place::coordinates, Id::field): {"id", "target", "normal",
// "force_n", "cure_s", "worklife_s", "sensor", "spray_duration_s", "sprayer",
// "manipulator", "hints": {...}}. Reading it collects every problem and writes
// `spec` only when there is none.
nlohmann::json missionSpecToJson(const MissionSpec& spec);
[[nodiscard]] std::vector<FieldIssue> missionSpecFromJson(const nlohmann::json& json, MissionSpec& spec);

// The declared keys (coordinates form, without "id") under `prefix`, e.g.
// "missions.<id>", as `bondline config schema` lists them.
std::vector<SchemaEntry> missionSchema(const std::string& prefix);

}  // namespace bondline
