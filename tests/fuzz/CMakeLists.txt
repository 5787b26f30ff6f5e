# The libFuzzer harnesses (issue 15), built only with -DBONDLINE_FUZZ=ON and
# clang, in a build tree of their own (scripts/fuzz.sh makes it: build-fuzz).
# Everything they reach is compiled with the fuzzer's coverage and ASan +
# UBSan (the root CMakeLists.txt adds the flags); -fsanitize=fuzzer links
# libFuzzer's main (Debian's libclang-rt-14-dev). Seeds: corpus/<harness>/.
function(bondline_fuzzer name)
  cmake_parse_arguments(FUZZER "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${FUZZER_SOURCES})
  target_link_libraries(${name} PRIVATE ${FUZZER_LIBRARIES} bondline_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE BONDLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  list(APPEND BONDLINE_FUZZERS ${name})
  set(BONDLINE_FUZZERS ${BONDLINE_FUZZERS} PARENT_SCOPE)
endfunction()

bondline_fuzzer(sse_parser_fuzzer SOURCES sse_parser_fuzzer.cpp LIBRARIES bondline_api)
bondline_fuzzer(mission_request_fuzzer SOURCES mission_request_fuzzer.cpp
  LIBRARIES bondline_api bondline_scenario nlohmann_json::nlohmann_json)
bondline_fuzzer(scenario_loader_fuzzer SOURCES scenario_loader_fuzzer.cpp LIBRARIES bondline_scenario)
# The request parser and router: replayConnection over the tests' in-memory service.
bondline_fuzzer(http_request_fuzzer
  SOURCES http_request_fuzzer.cpp ${PROJECT_SOURCE_DIR}/tests/support/fake_mission_service.cpp
  LIBRARIES bondline_api nlohmann_json::nlohmann_json)
add_custom_target(fuzzers DEPENDS ${BONDLINE_FUZZERS})
