# The scenario: the world, the vehicles with their agents' parameters and
# tasks, the missions and sites, loaded from YAML and validated as a whole.
add_library(bondline_scenario
  scenario/src/scenario_parameters.cpp
  scenario/src/scenario_missions.cpp)
target_include_directories(bondline_scenario PUBLIC scenario/include PRIVATE scenario/src)
target_link_libraries(bondline_scenario PUBLIC bondline_core bondline_agents bondline_behaviors PRIVATE yaml-cpp bondline_warnings)

add_library(bondline_runner
  runner/src/scenario_run.cpp
  runner/src/telemetry_writer.cpp
  runner/src/plot_writer.cpp
  runner/src/contact_statistics.cpp
  runner/src/detection_statistics.cpp
  runner/src/scenario_sweep.cpp
  runner/src/scripted_goals.cpp
  runner/src/run_loop.cpp
  runner/src/run_report_json.cpp
  runner/src/run_index.cpp
  runner/src/mission_run.cpp
  runner/src/simulated_fleet.cpp
  runner/src/mission_measurement.cpp
  runner/src/sensor_truth_recorder.cpp
  runner/src/envelope_trials.cpp
  runner/src/envelope_study.cpp
  runner/src/envelope_outputs.cpp)
target_include_directories(bondline_runner PUBLIC runner/include PRIVATE runner/src)
target_link_libraries(bondline_runner
  PUBLIC bondline_core bondline_scenario
  PRIVATE bondline_sim bondline_agents bondline_bus bondline_orchestrator bondline_behaviors bondline_image_io
  nlohmann_json::nlohmann_json bondline_warnings)

# PNG read/write on libpng (detect, the runner's saved frame, the tests).
add_library(bondline_image_io image_io/src/png_file.cpp)
target_include_directories(bondline_image_io PUBLIC image_io/include)
target_link_libraries(bondline_image_io PUBLIC bondline_core PRIVATE PNG::PNG bondline_warnings)

add_library(bondline_embedded_configs STATIC)
bondline_embed_files(bondline_embedded_configs NAMESPACE bondline::embedded
  FILES fly=${PROJECT_SOURCE_DIR}/configs/scenarios/fly.yaml
        contact_wall=${PROJECT_SOURCE_DIR}/configs/scenarios/contact_wall.yaml
        contact_incline68=${PROJECT_SOURCE_DIR}/configs/scenarios/contact_incline68.yaml
        beta_sweep=${PROJECT_SOURCE_DIR}/configs/scenarios/beta_sweep.yaml
        stiffness_sweep=${PROJECT_SOURCE_DIR}/configs/scenarios/stiffness_sweep.yaml
        bridge_mission=${PROJECT_SOURCE_DIR}/configs/scenarios/bridge_mission.yaml
        bridge_mission_incline=${PROJECT_SOURCE_DIR}/configs/scenarios/bridge_mission_incline.yaml
        spray_detect=${PROJECT_SOURCE_DIR}/configs/scenarios/spray_detect.yaml)

add_subdirectory(service)

# CLI11 is included here only: it costs seconds per translation unit.
add_executable(bondline bondline/main.cpp bondline/plan_command.cpp bondline/detect_command.cpp
  bondline/sweep_command.cpp
  bondline/detect_frames.cpp bondline/detect_sequence.cpp bondline/camera_intrinsics_file.cpp)
target_link_libraries(bondline PRIVATE bondline_runner bondline_core bondline_embedded_configs bondline_planning
  bondline_agents bondline_sim
  nlohmann_json::nlohmann_json CLI11::CLI11 bondline_warnings)
# detect_command.cpp reads PNG files with bondline_image_io (libpng): OpenCV's
# image codecs would bring ~140 shared libraries and a 0.3 s start.
target_link_libraries(bondline PRIVATE bondline_perception bondline_image_io)
set_target_properties(bondline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The mission API's HTTP client (issue 7).
target_sources(bondline PRIVATE bondline/mission_command.cpp)
target_link_libraries(bondline PRIVATE bondline_api)
# `bondline serve` (issue 7).
target_sources(bondline PRIVATE bondline/serve_command.cpp)
target_link_libraries(bondline PRIVATE bondline_service)
# `bondline sim`: world and agents only, on a DDS domain (issue 7).
target_sources(bondline PRIVATE bondline/sim_command.cpp)
target_link_libraries(bondline PRIVATE bondline_bus)
