#pragma once
// Two scripted agents behind the orchestrator's VehicleLink: each executes its
// latest goal for a fixed time and answers with statuses, a vehicle state per
// poll and, while surveying, locked detections of the blob. Time comes from
// setTime(); nothing here reads a clock.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bondline/core/vehicle_link.hpp"

namespace bondline::testing {

class ScriptedVehicleLink final : public VehicleLink {
 public:
  ScriptedVehicleLink(Vector3 blob_position, Vector3 blob_normal);

  void setTime(double now_s) { now_s_ = now_s; }
  void send(const SkillGoal& goal) override;
  LinkInbox poll() override;

  std::vector<SkillGoal> received;
  std::map<SkillKind, double> durations;

 private:
  struct Agent {
    std::string id;
    Vector3 position = Vector3::Zero();
    bool armed = false;
    bool in_contact = false;
    std::optional<SkillGoal> goal;
    double started_s = 0.0;
  };
  void status(LinkInbox& inbox, const Agent& agent, SkillState state, double remaining_s = 0.0,
              const std::string& reason = {}) const;
  void execute(LinkInbox& inbox, Agent& agent);
  Agent* agent(const std::string& id);

  Vector3 blob_position_;
  Vector3 blob_normal_;
  std::vector<SkillGoal> unread_;
  Agent sprayer_;
  Agent manipulator_;
  double now_s_ = 0.0;
  double last_detection_s_ = -1e9;
};

}  // namespace bondline::testing
