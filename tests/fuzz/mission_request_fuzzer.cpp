// libFuzzer harness: a POST /v1/missions body -> the mission checks, with the
// context `bondline serve` gives them (api/mission_request.hpp over the
// bridge_mission scenario: its sites, vehicles, sensor catalog and the world's
// checks, as apps/service's missionRequests builds it). The bytes are parsed
// as the router does (nlohmann, no exceptions); a body that is not JSON is
// dropped early, so the fuzzer spends its time on the checks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "bondline/api/mission_request.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

namespace {

using namespace bondline;

struct Service {
  ScenarioParameters scenario;
  api::MissionRequestContext context;
};

Service makeService() {
  Service service{loadScenarioFile(BONDLINE_SOURCE_DIR "/configs/scenarios/bridge_mission.yaml"), {}};
  const ScenarioParameters& scenario = service.scenario;
  service.context = api::MissionRequestContext{SiteCatalog(scenario.sites), {}, {}, {}, {}, scenario.sensors};
  service.context.world_issues = [&scenario](const MissionSpec& spec) {
    return missionWorldIssues(spec, scenario.world, scenario.vehicles, &scenario.sensors);
  };
  for (const VehicleSetup& setup : scenario.vehicles) {
    service.context.vehicle_types[setup.vehicle.id] = setup.vehicle.type;
    std::string& default_id = setup.vehicle.type == VehicleType::sprayer ? service.context.default_sprayer_id
                                                                         : service.context.default_manipulator_id;
    default_id = setup.vehicle.id;
  }
  return service;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Service service = makeService();
  const nlohmann::json body = nlohmann::json::parse(data, data + size, nullptr, false);
  if (body.is_discarded()) return 0;
  const api::ParsedMissionRequest parsed = api::readMissionRequest(body, service.context);
  if (parsed.errors.empty()) {
    // What the service stores and shows back must serialise (no NaN, valid UTF-8).
    const nlohmann::json shown = api::missionRequestJson(parsed.spec, parsed.site_name);
    (void)shown.dump();
  } else {
    for (const FieldIssue& issue : parsed.errors) {
      if (issue.reason.empty()) std::abort();  // every refusal says why
    }
  }
  std::string reason;
  std::string new_id;
  (void)api::parseEmptyCommand(body);
  (void)api::parseAbortCommand(body, reason);
  (void)api::parseRequeueCommand(body, new_id);
  return 0;
}
