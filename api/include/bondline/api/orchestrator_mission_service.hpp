#pragma once
// The MissionService the HTTP API serves over the orchestrator: it translates
// requests to the mission desk's typed calls (orchestrator/mission_desk.hpp,
// which runs the missions, keeps the event log and journals everything before
// anyone sees it) and the desk's records to the JSON views of docs/API.md. It
// reads each request with the mission's one reader, in the request's form,
// filling in the team the service is configured with.
//
// The desk presents with api::missionPresenter() (or none): a submission is
// answered with the view the desk journaled with it, not built twice.
//
// Thread-safe: the desk has its lock; GET answers come from a serialised view
// per mission, rebuilt only when the desk's version moved on.
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "bondline/api/api_status.hpp"
#include "bondline/api/mission_request.hpp"
#include "bondline/api/mission_service.hpp"
#include "bondline/orchestrator/mission_desk.hpp"

namespace bondline::api {

struct OrchestratorServiceOptions {
  MissionRequestContext requests;  // the named sites; the vehicles a request gets when it names none
  nlohmann::json world;            // GET /v1/world (world_view.hpp); null: 404
};

class OrchestratorMissionService final : public MissionService {
 public:
  // Fails when the site catalog is not valid.
  static Result<std::unique_ptr<OrchestratorMissionService>, ApiCode> create(orchestrator::MissionDesk& desk,
                                                                           OrchestratorServiceOptions options);

  ServiceReply submit(const nlohmann::json& request) override;
  ServiceReply list(const std::string& state_filter) override;
  ServiceReply get(const std::string& mission_id) override;
  ServiceReply command(const std::string& mission_id, const behaviors::MissionCommand& command) override;
  ServiceReply requeue(const std::string& mission_id, const std::string& new_id) override;
  EventPage events(const std::string& mission_id, std::uint64_t after_id, std::size_t limit) override;
  ServiceReply fleet() override;
  ServiceReply vehicle(const std::string& vehicle_id) override;
  ServiceReply health() override;
  ServiceReply world() override;
  ServiceReply sensors() override;

 private:
  OrchestratorMissionService(orchestrator::MissionDesk& desk, OrchestratorServiceOptions options);

  struct CachedView {
    std::uint64_t version = 0;
    std::string text;
  };
  orchestrator::MissionDesk& desk_;
  OrchestratorServiceOptions options_;
  std::mutex cache_mutex_;
  std::map<std::string, CachedView> cache_;
};

}  // namespace bondline::api
