include(GoogleTest)
# Unit tests: every tests/unit/test_*.cpp goes into one binary.
file(GLOB PFC_UNIT_TESTS CONFIGURE_DEPENDS unit/test_*.cpp)
add_executable(pfc_unit_tests ${PFC_UNIT_TESTS})
target_link_libraries(pfc_unit_tests PRIVATE pfc_coupler pfc_client GTest::gtest_main GTest::gmock)
target_compile_definitions(pfc_unit_tests PRIVATE
  PFC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PFC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
gtest_discover_tests(pfc_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Integration tests: real coupler, real transports, test participants.
file(GLOB PFC_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/test_*.cpp)
if(PFC_INTEGRATION_TESTS)
  add_executable(pfc_integration_tests ${PFC_INTEGRATION_TESTS})
  target_link_libraries(pfc_integration_tests PRIVATE pfc_coupler pfc_client GTest::gtest_main)
  target_compile_definitions(pfc_integration_tests PRIVATE
    PFC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PFC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(pfc_integration_tests pfc pfc-dummy)
  gtest_discover_tests(pfc_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# libFuzzer target for the decoder. libFuzzer comes with clang; the project itself
# builds with the default compiler, so this one target is compiled by clang directly.
find_program(PFC_CLANGXX NAMES clang++-14 clang++)
if(PFC_BUILD_FUZZERS AND PFC_CLANGXX)
  file(GLOB PFC_CODEC_SOURCES ${CMAKE_SOURCE_DIR}/protocols/codec/src/*.cpp)
  set(fuzzer ${CMAKE_BINARY_DIR}/bin/pfc_fuzz_decoder)
  add_custom_command(OUTPUT ${fuzzer}
    COMMAND ${PFC_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
            -I${CMAKE_SOURCE_DIR}/protocols/codec/include -I${XXHASH_INCLUDE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_decoder.cpp ${PFC_CODEC_SOURCES}
            -lfmt -lxxhash -o ${fuzzer}
    DEPENDS fuzz/fuzz_decoder.cpp ${PFC_CODEC_SOURCES}
    COMMENT "Building the libFuzzer target pfc_fuzz_decoder with ${PFC_CLANGXX}")
  add_custom_target(pfc_fuzz_decoder ALL DEPENDS ${fuzzer})
  # A short fuzzing run in the test suite; longer ones: bin/pfc_fuzz_decoder -max_total_time=600
  add_test(NAME fuzz_decoder_smoke COMMAND ${fuzzer} -max_total_time=15 -max_len=4096 -rss_limit_mb=1024)
  set_tests_properties(fuzz_decoder_smoke PROPERTIES LABELS fuzz TIMEOUT 120)
else()
  message(STATUS "pfc: clang++ not found: the libFuzzer target is not built (Debian: clang-14 libclang-rt-14-dev)")
endif()
target_link_libraries(pfc_unit_tests PRIVATE pfc_particle_fluid)

# Tests with the real solvers (OpenFOAM and LIGGGHTS), when both are found.
file(GLOB PFC_SOLVER_TESTS CONFIGURE_DEPENDS solvers/test_*.cpp)
if(PFC_SOLVER_TESTS AND TARGET pfcFluidFoam AND TARGET pfc-liggghts)
  add_executable(pfc_solver_tests ${PFC_SOLVER_TESTS})
  target_link_libraries(pfc_solver_tests PRIVATE pfc_coupler pfc_client pfc_particle_fluid GTest::gtest_main)
  target_compile_definitions(pfc_solver_tests PRIVATE
    PFC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PFC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(pfc_solver_tests pfc pfcFluidFoam pfc-liggghts)
  gtest_discover_tests(pfc_solver_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS solvers TIMEOUT 1200)
endif()
