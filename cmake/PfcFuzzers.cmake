# The libFuzzer targets of tests/fuzz, built by clang in a configure of their own
# (build/fuzz, PFC_FUZZ_ONLY=ON) and run by this build's ctest.
find_program(PFC_CLANGXX NAMES clang++-14 clang++)
find_program(PFC_CLANG NAMES clang-14 clang)
set(PFC_FUZZ_MISSING "")
if(NOT PFC_CLANGXX OR NOT PFC_CLANG)
  set(PFC_FUZZ_MISSING "clang (Debian: clang-14)")
else()
  # libFuzzer is a separate package: try it on a one-line target.
  set(probe_dir ${CMAKE_BINARY_DIR}/CMakeFiles/pfc-libfuzzer-probe)
  file(WRITE ${probe_dir}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(COMMAND ${PFC_CLANGXX} -fsanitize=fuzzer,address,undefined ${probe_dir}/probe.cpp -o ${probe_dir}/probe
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE probe_error)
  if(NOT rc EQUAL 0)
    set(PFC_FUZZ_MISSING "libFuzzer for ${PFC_CLANGXX} (Debian: libclang-rt-14-dev libfuzzer-14-dev): ${probe_error}")
  endif()
endif()
if(PFC_FUZZ_MISSING)
  set(msg "pfc: ${PFC_FUZZ_MISSING} not usable: the fuzz tests are not built; ${PFC_INSTALL_HINT}")
  if(PFC_REQUIRE_ALL)
    message(FATAL_ERROR "${msg} (PFC_REQUIRE_ALL is on, as under CI=true: every dependency is required)")
  endif()
  message(WARNING "${msg}")
  return()
endif()

# Inputs each target runs after its seed corpus, from seed 1: about 10 s each
# here (all six: about 70 s). A longer search, by hand:
#   build/fuzz/bin/pfc_fuzz_<name> -max_total_time=600 build/fuzz/corpus/<name>
set(PFC_FUZZ_RUNS_decoder 150000)
set(PFC_FUZZ_RUNS_trailer 300000)
set(PFC_FUZZ_RUNS_welcome 60000)
set(PFC_FUZZ_RUNS_assembler 300000)
set(PFC_FUZZ_RUNS_case_config 1000)
set(PFC_FUZZ_RUNS_trace_reader 1500)
set(PFC_FUZZ_JOBS 2 CACHE STRING "Parallel jobs of the clang build of the fuzz targets")

include(ExternalProject)
set(PFC_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
file(GLOB PFC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_*.cpp)
set(PFC_FUZZ_BINARIES "")
foreach(src ${PFC_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  list(APPEND PFC_FUZZ_BINARIES ${PFC_FUZZ_DIR}/bin/pfc_fuzz_${name})
endforeach()
ExternalProject_Add(pfc_fuzzers
  SOURCE_DIR ${CMAKE_SOURCE_DIR}
  BINARY_DIR ${PFC_FUZZ_DIR}
  CMAKE_ARGS -DPFC_FUZZ_ONLY=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
             -DCMAKE_C_COMPILER=${PFC_CLANG} -DCMAKE_CXX_COMPILER=${PFC_CLANGXX}
             -DPFC_DEPS=${PFC_DEPS}
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${PFC_FUZZ_DIR} -j ${PFC_FUZZ_JOBS}
  INSTALL_COMMAND ""
  BUILD_ALWAYS TRUE  # its sources are this tree's: let its own build decide what is stale
  BUILD_BYPRODUCTS ${PFC_FUZZ_BINARIES})

foreach(src ${PFC_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  if(NOT DEFINED PFC_FUZZ_RUNS_${name})
    message(FATAL_ERROR "pfc: tests/fuzz/fuzz_${name}.cpp has no run count: set PFC_FUZZ_RUNS_${name} in ${CMAKE_CURRENT_LIST_FILE}")
  endif()
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/run-fuzzer ${PFC_FUZZ_DIR}/bin/pfc_fuzz_${name}
                   ${PFC_FUZZ_DIR}/corpus/${name} ${PFC_FUZZ_RUNS_${name}})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endforeach()
