include(GoogleTest)

# One executable per layer keeps link times short and failures easy to place.
function(bondline_test name)
  cmake_parse_arguments(TEST "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${TEST_SOURCES})
  target_link_libraries(${name} PRIVATE ${TEST_LIBRARIES} GTest::gtest_main GTest::gmock bondline_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               BONDLINE_BINARY="$<TARGET_FILE:bondline>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

bondline_test(core_tests
  SOURCES core/arm_kinematics_test.cpp core/frames_test.cpp core/random_test.cpp core/clock_test.cpp
          core/mission_spec_test.cpp core/result_test.cpp
  LIBRARIES bondline_core nlohmann_json::nlohmann_json)
bondline_test(scenario_tests
  SOURCES apps/scenario/scenario_parameters_test.cpp apps/scenario/sensing_parameters_test.cpp
          apps/scenario/mission_reader_test.cpp
  LIBRARIES bondline_scenario nlohmann_json::nlohmann_json)
bondline_test(sim_tests
  SOURCES sim/motor_model_test.cpp sim/contact_model_test.cpp sim/world_test.cpp sim/battery_model_test.cpp
          sim/scene_raycaster_test.cpp sim/paint_map_test.cpp sim/spray_nozzle_test.cpp sim/rgbd_renderer_test.cpp
          sim/sensing_world_test.cpp sim/bond_monitor_test.cpp
  LIBRARIES bondline_sim bondline_scenario)
bondline_test(agents_tests
  SOURCES agents/rate_controller_test.cpp agents/attitude_controller_test.cpp agents/position_controller_test.cpp
          agents/control_allocator_test.cpp agents/straight_segment_test.cpp agents/joint_servo_controller_test.cpp agents/beta_split_test.cpp
          agents/force_measurement_chain_test.cpp agents/impedance_filter_test.cpp agents/stiffness_adaptation_test.cpp
  LIBRARIES bondline_agents)
bondline_test(flight_tests
  SOURCES apps/closed_loop_flight_test.cpp apps/scenario_run_test.cpp apps/cli_test.cpp apps/contact_scenario_test.cpp
          apps/model_in_the_loop_test.cpp apps/skill_agent_test.cpp apps/mission_run_test.cpp apps/spray_detect_scenario_test.cpp
  LIBRARIES bondline_runner bondline_sim bondline_agents bondline_image_io nlohmann_json::nlohmann_json)
bondline_test(planning_tests
  SOURCES planning/cubic_spline_path_test.cpp planning/stage_lp_test.cpp planning/toppra_test.cpp
          planning/step_interpolation_test.cpp planning/trajectory_sampler_test.cpp planning/dof_roles_test.cpp
          planning/plan_command_test.cpp
  LIBRARIES bondline_planning nlohmann_json::nlohmann_json)
# The CLI tests run the bondline executable.
add_dependencies(planning_tests bondline)
# Bus (issue 6): the peer is a second process the two-process tests start.
add_executable(bus_peer bus/bus_peer.cpp)
target_link_libraries(bus_peer PRIVATE bondline_bus bondline_core bondline_warnings)
bondline_test(bus_tests
  SOURCES bus/bus_configuration_test.cpp bus/bus_round_trip_test.cpp bus/vehicle_health_monitor_test.cpp
          bus/bus_two_process_test.cpp
  LIBRARIES bondline_bus)
target_compile_definitions(bus_tests PRIVATE BONDLINE_BUS_PEER="$<TARGET_FILE:bus_peer>")
add_dependencies(bus_tests bus_peer)
bondline_test(behaviors_tests
  SOURCES behaviors/state_machine_test.cpp behaviors/state_machine_history_timer_test.cpp behaviors/state_machine_snapshot_test.cpp
          behaviors/mission_test_support.cpp behaviors/sensor_mount_mission_test.cpp
          behaviors/mission_pause_abort_test.cpp behaviors/mission_cure_test.cpp behaviors/mission_policy_test.cpp
          behaviors/mission_state_test.cpp
  LIBRARIES bondline_behaviors nlohmann_json::nlohmann_json)
bondline_test(perception_tests
  SOURCES support/synthetic_rgbd_frame.cpp perception/approximate_time_synchronizer_test.cpp
          perception/blob_detector_test.cpp perception/blob_3d_test.cpp perception/pose_tracker_test.cpp
          perception/blob_kalman_filter_test.cpp perception/world_transform_test.cpp
          perception/blob_world_estimator_test.cpp perception/blob_pipeline_test.cpp
          perception/perception_parameters_test.cpp perception/detect_command_test.cpp
          support/painted_bridge_scene.cpp perception/blob_perception_test.cpp
  LIBRARIES bondline_perception bondline_sim bondline_image_io nlohmann_json::nlohmann_json)
# The CLI tests run the bondline executable.
add_dependencies(perception_tests bondline)
# PNG files (apps/image_io).
bondline_test(image_io_tests
  SOURCES image_io/png_file_test.cpp
  LIBRARIES bondline_image_io)
# The service (issue 7): HTTP API on real loopback sockets against the in-memory
# fake, the journal, the service over a real orchestrator, the mission CLI.
find_package(SQLite3 REQUIRED)
bondline_test(api_tests
  SOURCES support/fake_mission_service.cpp api/api_test_support.cpp support/scripted_vehicle_link.cpp
          api/mission_request_test.cpp api/router_commands_test.cpp api/api_routes_test.cpp api/api_events_test.cpp api/api_limits_test.cpp
          api/journal_test.cpp api/orchestrator_mission_service_test.cpp api/mission_cli_test.cpp
  LIBRARIES bondline_api bondline_journal bondline_orchestrator SQLite::SQLite3 nlohmann_json::nlohmann_json)
add_dependencies(api_tests bondline)
# The mission desk (issue 13): the typed mission service over a real
# orchestrator and journal, without HTTP.
bondline_test(orchestrator_tests
  SOURCES support/scripted_vehicle_link.cpp orchestrator/mission_desk_test.cpp
  LIBRARIES bondline_mission_desk bondline_journal bondline_orchestrator SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_sources(agents_tests PRIVATE agents/contact_controller_test.cpp agents/surface_stiffness_estimator_test.cpp)
# `bondline serve` (issue 7): its pieces and the embedded session in-process.
bondline_test(service_tests
  SOURCES service/mission_clock_test.cpp service/mission_clock_link_test.cpp service/fleet_gate_test.cpp
          service/serve_session_test.cpp service/external_agents_test.cpp service/serve_cli_test.cpp
          support/fake_mission_service.cpp
  LIBRARIES bondline_service bondline_api bondline_orchestrator bondline_bus nlohmann_json::nlohmann_json)
# The other process of the external-agents tests (a stand-in for `bondline sim`).
add_executable(fleet_peer service/fleet_peer.cpp)
target_link_libraries(fleet_peer PRIVATE bondline_runner bondline_bus bondline_core bondline_warnings)
target_compile_definitions(fleet_peer PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(service_tests PRIVATE BONDLINE_FLEET_PEER="$<TARGET_FILE:fleet_peer>")
add_dependencies(service_tests fleet_peer bondline)
# End to end (issue 7): bondline serve and bondline sim as real processes on
# loopback sockets and a private DDS domain; the tests drive them over HTTP.
target_sources(service_tests PRIVATE service/bondline_process.cpp service/service_test_support.cpp
  service/sim_process_test.cpp service/serve_embedded_test.cpp service/serve_restart_test.cpp
  service/serve_external_agents_test.cpp)
# Skills (issue 13): the agent, the executor, the goal sequence and every skill
# on a mock VehicleHardware: no world, no ODE (only bondline_agents).
bondline_test(skills_tests
  SOURCES support/mock_vehicle_hardware.cpp support/mock_vehicle_hardware_test.cpp agents/skills/flight_skills_test.cpp agents/skills/spray_skill_test.cpp
          agents/skills/survey_skill_test.cpp agents/skills/approach_skill_test.cpp
          agents/skills/contact_skills_test.cpp agents/skills/skill_executor_test.cpp
          agents/skills/skill_agent_test.cpp agents/skills/goal_sequence_test.cpp support/synthetic_rgbd_frame.cpp
  LIBRARIES bondline_agents bondline_scenario)
