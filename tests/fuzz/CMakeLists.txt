# The fuzz targets, in the clang configure of this tree (PFC_FUZZ_ONLY; see
# cmake/PfcFuzzers.cmake). Every library below is compiled with coverage
# instrumentation and ASan+UBSan (top CMakeLists.txt); a finding aborts.
file(GLOB PFC_FUZZ_SOURCES CONFIGURE_DEPENDS fuzz_*.cpp)
foreach(src ${PFC_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${name})
  add_executable(pfc_fuzz_${name} ${src})
  target_link_libraries(pfc_fuzz_${name} PRIVATE pfc_trace)
  target_link_options(pfc_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # The trace fuzzer writes files in the trace's own layout (private to pfc_trace).
  target_include_directories(pfc_fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/coupler/trace)
endforeach()

# Seed corpus: valid inputs of every target, made by the real codec, transport
# framing, trace layout and the project's case files, into corpus/<name>/.
add_executable(pfc_fuzz_seeds make_seeds.cpp)
target_link_libraries(pfc_fuzz_seeds PRIVATE pfc_trace)
target_include_directories(pfc_fuzz_seeds PRIVATE ${CMAKE_SOURCE_DIR}/coupler/trace)
file(GLOB_RECURSE PFC_FUZZ_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.yaml)
set(stamp ${CMAKE_BINARY_DIR}/corpus/.made)
add_custom_command(OUTPUT ${stamp}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_BINARY_DIR}/corpus
  COMMAND pfc_fuzz_seeds ${CMAKE_BINARY_DIR}/corpus ${PFC_FUZZ_CASE_FILES}
  COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
  DEPENDS pfc_fuzz_seeds ${PFC_FUZZ_CASE_FILES}
  COMMENT "Writing the fuzz targets' seed corpus")
add_custom_target(pfc_fuzz_corpus ALL DEPENDS ${stamp})
