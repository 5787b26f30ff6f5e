#pragma once
// What a sensor-mount mission tells the outside while it runs and when it ends:
// state, timeline in mission time, cure progress, results. Plain values; the
// JSON form is what the service's GET /v1/missions/{id} shows.
#include <nlohmann/json_fwd.hpp>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bondline/behaviors/mission_state.hpp"
#include "bondline/core/frames.hpp"
#include "bondline/core/vehicle_parameters.hpp"

namespace bondline::behaviors {

// `interrupted` is never a machine's: a restarted service found no agent to
// carry the mission on (orchestrator's journal reconciliation).
enum class MissionOutcome { in_progress, completed, aborted, failed, interrupted };
inline constexpr std::array<MissionOutcome, 5> kMissionOutcomes{MissionOutcome::in_progress, MissionOutcome::completed,
                                                                MissionOutcome::aborted, MissionOutcome::failed,
                                                                MissionOutcome::interrupted};

const char* missionOutcomeName(MissionOutcome outcome);
std::optional<MissionOutcome> missionOutcomeFromName(std::string_view name);

// One top-level phase (preflight, spray, detect, approach, contact, cure,
// detach). A pause does not end a phase: the pause has its own record.
struct PhaseRecord {
  MissionPhase phase = MissionPhase::preflight;
  double start_s = 0.0;
  std::optional<double> end_s;
};

struct PauseRecord {
  MissionStatePath state;  // the step it paused, e.g. cure/hold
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
  // Since the first touch: the wrist sensor's pressing force outside the
  // resin's window (MissionPolicy::resin), or the glued face off the blob.
  // During the holds the agent's own figure (SkillStatus::outside_window_s,
  // counted at its tick rate); in contact and recovery the mission's, from
  // manipulator states. The part the agent counted is apart.
  double outside_resin_window_s = 0.0;
  double outside_resin_window_agent_s = 0.0;
  // The lowest fraction of the glued face over the blob a hold reported
  // (the agent's estimate); none before a hold judged it.
  std::optional<double> min_face_overlap;
};

struct MissionResults {
  std::optional<double> spray_start_s;  // the worklife counts from here
  std::optional<double> spray_end_s;
  std::optional<double> worklife_deadline_s;
  std::optional<Vector3> blob_position;
  std::optional<Vector3> blob_normal;
  std::optional<double> blob_radius_m;  // the locked detections' mean radius
  std::optional<double> contact_start_s;
  // The glued face's fraction over the blob when the detach decided to let
  // go or keep the sensor (the agent's estimate).
  std::optional<double> release_face_overlap;
  // Why each retry of the approach and contact was made (mission_policy.contact_retries).
  std::vector<std::string> retries;
};

// Where a vehicle is in its own duty: in_mission (working for this mission),
// detaching, returning (to its home hover), landing, landed, idle (released
// without having flown), failed (a return skill failed; the agent holds it in
// place), lost.
enum class DutyStage { in_mission, detaching, returning, landing, landed, idle, failed, lost };

const char* dutyStageName(DutyStage stage);
std::optional<DutyStage> dutyStageFromName(std::string_view name);
// Down for good: nothing the mission does will change it (landed, idle, failed, lost).
bool dutySettled(DutyStage stage);

struct VehicleDuty {
  std::string vehicle_id;
  VehicleType role = VehicleType::sprayer;
  DutyStage stage = DutyStage::in_mission;
};

struct MissionReport {
  std::string id;
  double now_s = 0.0;
  MissionStatePath state_path;             // e.g. cure/hold, paused, completed
  std::optional<MissionStatePath> paused_in;  // the step a resume returns to, while paused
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

// The cure still to go: the hold's last report once the cure has started, the whole cure before.
double cureRemaining(const MissionReport& report);
// 0 before the cure, 1 when it is done.
double cureDoneFraction(const MissionReport& report);

nlohmann::json toJson(const MissionReport& report);

}  // namespace bondline::behaviors
