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

# libFuzzer target for the decoder (clang only).
if(PFC_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(pfc_fuzz_decoder fuzz/fuzz_decoder.cpp)
  target_compile_options(pfc_fuzz_decoder PRIVATE -fsanitize=fuzzer,address)
  target_link_options(pfc_fuzz_decoder PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(pfc_fuzz_decoder PRIVATE pfc_protocol)
endif()
