// The mission API under load (docs/BENCHMARKS.md): serves /v1 on 127.0.0.1
// until SIGINT, for wrk to hit. Two backends:
//   --service fake     the in-memory fake of the tests (the HTTP layer alone)
//   --service journal  OrchestratorMissionService over the mission desk, a real
//                      Orchestrator and a journal in a temporary folder (no agents: missions
//                      wait in preflight), so POST pays for its fsyncs
// One mission "bench-1" exists before the server starts.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "bondline/api/http_server.hpp"
#include "bondline/api/mission_view.hpp"
#include "bondline/api/orchestrator_mission_service.hpp"
#include "bondline/orchestrator/journaling_vehicle_link.hpp"
#include "support/fake_mission_service.hpp"

namespace {

class SilentLink final : public bondline::VehicleLink {
 public:
  void send(const bondline::SkillGoal&) override {}
  bondline::LinkInbox poll() override { return {}; }
};

const nlohmann::json kRequest = {{"id", "bench-1"},     {"site", "pier-wall"},   {"force_n", 5.0},
                                 {"cure_s", 30.0},      {"worklife_s", 600.0},  {"sensor", "accelerometer"}};

}  // namespace

int main(int argc, char** argv) {
  bondline::api::ServerOptions options;
  options.port = 18080;
  options.max_connections = 1024;
  std::string service_kind = "fake";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--port") options.port = static_cast<std::uint16_t>(std::stoi(value));
    else if (flag == "--threads") options.threads = std::stoi(value);
    else if (flag == "--service") service_kind = value;
    else {
      std::cerr << "usage: bondline_api_bench_server [--port N] [--threads N] [--service fake|journal]\n";
      return 2;
    }
  }
  const auto ready = [&](std::uint16_t port) {
    std::cout << "pid " << ::getpid() << ": serving " << service_kind << " on 127.0.0.1:" << port << " with " << options.threads
              << " thread(s); GET /v1/missions/bench-1" << std::endl;
  };
  if (service_kind == "fake") {
    bondline::testing::FakeMissionService service;
    service.submit(kRequest);
    return bondline::api::runService(service, options, ready);
  }
  if (service_kind != "journal") {
    std::cerr << "--service: fake or journal\n";
    return 2;
  }
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("bondline-api-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  int status = 2;
  {
    auto journal = bondline::orchestrator::Journal::open((folder / "journal.db").string());
    if (!journal) {
      std::cerr << journal.message() << "\n";
      return 2;
    }
    SilentLink silent;
    bondline::orchestrator::JournalingVehicleLink link(silent, *journal.value());
    bondline::orchestrator::Orchestrator orchestrator(link, bondline::behaviors::MissionPolicy{}, 1);
    bondline::orchestrator::MissionDeskOptions desk_options;
    desk_options.presenter = &bondline::api::missionPresenter();
    auto desk = bondline::orchestrator::MissionDesk::create(orchestrator, *journal.value(), desk_options);
    if (!desk) {
      std::cerr << desk.message() << "\n";
      return 2;
    }
    bondline::api::OrchestratorServiceOptions service_options;
    service_options.requests = {bondline::SiteCatalog({{"pier-wall", {6.0, 0.0, 3.0}, {-1.0, 0.0, 0.0}, ""}}), "sprayer",
                                "manipulator", {}, {}, std::nullopt};
    auto service = bondline::api::OrchestratorMissionService::create(*desk.value(), service_options);
    if (!service) {
      std::cerr << service.message() << "\n";
      return 2;
    }
    service.value()->submit(kRequest);
    status = bondline::api::runService(*service.value(), options, ready);
  }
  std::filesystem::remove_all(folder);
  return status;
}
