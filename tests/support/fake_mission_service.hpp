#pragma once
// An in-memory MissionService for the API's tests and benchmark: the real
// request validation and views (mission_request.hpp, mission_view.hpp), the
// legal-transition rules of the mission machine in miniature (pause only while
// running, resume only while paused, abort until the end, one mission at a
// time with the rest queued), and hooks to move missions along by hand.
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_service.hpp"
#include "bondline/behaviors/mission_report.hpp"
#include "bondline/orchestrator/fleet_registry.hpp"
#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::testing {

class FakeMissionService : public api::MissionService {
 public:
  FakeMissionService();

  api::ServiceReply submit(const nlohmann::json& request) override;
  api::ServiceReply list(const std::string& state_filter) override;
  api::ServiceReply get(const std::string& mission_id) override;
  api::ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) override;
  api::EventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) override;
  api::ServiceReply fleet() override;
  api::ServiceReply vehicle(const std::string& vehicle_id) override;
  api::ServiceReply health() override;

  // Test hooks: each emits the event a real service would.
  void moveTo(const std::string& mission_id, behaviors::MissionStatePath state_path);
  void setCureRemaining(const std::string& mission_id, double remaining_s);
  void finish(const std::string& mission_id, behaviors::MissionOutcome outcome, const std::string& reason = {});
  // Emits `count` service-wide events (no mission).
  void emitServiceEvents(int count);
  void setTime(double now_s);

  // Accepted changes so far (submits and legal commands); a refused request must not move it.
  int mutations() const;
  std::size_t missionCount() const;
  std::uint64_t lastEventId() const;

 private:
  struct Mission {
    nlohmann::json request;
    behaviors::MissionReport report;
    double submitted_s = 0.0;
    std::string cached_view;  // serialised view, empty when stale
  };
  Mission* find(const std::string& id);
  nlohmann::json view(const Mission& mission) const;
  void emit(const std::string& mission_id, const std::string& type, nlohmann::json data);
  void transition(Mission& mission, behaviors::MissionStatePath to);
  void startNextQueued();
  // The commands, under the lock, on a mission that exists.
  api::ServiceReply pause(Mission& mission);
  api::ServiceReply resume(Mission& mission);
  api::ServiceReply abort(Mission& mission, const std::string& reason);

  mutable std::mutex mutex_;
  api::MissionRequestContext requests_;
  behaviors::MissionPolicy policy_;
  std::deque<Mission> missions_;  // a deque: growth never moves the missions
  std::map<std::string, std::size_t> index_;  // id -> position in missions_
  std::size_t active_ = SIZE_MAX;             // the mission holding the team
  std::size_t queue_cursor_ = 0;              // no queued mission before this one
  std::deque<api::MissionEvent> events_;
  std::vector<orchestrator::FleetEntry> fleet_;
  double now_s_ = 0.0;
  int mutations_ = 0;
};

}  // namespace bondline::testing
