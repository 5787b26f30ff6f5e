add_library(bondline_orchestrator
  src/fleet_registry.cpp
  src/orchestrator.cpp)
target_include_directories(bondline_orchestrator PUBLIC include)
target_link_libraries(bondline_orchestrator PUBLIC bondline_core bondline_behaviors PRIVATE bondline_warnings)

# The service's durable journal (issue 7): SQLite, WAL, synchronous=FULL.
find_package(SQLite3 REQUIRED)
add_library(bondline_journal
  src/journal_file.cpp
  src/journal.cpp
  src/journaling_vehicle_link.cpp
  src/journal_reconciliation.cpp)
target_include_directories(bondline_journal PUBLIC include)
target_link_libraries(bondline_journal PUBLIC bondline_core bondline_behaviors nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 bondline_warnings)

# The mission service without HTTP (issue 13): typed missions and commands over
# the orchestrator, the event log, the journal's write-ahead order, the fleet checks.
add_library(bondline_mission_desk src/mission_desk.cpp src/journal_resume.cpp)
target_include_directories(bondline_mission_desk PUBLIC include)
target_link_libraries(bondline_mission_desk
  PUBLIC bondline_core bondline_behaviors bondline_orchestrator bondline_journal nlohmann_json::nlohmann_json
  PRIVATE bondline_warnings)
