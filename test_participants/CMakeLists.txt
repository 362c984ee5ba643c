# pfc-dummy: the test participant ("solver dummy") in any role; also the
# template for writing a new backend.
add_executable(pfc-dummy dummy_participant.cpp)
target_link_libraries(pfc-dummy PRIVATE pfc_client CLI11::CLI11)
