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

# ccache, when installed, keeps rebuilds of the OpenFOAM and LIGGGHTS adapters short.
find_program(PFC_CCACHE ccache)
if(PFC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${PFC_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PFC_CCACHE})
endif()

# Warnings on for pfc's own code (the solvers' headers are SYSTEM includes).
# PFC_WERROR (on in CI) turns every warning into an error, so none can land.
option(PFC_WERROR "Treat warnings in pfc's own code as errors" OFF)
add_compile_options(-Wall -Wextra)
if(PFC_WERROR)
  add_compile_options(-Werror)
endif()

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
