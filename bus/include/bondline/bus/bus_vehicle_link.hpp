#pragma once
// The orchestrator's link to the agents over the DDS bus (bus/): goals out on
// the goal topic, statuses and detections in, states and health from the
// liveliness monitor. Poll-style: nothing here runs on a DDS thread.
#include <memory>

#include "bondline/core/vehicle_link.hpp"

namespace bondline::bus {

class BusParticipant;


class BusVehicleLink final : public VehicleLink {
 public:
  // The participant must outlive the link.
  explicit BusVehicleLink(const bus::BusParticipant& participant);
  ~BusVehicleLink() override;

  void send(const SkillGoal& goal) override;
  // `now_s` stamps health changes; poll() uses the time of the last setTime().
  void setTime(double now_s) { now_s_ = now_s; }
  LinkInbox poll() override;
  // Goals that failed validation or the DDS write (never silently dropped).
  int rejectedGoals() const { return rejected_goals_; }
  // Polls whose time (setTime) the health monitor refused: nothing was taken then.
  int refusedHealthUpdates() const { return refused_health_updates_; }
  // Agents whose goal readers are matched (discovery is asynchronous).
  int matchedAgents() const;

 private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation_;
  double now_s_ = 0.0;
  int rejected_goals_ = 0;
  int refused_health_updates_ = 0;
  bool health_refused_ = false;  // the last poll's time was refused
};

}  // namespace bondline::bus
