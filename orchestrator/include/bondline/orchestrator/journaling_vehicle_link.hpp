#pragma once
// A VehicleLink that writes every goal to the journal before passing it on, so
// that after a restart the service knows the last goal each agent was given
// (to re-attach a mission whose agent still runs it) and continues the goal
// ids above it: Orchestrator(link, policy, journal.lastGoalId() + 1).
//
// If the journal cannot take the goal (disk full, I/O error) the goal is sent
// anyway and counted in unjournaledGoals(): a vehicle in the air must get its
// setpoint (a land, a detach) even when the record of it fails.
#include <string>

#include "bondline/orchestrator/journal.hpp"
#include "bondline/core/vehicle_link.hpp"

namespace bondline::orchestrator {

class JournalingVehicleLink final : public VehicleLink {
 public:
  // Both must outlive the link.
  JournalingVehicleLink(VehicleLink& inner, Journal& journal) : inner_(inner), journal_(journal) {}

  // Mission time stamped on the journaled goals.
  void setTime(double now_s) { now_s_ = now_s; }
  void send(const SkillGoal& goal) override;
  LinkInbox poll() override { return inner_.poll(); }

  int unjournaledGoals() const { return unjournaled_goals_; }
  const std::string& lastError() const { return last_error_; }

 private:
  VehicleLink& inner_;
  Journal& journal_;
  double now_s_ = 0.0;
  int unjournaled_goals_ = 0;
  std::string last_error_;
};

// The goal as the journal stores it (every field).
JournalGoal journalGoal(const SkillGoal& goal, double now_s);

}  // namespace bondline::orchestrator
