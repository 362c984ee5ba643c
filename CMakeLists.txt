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
# In CI (CI=true) a machine without a solver or without clang/libFuzzer must not
# go green by registering fewer tests: the configure fails instead.
if("$ENV{CI}" MATCHES "^(1|[Tt]rue|TRUE|[Yy]es)$")
  set(pfc_in_ci ON)
else()
  set(pfc_in_ci OFF)
endif()
option(PFC_REQUIRE_ALL "Fail the configure when OpenFOAM, LIGGGHTS or clang with libFuzzer is missing" ${pfc_in_ci})
# Internal: the second, clang-built configure of this tree that builds only the
# fuzz targets (tests/fuzz; started by tests/CMakeLists.txt as an external project).
option(PFC_FUZZ_ONLY "Build only the libFuzzer targets (the clang build under build/fuzz)" OFF)

# Every program of the project lands in one folder, so case files can name
# executables as ${pfc_bin}/name.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(PFC_FUZZ_ONLY)
  set(PFC_BUILD_TESTS OFF)
  set(PFC_BUILD_BENCHMARKS OFF)
endif()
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

if(PFC_FUZZ_ONLY)
  # Every library the fuzz targets link, instrumented for libFuzzer's coverage and
  # with sanitizers whose first finding ends the run.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(protocols/codec EXCLUDE_FROM_ALL)
  add_subdirectory(core EXCLUDE_FROM_ALL)
  add_subdirectory(trace EXCLUDE_FROM_ALL)
  add_subdirectory(client EXCLUDE_FROM_ALL)
  add_subdirectory(coupler EXCLUDE_FROM_ALL)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(protocols/codec)
add_subdirectory(core)
add_subdirectory(trace)   # the HDF5 trace (coupler, pfc trace, replay)
add_subdirectory(client)  # the library every participant links
add_subdirectory(coupler) # the pfc program: scheduler, coupler loop, pfc run
add_subdirectory(fluid_adapter/models)
add_subdirectory(test_participants)
add_subdirectory(replay)  # pfc-replay: plays one participant of a recorded run from its trace
add_subdirectory(dem_adapter)  # builds only when LIGGGHTS_FOUND (guard inside)
add_subdirectory(rigidbody_service)  # pfc-rigidbody: the large body (6-DOF, wall contact)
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
