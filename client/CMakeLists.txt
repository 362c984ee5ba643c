# pfc_client: the one library a participant program links (participant.hpp):
# handshake, schedule, field exchange and error reports, over the selected
# transport. test_participants/ shows a whole participant built on it.
file(GLOB PFC_CLIENT_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(pfc_client ${PFC_CLIENT_SOURCES})
target_include_directories(pfc_client PUBLIC include)
target_link_libraries(pfc_client PUBLIC pfc_core)
