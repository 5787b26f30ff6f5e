# The HTTP mission API (issue 7). Boost.Beast is included by http_server.cpp,
# http_client.cpp and request_reader.cpp (the parser alone, no Asio I/O) only;
# everything else sees the small headers in include/.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_library(bondline_api
  src/mission_request.cpp
  src/mission_view.cpp
  src/router.cpp
  src/stream_tickets.cpp
  src/request_framing.cpp
  src/request_reader.cpp
  src/connection_ledger.cpp
  src/server_sent_event_parser.cpp
  src/orchestrator_mission_service.cpp
  src/http_server.cpp
  src/http_client.cpp
  src/metrics_registry.cpp
  src/world_view.cpp
  src/dashboard_route.cpp)
bondline_embed_files(bondline_api NAMESPACE bondline::api::embedded
  FILES openapi=${PROJECT_SOURCE_DIR}/docs/openapi.json)
# The dashboard at `/` (issue 17): its own files and Debian's Chart.js
# (libjs-chart.js), embedded at build time so the page needs no network.
find_file(BONDLINE_CHART_JS chart.min.js PATHS /usr/share/javascript/chart.js NO_DEFAULT_PATH)
if(NOT BONDLINE_CHART_JS)
  message(FATAL_ERROR "chart.min.js not found in /usr/share/javascript/chart.js: install Debian's libjs-chart.js "
                      "(scripts/setup.sh)")
endif()
file(STRINGS ${BONDLINE_CHART_JS} chart_js_banner LIMIT_COUNT 3 REGEX "Chart.js v[0-9]")
if(NOT chart_js_banner MATCHES "Chart.js v([3-9])\\.")
  message(FATAL_ERROR "${BONDLINE_CHART_JS}: the dashboard needs Chart.js 3 or later, found '${chart_js_banner}'")
endif()
bondline_embed_web_assets(bondline_api NAMESPACE bondline::api::dashboard
  FILES index.html=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html
        dashboard.css=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.css
        dashboard.js=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard.js
        bridge_views.js=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/bridge_views.js
        mission_charts.js=${CMAKE_CURRENT_SOURCE_DIR}/dashboard/mission_charts.js
        chart.min.js=${BONDLINE_CHART_JS})
target_include_directories(bondline_api PUBLIC include PRIVATE src)
target_link_libraries(bondline_api
  PUBLIC bondline_core bondline_behaviors bondline_orchestrator bondline_journal bondline_mission_desk
  nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Threads::Threads bondline_warnings)
