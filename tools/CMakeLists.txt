# build/bin/ntv: the front command-line tool. Each verb lives in its own verb_<name>.cpp and registers itself
# through verbs.hpp.
file(GLOB NTV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ntv/*.cpp)
add_executable(ntv ${NTV_SOURCES})
target_link_libraries(ntv PRIVATE ntvarm_node_bus ntvarm_node_identity ntvarm_launch ntvarm_security ntvarm_wire ntvarm_io ntvarm_core ntvarm_transport ntvarm_node_common CLI11::CLI11)
target_compile_definitions(ntv PRIVATE NTVARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# A minimal PD-plus-gravity controller process used by the plant tests and bench_loop.
add_executable(ntvarm_pd_peer pd_peer.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(ntvarm_pd_peer PRIVATE ntvarm_node_identity ntvarm_node_bus ntvarm_io ntvarm_core ntvarm_transport ntvarm_node_common CLI11::CLI11
                                     nlohmann_json::nlohmann_json)
