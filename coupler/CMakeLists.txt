# HDF5 trace of every exchanged message.
file(GLOB PFC_TRACE_SOURCES CONFIGURE_DEPENDS trace/*.cpp)
add_library(pfc_trace ${PFC_TRACE_SOURCES})
target_include_directories(pfc_trace PUBLIC include)
target_include_directories(pfc_trace SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(pfc_trace PUBLIC pfc_protocol pfc_core ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})

# The coupler: sync-point scheduler, coupling schemes, routing, launcher.
file(GLOB PFC_COUPLER_SOURCES CONFIGURE_DEPENDS scheduler/*.cpp coupler/*.cpp)
add_library(pfc_coupler ${PFC_COUPLER_SOURCES})
target_include_directories(pfc_coupler PUBLIC include)
target_link_libraries(pfc_coupler PUBLIC pfc_core pfc_trace nlohmann_json::nlohmann_json)

# The client library every participant links.
file(GLOB PFC_CLIENT_SOURCES CONFIGURE_DEPENDS client/*.cpp)
add_library(pfc_client ${PFC_CLIENT_SOURCES})
target_include_directories(pfc_client PUBLIC include)
target_link_libraries(pfc_client PUBLIC pfc_core)

# The command line: pfc run | check | trace.
add_executable(pfc cli/main.cpp)
target_link_libraries(pfc PRIVATE pfc_coupler CLI11::CLI11)
