cmake_minimum_required(VERSION 3.20)
project(pfc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Co-simulation middleware for particle-fluid flows with large moving bodies")

# pfc: particle-fluid coupler. Licence: GPL-3.0-or-later (it drives GPL solvers).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(PFC_BUILD_TESTS "Build the tests" ON)
option(PFC_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(PFC_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" ON)

# Every program of the project lands in one folder, so case files can name
# executables as ${pfc_bin}/name.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(Dependencies)

add_subdirectory(protocols/codec)
add_subdirectory(core)
add_subdirectory(coupler)
add_subdirectory(fluid_adapter/models)
add_subdirectory(test_participants)
add_subdirectory(replay)  # pfc-replay: plays one participant of a recorded run from its trace
add_subdirectory(dem_adapter)  # builds only when LIGGGHTS_FOUND (guard inside)
if(OpenFOAM_FOUND)
  add_subdirectory(fluid_adapter)
endif()
if(PFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PFC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
