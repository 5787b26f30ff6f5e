#include "result_posting.hpp"

#include <utility>

#include "bondline/core/logging.hpp"

namespace bondline::service {

bool postMissionResult(orchestrator::MissionDesk& desk, const std::string& mission_id, nlohmann::json result) {
  const auto recorded = desk.setResult(mission_id, std::move(result));
  if (!recorded.ok()) {
    logging::logger(logging::Component::service)
        .warn("the result was not recorded: " + recorded.message(), {mission_id, {}});
    return false;
  }
  return true;
}

}  // namespace bondline::service
