add_library(bondline_orchestrator
  src/fleet_registry.cpp
  src/orchestrator.cpp
  src/bus_vehicle_link.cpp)
target_include_directories(bondline_orchestrator PUBLIC include)
target_link_libraries(bondline_orchestrator PUBLIC bondline_core bondline_behaviors PRIVATE bondline_bus bondline_warnings)
