# rigidbody_service: the large body's 6-DOF motion (Newton-Euler with a unit
# quaternion), its mass properties, constraints, body-wall contact and the
# pfc-rigidbody participant program (docs/rigidbody-service.md).
# muParser evaluates the prescribed-motion expressions (Debian: libmuparser-dev).
find_package(muparser CONFIG)
pfc_require(muparser_FOUND "muParser (Debian: libmuparser-dev)")

add_library(pfc_rigidbody STATIC
  src/mass_properties.cpp
  src/stl_mesh.cpp
  src/motion_expression.cpp
  src/constraint.cpp
  src/rigid_integrator.cpp
  src/wall_contact.cpp
  src/lubrication.cpp
  src/instability_guard.cpp
  src/body_config.cpp
  src/body_simulation.cpp
  src/received_forces.cpp
  src/window_fluid_wrench.cpp
  src/kinematics_row.cpp
  src/trajectory_writer.cpp)
target_include_directories(pfc_rigidbody PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pfc_rigidbody PUBLIC pfc_core Eigen3::Eigen PRIVATE muparser::muparser yaml-cpp fmt::fmt)

add_executable(pfc-rigidbody main.cpp)
target_link_libraries(pfc-rigidbody PRIVATE pfc_rigidbody pfc_client CLI11::CLI11 fmt::fmt)
