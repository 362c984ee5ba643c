include(GoogleTest)
set(PFC_TEST_DEFINITIONS PFC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PFC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# Unit tests: every tests/unit/test_*.cpp goes into one binary.
file(GLOB PFC_UNIT_TESTS CONFIGURE_DEPENDS unit/test_*.cpp)
add_executable(pfc_unit_tests ${PFC_UNIT_TESTS})
target_link_libraries(pfc_unit_tests PRIVATE pfc_coupler pfc_client pfc_particle_fluid pfc_rigidbody GTest::gtest_main GTest::gmock)
target_compile_definitions(pfc_unit_tests PRIVATE ${PFC_TEST_DEFINITIONS})
# Some unit tests start pfc-dummy (and pfcFluidFoam, when built) as real processes.
add_dependencies(pfc_unit_tests pfc-dummy)
if(TARGET pfcFluidFoam)
  add_dependencies(pfc_unit_tests pfcFluidFoam)
endif()
gtest_discover_tests(pfc_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Integration tests: real coupler, real transports, test participants.
file(GLOB PFC_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/test_*.cpp)
if(PFC_INTEGRATION_TESTS)
  add_executable(pfc_integration_tests ${PFC_INTEGRATION_TESTS})
  target_link_libraries(pfc_integration_tests PRIVATE pfc_coupler pfc_client GTest::gtest_main)
  target_compile_definitions(pfc_integration_tests PRIVATE ${PFC_TEST_DEFINITIONS})
  add_dependencies(pfc_integration_tests pfc pfc-dummy pfc-rigidbody)
  gtest_discover_tests(pfc_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# Tests with the real solvers (OpenFOAM and LIGGGHTS), when both are found
# (under PFC_REQUIRE_ALL, as in CI, the configure has failed without them).
file(GLOB PFC_SOLVER_TESTS CONFIGURE_DEPENDS solvers/test_*.cpp)
if(PFC_SOLVER_TESTS AND TARGET pfcFluidFoam AND TARGET pfc-liggghts)
  add_executable(pfc_solver_tests ${PFC_SOLVER_TESTS})
  target_link_libraries(pfc_solver_tests PRIVATE pfc_coupler pfc_client pfc_particle_fluid GTest::gtest_main)
  target_compile_definitions(pfc_solver_tests PRIVATE ${PFC_TEST_DEFINITIONS})
  add_dependencies(pfc_solver_tests pfc pfcFluidFoam pfc-liggghts)
  gtest_discover_tests(pfc_solver_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS solvers TIMEOUT 1200)
endif()

# Fuzz targets (tests/fuzz). libFuzzer comes with clang while the project builds
# with the default compiler, and one CMake build has one C++ compiler: so the
# fuzz targets are a second configure of this tree with clang (PFC_FUZZ_ONLY,
# in build/fuzz), an external project that every build of this one brings up
# to date. Each target runs in ctest (label fuzz) on its seed corpus, then for a
# fixed number of inputs from a fixed seed; any sanitizer finding fails it.
if(PFC_BUILD_FUZZERS)
  include(PfcFuzzers)
endif()
