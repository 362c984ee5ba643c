# pfc_particle_fluid: the particle-fluid closures (drag laws by name, the
# pressure-gradient force, single-particle settling) in plain C++, shared by
# the OpenFOAM fluid adapter and the tests. docs/drag-laws.md.
file(GLOB PFC_PARTICLE_FLUID_SOURCES CONFIGURE_DEPENDS src/*.cpp src/laws/*.cpp)
add_library(pfc_particle_fluid ${PFC_PARTICLE_FLUID_SOURCES})
target_include_directories(pfc_particle_fluid PUBLIC include)
# Only the header-only pfc/core/user_error.hpp of core: no link to pfc_core
# (MPI, ZeroMQ), so the closures stay usable anywhere.
target_include_directories(pfc_particle_fluid PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
