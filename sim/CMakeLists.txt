add_library(bondline_sim
  src/contact_model.cpp
  src/motor_model.cpp
  src/wind_field.cpp
  src/battery_model.cpp
  src/simulated_vehicle.cpp
  src/world.cpp
  src/vehicle_copy.cpp
  src/scene_raycaster.cpp
  src/paint_map.cpp
  src/spray_nozzle.cpp
  src/rgbd_renderer.cpp
  src/vehicle_payloads.cpp
  src/bond_monitor.cpp
  src/vehicle_bond.cpp
  src/vehicle_tool.cpp)
target_include_directories(bondline_sim PUBLIC include PRIVATE src)
target_link_libraries(bondline_sim PUBLIC bondline_core PRIVATE PkgConfig::ODE bondline_warnings)
