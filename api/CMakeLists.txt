# The HTTP mission API (issue 7). Boost.Beast is included by http_server.cpp
# and http_client.cpp only; everything else sees the small headers in include/.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_library(bondline_api
  src/mission_request.cpp
  src/mission_view.cpp
  src/router.cpp
  src/request_framing.cpp
  src/connection_ledger.cpp
  src/server_sent_event_parser.cpp
  src/orchestrator_mission_service.cpp
  src/http_server.cpp
  src/http_client.cpp)
bondline_embed_files(bondline_api NAMESPACE bondline::api::embedded
  FILES openapi=${PROJECT_SOURCE_DIR}/docs/openapi.json)
target_include_directories(bondline_api PUBLIC include PRIVATE src)
target_link_libraries(bondline_api
  PUBLIC bondline_core bondline_behaviors bondline_orchestrator bondline_journal bondline_mission_desk
  nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Threads::Threads bondline_warnings)
