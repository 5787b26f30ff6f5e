# Hierarchical state machines (issue 6): the engine and the sensor-mount
# mission. Core and nlohmann_json only: no bus, no agents, no clock.
add_library(bondline_behaviors
  src/state_machine.cpp
  src/state_machine_snapshot.cpp
  src/json_fields.cpp
  src/mission_policy.cpp
  src/mission_state.cpp
  src/mission_report.cpp
  src/mission_context_json.cpp
  src/mission_machine_table.cpp
  src/mission_machine_steps.cpp
  src/mission_machine_messages.cpp
  src/sensor_mount_mission.cpp)
target_include_directories(bondline_behaviors PUBLIC include)
target_link_libraries(bondline_behaviors
  PUBLIC bondline_core nlohmann_json::nlohmann_json
  PRIVATE bondline_warnings)
