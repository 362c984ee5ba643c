# pfc-replay: plays one participant of a recorded run from its HDF5 trace, so the
# other programs can be run and timed alone (benchmarks/bench_fluidized_bed) or
# debugged against a recording (replay/README.md).
add_executable(pfc-replay main.cpp recorded_run.cpp received_comparison.cpp)
target_include_directories(pfc-replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pfc-replay PRIVATE pfc_client pfc_trace CLI11::CLI11)

# tests/integration/test_replay.cpp runs it: build it with the test binary.
# Deferred: tests/ is added after this folder.
function(pfc_replay_test_dependencies)
  if(TARGET pfc_integration_tests)
    add_dependencies(pfc_integration_tests pfc-replay)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL pfc_replay_test_dependencies)
