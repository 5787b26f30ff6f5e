#pragma once
// Everything the mission machine remembers besides its active state: per
// vehicle the last state and the goal last sent, the detections being
// collected, the cure's bookkeeping and the timeline. All of it goes into the
// snapshot, so nothing here may point anywhere.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bondline/behaviors/mission_report.hpp"
#include "bondline/behaviors/mission_policy.hpp"
#include "bondline/behaviors/mission_state.hpp"
#include "bondline/core/mission_messages.hpp"

namespace bondline::behaviors::detail {

struct GoalRecord {
  SkillGoal goal;                   // goal_id 0: nothing sent yet
  std::optional<SkillState> state;  // none until the first status
  double remaining_s = 0.0;
  double sent_at_s = 0.0;
  double last_status_at_s = 0.0;
  SkillFailure failure = SkillFailure::none;
  std::string reason;
  double outside_window_s = 0.0;  // hold: the agent's figure, as last reported

  bool sent() const { return goal.goal_id != 0; }
  bool live() const { return sent() && (!state || *state == SkillState::accepted || *state == SkillState::running); }
};

struct VehicleContext {
  std::string id;
  bool has_state = false;
  double state_received_at_s = 0.0;  // mission time
  Vector3 position = Vector3::Zero();
  bool armed = false;
  bool in_contact = false;
  std::optional<double> last_in_contact_at_s;  // mission time of the latest state with in_contact
  double remaining_flight_time_s = 0.0;
  std::optional<Vector3> home_hover;  // set from the first state
  GoalRecord goal;
  DutyStage duty = DutyStage::in_mission;

  bool hasFlown() const { return armed || goal.sent(); }
};

struct LockSample {
  Vector3 position = Vector3::Zero();
  Vector3 normal = Vector3::Zero();
  double radius_m = 0.0;
};

struct MissionContext {
  VehicleContext sprayer;
  VehicleContext manipulator;

  // The step's goal: its id, and which of the step's goals it is (transit:
  // 0 take_off, 1 go_to).
  std::uint64_t step_goal_id = 0;
  int step_stage = 0;
  std::optional<double> spray_remaining_s;  // for a spray re-sent after a pause

  std::vector<LockSample> lock_samples;

  // Cure (the rest is in `cure`): when the hold status that set
  // cure.remaining_s arrived, and when the current loss of contact began.
  double cure_status_at_s = 0.0;
  std::optional<double> contact_lost_at_s;
  // The manipulator state the resin window was last accounted at.
  std::optional<double> resin_window_sample_at_s;
  // The resin window's time the mission counted itself (outside the holds),
  // and the agent's figures of the holds that have ended.
  double resin_window_mission_s = 0.0;
  double resin_window_ended_holds_s = 0.0;
  // A hold replaced by the next goal before its last word (a contact loss
  // the mission saw first): its final status still brings the ticks it
  // counted since its last running one.
  std::uint64_t replaced_hold_goal_id = 0;
  double replaced_hold_outside_s = 0.0;

  MissionOutcome outcome = MissionOutcome::in_progress;
  std::string reason;
  std::vector<PhaseRecord> phases;
  std::vector<PauseRecord> pauses;
  CureProgress cure;
  MissionResults results;
  std::vector<std::string> warnings;
  int ignored_messages = 0;
};

nlohmann::json toJson(const MissionContext& context);
// Shared with the report's JSON.
nlohmann::json toJson(const PhaseRecord& phase);
nlohmann::json toJson(const PauseRecord& pause);
nlohmann::json toJson(const CureProgress& cure);
nlohmann::json toJson(const MissionResults& results);
// Into `context` only when every field is good.
std::vector<FieldIssue> missionContextFromJson(const nlohmann::json& json, MissionContext& context);

}  // namespace bondline::behaviors::detail
