include(GoogleTest)
find_package(SQLite3 REQUIRED)

# Every test's way to start a child process and to get a scratch directory.
add_library(bondline_test_support STATIC support/child_process.cpp support/scratch_directory.cpp)
target_include_directories(bondline_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bondline_test_support PUBLIC GTest::gtest PRIVATE bondline_warnings)
# The reference Prometheus parser (support/parse_metrics.py) runs on Debian's
# python3, where python3-prometheus-client installs (not a python3 that may
# come first on PATH, such as a pyenv shim).
find_program(BONDLINE_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

# The tests mirror the source tree; one executable per layer or library keeps
# link times short and failures easy to place (tests/README.md has the map).
# LABELS and TIMEOUT (s, default 600) go to every test the executable holds.
function(bondline_test name)
  cmake_parse_arguments(TEST "" "TIMEOUT" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  if(NOT TEST_TIMEOUT)
    set(TEST_TIMEOUT 600)
  endif()
  add_executable(${name} ${TEST_SOURCES})
  target_link_libraries(${name} PRIVATE ${TEST_LIBRARIES} bondline_test_support GTest::gtest_main GTest::gmock
                                        bondline_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               BONDLINE_BINARY="$<TARGET_FILE:bondline>")
  if(TEST_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${TEST_TIMEOUT} LABELS "${TEST_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${TEST_TIMEOUT})
  endif()
endfunction()

# core/
bondline_test(core_tests
  SOURCES core/arm_kinematics_test.cpp core/frames_test.cpp core/random_test.cpp core/clock_test.cpp core/tick_stopwatch_test.cpp
          core/mission_spec_test.cpp core/result_test.cpp core/logging_test.cpp core/text_rules_test.cpp
          core/sensor_catalog_test.cpp
  LIBRARIES bondline_core nlohmann_json::nlohmann_json)
# sim/
bondline_test(sim_tests
  SOURCES sim/motor_model_test.cpp sim/contact_model_test.cpp sim/world_test.cpp sim/battery_model_test.cpp
          sim/scene_raycaster_test.cpp sim/paint_map_test.cpp sim/spray_nozzle_test.cpp sim/rgbd_renderer_test.cpp
          sim/sensing_world_test.cpp sim/bond_monitor_test.cpp sim/wind_field_test.cpp sim/vehicle_sensors_test.cpp
  LIBRARIES bondline_sim bondline_scenario)
# agents/control, agents/contact, agents/flight: one loop at a time, no world.
bondline_test(agents_tests
  SOURCES agents/control/rate_controller_test.cpp agents/control/attitude_controller_test.cpp
          agents/control/position_controller_test.cpp agents/control/control_allocator_test.cpp
          agents/control/joint_servo_controller_test.cpp agents/control/beta_split_test.cpp
          agents/control/force_measurement_chain_test.cpp agents/control/impedance_filter_test.cpp
          agents/control/stiffness_adaptation_test.cpp agents/control/thrust_attitude_mapping_test.cpp
          agents/control/control_status_test.cpp
          agents/contact/contact_controller_test.cpp agents/contact/surface_stiffness_estimator_test.cpp
          agents/contact/reachable_force_test.cpp
          agents/flight/straight_segment_test.cpp
  LIBRARIES bondline_agents)
# agents/planning
bondline_test(planning_tests
  SOURCES agents/planning/cubic_spline_path_test.cpp agents/planning/stage_lp_test.cpp agents/planning/toppra_test.cpp
          agents/planning/step_interpolation_test.cpp agents/planning/trajectory_sampler_test.cpp
          agents/planning/dof_roles_test.cpp
  LIBRARIES bondline_planning nlohmann_json::nlohmann_json)
# agents/perception (blob_perception_test renders its frames with the simulated camera).
bondline_test(perception_tests
  SOURCES support/synthetic_rgbd_frame.cpp support/painted_bridge_scene.cpp
          agents/perception/approximate_time_synchronizer_test.cpp agents/perception/blob_detector_test.cpp
          agents/perception/blob_3d_test.cpp agents/perception/pose_tracker_test.cpp
          agents/perception/blob_kalman_filter_test.cpp agents/perception/world_transform_test.cpp
          agents/perception/blob_world_estimator_test.cpp agents/perception/blob_pipeline_test.cpp
          agents/perception/perception_parameters_test.cpp agents/perception/blob_perception_test.cpp
          agents/perception/off_tick_perception_test.cpp
  LIBRARIES bondline_perception bondline_agents bondline_sim nlohmann_json::nlohmann_json)
# agents/skills (issue 13): the agent, the executor, the goal sequence and every
# skill on a mock VehicleHardware: no world, no ODE (only bondline_agents).
bondline_test(skills_tests
  SOURCES support/mock_vehicle_hardware.cpp support/mock_vehicle_hardware_test.cpp agents/skills/flight_skills_test.cpp agents/skills/spray_skill_test.cpp
          agents/skills/survey_skill_test.cpp agents/skills/approach_skill_test.cpp
          agents/skills/contact_skills_test.cpp agents/skills/bond_verdict_test.cpp agents/skills/skill_executor_test.cpp
          agents/skills/skill_patience_test.cpp
          agents/skills/skill_agent_test.cpp agents/skills/goal_sequence_test.cpp support/synthetic_rgbd_frame.cpp
  LIBRARIES bondline_agents bondline_scenario)
# The agents in closed loop on the ODE world: the flight control stack, the
# model-in-the-loop planner and the skill agent flying simulated vehicles.
bondline_test(flight_tests
  SOURCES agents/control/closed_loop_flight_test.cpp agents/control/arm_load_model_world_test.cpp
          agents/planning/model_in_the_loop_test.cpp
          agents/skills/skill_agent_world_test.cpp
  LIBRARIES bondline_agents bondline_sim bondline_scenario)
# bus/ (issue 6): the peer is a second process the two-process tests start.
add_executable(bus_peer bus/bus_peer.cpp)
target_link_libraries(bus_peer PRIVATE bondline_bus bondline_core bondline_warnings)
bondline_test(bus_tests
  SOURCES bus/bus_configuration_test.cpp bus/bus_round_trip_test.cpp bus/vehicle_health_monitor_test.cpp
          bus/bus_two_process_test.cpp bus/bus_vehicle_link_test.cpp
  LIBRARIES bondline_bus)
target_compile_definitions(bus_tests PRIVATE BONDLINE_BUS_PEER="$<TARGET_FILE:bus_peer>")
add_dependencies(bus_tests bus_peer)
# behaviors/
bondline_test(behaviors_tests
  SOURCES behaviors/state_machine_test.cpp behaviors/state_machine_history_timer_test.cpp behaviors/state_machine_snapshot_test.cpp
          behaviors/mission_test_support.cpp behaviors/sensor_mount_mission_test.cpp
          behaviors/mission_pause_abort_test.cpp behaviors/mission_cure_test.cpp behaviors/mission_policy_test.cpp
          behaviors/mission_state_test.cpp behaviors/mission_bond_verdict_test.cpp
  LIBRARIES bondline_behaviors nlohmann_json::nlohmann_json)
# orchestrator/ (issue 13): the mission desk (the typed mission service over a
# real orchestrator and journal, without HTTP) and the SQLite journal.
bondline_test(orchestrator_tests
  SOURCES support/scripted_vehicle_link.cpp support/desk_rig.cpp orchestrator/mission_desk_test.cpp orchestrator/journal_test.cpp
          orchestrator/journal_group_commit_test.cpp orchestrator/fleet_registry_test.cpp
  LIBRARIES bondline_mission_desk bondline_journal bondline_orchestrator SQLite::SQLite3 nlohmann_json::nlohmann_json)
# api/ (issue 7): HTTP API on real loopback sockets against the in-memory fake,
# and the service over a real orchestrator and journal.
bondline_test(api_tests
  SOURCES support/fake_mission_service.cpp support/api_test_support.cpp support/scripted_vehicle_link.cpp
          support/desk_rig.cpp api/mission_request_test.cpp api/router_commands_test.cpp api/api_routes_test.cpp api/api_events_test.cpp api/api_limits_test.cpp
          api/api_dashboard_test.cpp
          api/orchestrator_mission_service_test.cpp api/metrics_registry_test.cpp support/metrics_parser.cpp
          api/api_framing_test.cpp api/api_stream_tickets_test.cpp api/api_validation_test.cpp api/api_sharing_test.cpp api/api_refusals_test.cpp
  LIBRARIES bondline_api bondline_scenario bondline_journal bondline_orchestrator SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_compile_definitions(api_tests PRIVATE BONDLINE_SYSTEM_PYTHON3="${BONDLINE_SYSTEM_PYTHON3}")
# apps/scenario
bondline_test(scenario_tests
  SOURCES apps/scenario/scenario_parameters_test.cpp apps/scenario/sensing_parameters_test.cpp
          apps/scenario/mission_reader_test.cpp apps/scenario/sensor_catalog_scenario_test.cpp
  LIBRARIES bondline_scenario nlohmann_json::nlohmann_json)
# apps/runner: whole scenarios in one process (world, agents, orchestrator).
bondline_test(runner_tests
  SOURCES apps/runner/scenario_run_test.cpp apps/runner/contact_scenario_test.cpp apps/runner/mission_run_test.cpp
          apps/runner/moving_mean_statistics_test.cpp apps/runner/run_index_test.cpp
          apps/runner/spray_detect_scenario_test.cpp apps/runner/envelope_study_test.cpp
          apps/runner/telemetry_writer_test.cpp apps/runner/plot_writer_test.cpp support/mock_vehicle_hardware.cpp
  LIBRARIES bondline_runner bondline_image_io bondline_agents bondline_sim nlohmann_json::nlohmann_json)
# The telemetry and plot writers are the runner's own (apps/runner/src), tested directly.
target_include_directories(runner_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/runner/src)
# The shipped scenarios whole (issue 18): both missions with their 300 s
# cures, the contact scenarios' 120 s holds over ten seeds. About 60 s of CPU
# in all on one core (docs/BENCHMARKS.md, "Tests at the goals"); label
# full_scenario, so `ctest -L full_scenario` runs them alone and `-LE` leaves them out.
bondline_test(full_scenario_tests
  SOURCES apps/runner/full_scenario_test.cpp
  LIBRARIES bondline_runner
  LABELS full_scenario
  TIMEOUT 300)
# apps/image_io: PNG files.
bondline_test(image_io_tests
  SOURCES apps/image_io/png_file_test.cpp
  LIBRARIES bondline_image_io)
# apps/service (issue 7): `bondline serve`'s pieces and the embedded session
# in-process, and over an external fleet in another process.
bondline_test(service_tests
  SOURCES apps/service/mission_clock_test.cpp apps/service/mission_clock_link_test.cpp apps/service/fleet_gate_test.cpp
          apps/service/serve_session_test.cpp apps/service/external_agents_test.cpp
          support/fake_mission_service.cpp
  LIBRARIES bondline_service bondline_api bondline_orchestrator bondline_bus nlohmann_json::nlohmann_json)
# The other process of the external-agents tests (a stand-in for `bondline sim`).
add_executable(fleet_peer apps/service/fleet_peer.cpp)
target_link_libraries(fleet_peer PRIVATE bondline_runner bondline_bus bondline_core bondline_warnings)
target_compile_definitions(fleet_peer PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(service_tests PRIVATE BONDLINE_FLEET_PEER="$<TARGET_FILE:fleet_peer>")
add_dependencies(service_tests fleet_peer bondline)
# End to end (issue 7): bondline serve and bondline sim as real processes on
# loopback sockets and a private DDS domain; the tests drive them over HTTP.
target_sources(service_tests PRIVATE apps/service/service_test_support.cpp
  apps/service/sim_process_test.cpp apps/service/serve_embedded_test.cpp apps/service/serve_restart_test.cpp
  apps/service/serve_external_agents_test.cpp apps/service/serve_kill_burst_test.cpp apps/service/serve_idle_test.cpp
  apps/service/serve_patience_test.cpp apps/service/serve_sim_restart_test.cpp)
# GET /metrics of a real serve, read by the reference Prometheus parser (issue 17).
target_sources(service_tests PRIVATE apps/service/serve_metrics_test.cpp support/metrics_parser.cpp
  support/api_test_support.cpp)
target_compile_definitions(service_tests PRIVATE BONDLINE_SYSTEM_PYTHON3="${BONDLINE_SYSTEM_PYTHON3}")
# apps/bondline: the bondline executable as a user runs it (run, config, arm,
# plan, detect, mission, serve), against files, a fake API server, a real port.
bondline_test(cli_tests
  SOURCES apps/bondline/cli_test.cpp apps/bondline/plan_command_test.cpp apps/bondline/detect_command_test.cpp
          apps/bondline/detect_sequence_test.cpp
          apps/bondline/mission_cli_test.cpp apps/bondline/serve_cli_test.cpp apps/bondline/log_flags_test.cpp
          support/synthetic_rgbd_frame.cpp support/painted_bridge_scene.cpp
          support/fake_mission_service.cpp support/api_test_support.cpp
  LIBRARIES bondline_api bondline_perception bondline_sim bondline_image_io nlohmann_json::nlohmann_json)
add_dependencies(cli_tests bondline)
# The dashboard in a real browser (issue 17): `bondline serve` driven through
# its page by Debian's headless Chromium (chromium, chromium-driver and
# python3-selenium, installed by scripts/setup.sh). Debian's own python3: the
# Selenium package is installed for it, not for another python3 on the PATH.
find_program(BONDLINE_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BONDLINE_SYSTEM_PYTHON)
  set(BONDLINE_SYSTEM_PYTHON /usr/bin/python3)  # the test then fails, saying what is missing
endif()
add_test(NAME DashboardBrowser.MissionsSubmittedPausedResumedCompletedAndAbortedThroughThePage
  COMMAND ${BONDLINE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/api/dashboard_browser_test.py
          --bondline $<TARGET_FILE:bondline> --source-dir ${PROJECT_SOURCE_DIR})
set_tests_properties(DashboardBrowser.MissionsSubmittedPausedResumedCompletedAndAbortedThroughThePage PROPERTIES TIMEOUT 300)
