# The coupler: sync-point scheduler, coupling schemes, routing, launcher.
file(GLOB PFC_COUPLER_SOURCES CONFIGURE_DEPENDS scheduler/*.cpp coupler/*.cpp)
add_library(pfc_coupler ${PFC_COUPLER_SOURCES})
target_include_directories(pfc_coupler PUBLIC include)
target_link_libraries(pfc_coupler PUBLIC pfc_core pfc_trace nlohmann_json::nlohmann_json)

# The command line: pfc run | check | trace.
add_executable(pfc cli/main.cpp)
target_link_libraries(pfc PRIVATE pfc_coupler CLI11::CLI11)
