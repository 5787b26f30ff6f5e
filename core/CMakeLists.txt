add_library(bondline_core
  src/frames.cpp
  src/random.cpp
  src/parameter_reader.cpp
  src/closest_name.cpp
  src/field_issue.cpp
  src/vehicle_parameters.cpp
  src/world_parameters.cpp
  src/clock.cpp
  src/tick_stopwatch.cpp
  src/arm_kinematics.cpp
  src/mission_messages.cpp
  src/mission_spec.cpp
  src/field_reader.cpp
  src/site_catalog.cpp
  src/sensor_catalog.cpp
  src/sensor_catalog_loader.cpp
  src/text_rules.cpp
  src/camera_parameters.cpp
  src/duration_histogram.cpp
  src/logging.cpp)
target_include_directories(bondline_core PUBLIC include)
target_link_libraries(bondline_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp spdlog::spdlog bondline_warnings)
