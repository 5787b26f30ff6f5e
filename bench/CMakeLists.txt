add_executable(bondline_bench foundation_bench.cpp)
target_link_libraries(bondline_bench PRIVATE bondline_runner bondline_sim bondline_agents bondline_embedded_configs
  benchmark::benchmark bondline_warnings)
target_include_directories(bondline_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps/bondline)
set_target_properties(bondline_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(bondline_planning_bench planning_bench.cpp)
target_link_libraries(bondline_planning_bench PRIVATE bondline_planning benchmark::benchmark bondline_warnings)
set_target_properties(bondline_planning_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Bus (issue 6): runs a second copy of itself (--bus-peer) as the far process.
add_executable(bondline_bus_bench bus_bench.cpp)
target_link_libraries(bondline_bus_bench PRIVATE bondline_bus benchmark::benchmark bondline_warnings)
set_target_properties(bondline_bus_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(bondline_sensing_bench sensing_bench.cpp)
target_link_libraries(bondline_sensing_bench PRIVATE bondline_sim benchmark::benchmark bondline_warnings)
set_target_properties(bondline_sensing_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(bondline_perception_bench perception_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/synthetic_rgbd_frame.cpp)
target_include_directories(bondline_perception_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bondline_perception_bench PRIVATE bondline_perception benchmark::benchmark bondline_warnings)
set_target_properties(bondline_perception_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The whole mission (issue 6): world, agents, perception, orchestrator over DDS.
add_executable(bondline_mission_bench mission_bench.cpp)
target_link_libraries(bondline_mission_bench PRIVATE bondline_runner bondline_core benchmark::benchmark bondline_warnings)
target_compile_definitions(bondline_mission_bench PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bondline_mission_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The simulated camera and the on-board perception in one run (issue 5).
add_executable(bondline_rendered_perception_bench rendered_perception_bench.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/painted_bridge_scene.cpp)
target_include_directories(bondline_rendered_perception_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bondline_rendered_perception_bench PRIVATE bondline_perception bondline_sim benchmark::benchmark
  bondline_warnings)
set_target_properties(bondline_rendered_perception_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The mission API under wrk (issue 7): a server on 127.0.0.1, fake or journaled backend.
add_executable(bondline_api_bench_server api_bench_server.cpp ${PROJECT_SOURCE_DIR}/tests/support/fake_mission_service.cpp)
target_include_directories(bondline_api_bench_server PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bondline_api_bench_server PRIVATE bondline_api bondline_warnings)
set_target_properties(bondline_api_bench_server PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# A recording for `bondline detect --frames` (issue 17): PNG pairs of known
# truth from the synthetic frame or the simulated camera; detect_sequence_bench.py
# times the command on it against the pipeline benchmarks.
add_executable(bondline_detect_frames detect_frames_writer.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/synthetic_rgbd_frame.cpp ${PROJECT_SOURCE_DIR}/tests/support/painted_bridge_scene.cpp)
target_include_directories(bondline_detect_frames PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bondline_detect_frames PRIVATE bondline_sim bondline_image_io bondline_warnings)
set_target_properties(bondline_detect_frames PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The detection of a recording's frames as the command reads them, against the hot loop (issue 17).
add_executable(bondline_recording_bench recording_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/synthetic_rgbd_frame.cpp)
target_include_directories(bondline_recording_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bondline_recording_bench PRIVATE bondline_perception bondline_image_io nlohmann_json::nlohmann_json benchmark::benchmark
  bondline_warnings)
set_target_properties(bondline_recording_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
