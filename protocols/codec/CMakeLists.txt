# The one codec of the wire protocol (protocols/README.md): everything links it.
add_library(pfc_protocol
  src/header.cpp
  src/codec.cpp
  src/handshake.cpp
  src/end_report.cpp)
target_include_directories(pfc_protocol PUBLIC include)
target_link_libraries(pfc_protocol PUBLIC fmt::fmt nlohmann_json::nlohmann_json PRIVATE pfc_xxhash)
