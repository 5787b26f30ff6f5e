#pragma once
// The MissionService over the real orchestrator and its journal.
//
// Threads: the HTTP threads call the MissionService methods, the run loop
// calls step(now) instead of Orchestrator::update(now). They share the
// orchestrator through ONE MUTEX, not a command queue: a command's answer is
// the state machine's own verdict (200 or 409 and the mission as it is
// afterwards), which the HTTP thread can give at once under the lock, whereas
// a queue would make every request wait for the loop's next tick (and hang
// while the loop is slow or stopped). Everything done under the lock is short:
// the machine's steps, non-blocking link writes and one journal commit.
//
// Journal order: a submitted mission is committed before the orchestrator sees
// it; goals are committed before they leave (JournalingVehicleLink, which the
// caller puts between the orchestrator and the bus); transitions, commands and
// progress are committed, with the missions' snapshots, before any client can
// see them (before the HTTP answer, before the event reaches a stream). If the
// journal fails, mutating requests are answered 503 and health says degraded;
// the loop keeps stepping so the vehicles stay commanded.
//
// Missions the journal knows but the orchestrator does not run (e.g. finished
// or `interrupted` before a restart) are shown as the journal last saw them.
// The service takes the orchestrator's transition listener for itself, and
// once it exists nothing else may call the orchestrator (step() replaces
// update(); the commands go through the service), or the journal and the
// lock are bypassed.
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_service.hpp"
#include "bondline/orchestrator/journal.hpp"
#include "bondline/orchestrator/orchestrator.hpp"

namespace bondline::api {

struct OrchestratorServiceOptions {
  SiteCatalog sites;
  // The vehicles a request gets when it names none (empty: it must name them).
  std::string default_sprayer_id = "sprayer";
  std::string default_manipulator_id = "manipulator";
  // The orchestrator's policy, for the check that a cure fits the battery.
  behaviors::MissionPolicy policy;
  // A "mission.progress" event (and a snapshot) at most this often per mission
  // in cure, in mission time.
  double progress_interval_s = 5.0;
};

class OrchestratorMissionService final : public MissionService {
 public:
  // Loads the journal's missions and events. Fails when the options are not
  // valid (the site catalog, the policy).
  static behaviors::BehaviorResult<std::unique_ptr<OrchestratorMissionService>> create(
      orchestrator::Orchestrator& orchestrator, orchestrator::Journal& journal, OrchestratorServiceOptions options);
  ~OrchestratorMissionService() override;

  // The run loop: Orchestrator::update(now_s), then journals what changed.
  void step(double now_s);
  // Measured details the run loop adds to a mission (placement_error_m, bond,
  // cure statistics...): shown as the view's "result", journaled as a
  // "mission.result" event.
  ServiceReply setMissionResult(const std::string& mission_id, const nlohmann::json& result);

  ServiceReply submit(const nlohmann::json& request) override;
  ServiceReply list(const std::string& state_filter) override;
  ServiceReply get(const std::string& mission_id) override;
  ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) override;
  EventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) override;
  ServiceReply fleet() override;
  ServiceReply vehicle(const std::string& vehicle_id) override;
  ServiceReply health() override;

 private:
  struct Tracked {
    nlohmann::json request;
    double submitted_s = 0.0;
    bool live = false;  // run by this orchestrator (else: the journal's last view)
    nlohmann::json view;
    std::string outcome = "in_progress";
    bool started = false;
    double last_progress_s = -1e300;
    double last_progress_remaining = -1.0;
    nlohmann::json result;
    // GET's answer, serialised once per state of the service (version_).
    std::string cached_text;
    std::uint64_t cached_version = UINT64_MAX;
  };

  OrchestratorMissionService(orchestrator::Orchestrator& orchestrator, orchestrator::Journal& journal,
                             OrchestratorServiceOptions options);
  void load();
  nlohmann::json liveView(const std::string& id, Tracked& tracked) const;
  // Journals the pending transitions, `extra` events and the touched missions,
  // then publishes the events. False (and degraded) when the journal failed.
  bool flush(std::vector<orchestrator::JournalEvent> extra, const std::vector<std::string>& touched);
  std::string nextMissionId() const;

  orchestrator::Orchestrator& orchestrator_;
  orchestrator::Journal& journal_;
  OrchestratorServiceOptions options_;
  mutable std::mutex mutex_;
  double now_s_ = 0.0;
  std::vector<std::string> order_;  // submission order
  std::map<std::string, Tracked> missions_;
  std::vector<orchestrator::MissionTransitionEvent> pending_transitions_;
  void publish(MissionEvent event);  // after it is journaled

  std::deque<MissionEvent> events_;  // every event, in id order
  std::map<std::string, std::vector<std::size_t>> events_by_mission_;  // positions in events_
  std::string journal_error_;
  // Bumped by every step and every change: views cached under an older one are stale.
  std::uint64_t version_ = 0;
};

}  // namespace bondline::api
