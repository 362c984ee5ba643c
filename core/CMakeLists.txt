# The shared core: errors, logging, case file, transports.
file(GLOB PFC_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp transport/*.cpp)
add_library(pfc_core ${PFC_CORE_SOURCES})
target_include_directories(pfc_core PUBLIC include)
target_include_directories(pfc_core SYSTEM PUBLIC ${CPPZMQ_INCLUDE_DIR})
target_link_libraries(pfc_core
  PUBLIC pfc_protocol fmt::fmt spdlog::spdlog PkgConfig::ZMQ MPI::MPI_C Threads::Threads
  PRIVATE yaml-cpp pfc_xxhash)
# The C API of MPI only: Open MPI's deprecated C++ bindings need their own library.
target_compile_definitions(pfc_core PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
