# `bondline serve` (issue 7): the orchestrator, its journal and the HTTP mission
# API over an embedded simulated fleet or external agents. No Beast here: the
# HTTP server is behind api/http_server.hpp.
add_library(bondline_service
  src/serve_session.cpp
  src/serve_run.cpp
  src/mission_clock.cpp
  src/mission_clock_link.cpp
  src/fleet_gate.cpp
  src/mission_results.cpp
  src/result_posting.cpp
  src/truth_record_results.cpp
  src/service_metrics.cpp)
target_include_directories(bondline_service PUBLIC include PRIVATE src)
target_link_libraries(bondline_service
  PUBLIC bondline_core bondline_scenario bondline_api bondline_mission_desk nlohmann_json::nlohmann_json
  PRIVATE bondline_runner bondline_orchestrator bondline_bus bondline_behaviors bondline_journal bondline_warnings)
