#pragma once
// What a sensor-mount mission tells the outside while it runs and when it ends:
// state, timeline in mission time, cure progress, results. Plain values; the
// JSON form is what the service's GET /v1/missions/{id} shows.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/frames.hpp"

namespace bondline::behaviors {

enum class MissionOutcome { in_progress, completed, aborted, failed };

const char* missionOutcomeName(MissionOutcome outcome);

// One top-level phase (preflight, spray, detect, approach, contact, cure,
// detach). A pause does not end a phase: the pause has its own record.
struct PhaseRecord {
  std::string name;
  double start_s = 0.0;
  std::optional<double> end_s;
};

struct PauseRecord {
  std::string state;  // the sub-state it paused, e.g. "cure/hold"
  double start_s = 0.0;
  std::optional<double> end_s;
};

struct CureProgress {
  double cure_s = 0.0;
  double remaining_s = 0.0;  // as last reported by the hold (agent clock), cure_s before it starts
  std::optional<double> start_s;
  std::optional<double> end_s;
  std::optional<double> deadline_s;
  int contact_lost_count = 0;
  double out_of_contact_s = 0.0;  // in total over the cure
};

struct MissionResults {
  std::optional<double> spray_start_s;  // the worklife counts from here
  std::optional<double> spray_end_s;
  std::optional<double> worklife_deadline_s;
  std::optional<Vector3> blob_position;
  std::optional<Vector3> blob_normal;
  std::optional<double> contact_start_s;
};

// Where a vehicle is in its own duty: "in_mission" (working for this mission),
// "detaching", "returning" (to its home hover), "landing", "landed",
// "idle" (released without having flown), "failed" (a return skill failed; the
// agent holds it in place), "lost".
struct VehicleDuty {
  std::string vehicle_id;
  std::string role;  // "sprayer" | "manipulator"
  std::string stage;
};

struct MissionReport {
  std::string id;
  double now_s = 0.0;
  std::string state_path;  // e.g. "cure/hold", "paused", "completed"
  std::string paused_in;   // the sub-state a pause will resume, empty when not paused
  MissionOutcome outcome = MissionOutcome::in_progress;
  std::string reason;  // why it was aborted or failed
  std::vector<PhaseRecord> phases;
  std::vector<PauseRecord> pauses;
  CureProgress cure;
  MissionResults results;
  std::vector<VehicleDuty> vehicles;
  std::vector<std::string> warnings;  // e.g. a return flight that failed after the work was done
  int ignored_messages = 0;           // stale goal ids, other vehicles, non-finite values
};

nlohmann::json toJson(const MissionReport& report);

}  // namespace bondline::behaviors
