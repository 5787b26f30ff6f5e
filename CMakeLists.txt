cmake_minimum_required(VERSION 3.25)

# Ninja and ccache make rebuilds cheap on two cores; both are optional.
if(NOT CMAKE_GENERATOR AND NOT DEFINED ENV{CMAKE_GENERATOR})
  find_program(BONDLINE_NINJA ninja)
endif()
find_program(BONDLINE_CCACHE ccache)
if(BONDLINE_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${BONDLINE_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${BONDLINE_CCACHE})
endif()

# C is enabled because Cyclone DDS's idlc_generate emits C sources.
project(bondline VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BONDLINE_BUILD_TESTS "Build the test suite" ON)
option(BONDLINE_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The libFuzzer harnesses (tests/fuzz, scripts/fuzz.sh): clang only, and in a
# build tree of their own, because every library they reach is compiled with
# the fuzzer's coverage and AddressSanitizer + UBSan.
option(BONDLINE_FUZZ "Build the libFuzzer harnesses (clang; its own build tree)" OFF)
if(BONDLINE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BONDLINE_FUZZ needs clang (libFuzzer), the compiler is ${CMAKE_CXX_COMPILER_ID}: "
                        "configure a separate tree with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang "
                        "(scripts/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# The one logging path (core/logging.hpp); the compiled library, its headers in one .cpp only.
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# Perception (issue 5). PCL's visualisation would pull in VTK and Qt: keep them out.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.13 REQUIRED COMPONENTS common sample_consensus segmentation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d imgcodecs)
# PNG files (apps/image_io): libpng itself; OpenCV's imgcodecs pulls GDAL, poppler and HDF5.
find_package(PNG REQUIRED)

add_library(bondline_warnings INTERFACE)
target_compile_options(bondline_warnings INTERFACE -Wall -Wextra -Wpedantic)

include(cmake/EmbedFiles.cmake)
include(cmake/EmbedWebAssets.cmake)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(agents)
add_subdirectory(bus)
add_subdirectory(behaviors)
add_subdirectory(orchestrator)
add_subdirectory(api)
add_subdirectory(apps)

if(BONDLINE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(BONDLINE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BONDLINE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
