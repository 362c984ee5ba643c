# pfc_trace: the HDF5 trace of every exchanged message, written by the coupler
# and read by `pfc trace` and the replay tool (docs/trace-format.md). The
# file layout (src/trace_layout.hpp) is private to this library.
file(GLOB PFC_TRACE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(pfc_trace ${PFC_TRACE_SOURCES})
target_include_directories(pfc_trace PUBLIC include)
target_include_directories(pfc_trace SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(pfc_trace PUBLIC pfc_protocol pfc_core ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
