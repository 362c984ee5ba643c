# The DEM adapter: pfc-liggghts drives a user's LIGGGHTS input script through
# libliggghts (unmodified) and exchanges particle data by tag (docs/dem-adapter.md).
# Built only when LIGGGHTS was found (cmake/FindLIGGGHTS.cmake).
if(NOT LIGGGHTS_FOUND)
  message(STATUS "pfc: the DEM adapter pfc-liggghts is not built: LIGGGHTS not found")
  return()
endif()
add_library(pfc_dem_script STATIC script_check.cpp)
target_include_directories(pfc_dem_script PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pfc_dem_script PUBLIC pfc_core)

add_executable(pfc-liggghts main.cpp liggghts_session.cpp window_timings.cpp particle_ledger.cpp blowup_guard.cpp
  body_wall_mesh.cpp body_coupling.cpp rigid_motion.cpp closed_surface.cpp hosted_body.cpp)
target_link_libraries(pfc-liggghts PRIVATE pfc_dem_script pfc_client pfc_rigidbody LIGGGHTS::liggghts CLI11::CLI11 Eigen3::Eigen)

# A test participant (fluid role): Stokes drag and buoyancy on each particle of
# particle_state, for checking pfc-liggghts against analytic settling velocities.
add_executable(pfc-stokes-fluid stokes_fluid.cpp)
target_link_libraries(pfc-stokes-fluid PRIVATE pfc_client CLI11::CLI11)

# The integration tests (tests/integration/test_dem_adapter.cpp) run both programs:
# build them with the test binary. Deferred: tests/ is added after this folder.
function(pfc_dem_adapter_test_dependencies)
  if(TARGET pfc_integration_tests)
    add_dependencies(pfc_integration_tests pfc-liggghts pfc-stokes-fluid)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL pfc_dem_adapter_test_dependencies)
