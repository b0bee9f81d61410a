# ntvarm_launch: scenario files, the node set's processes and the run folder (used by `ntv launch`).
find_package(nlohmann_json REQUIRED)
file(GLOB NTVARM_LAUNCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_launch STATIC ${NTVARM_LAUNCH_SOURCES})
target_include_directories(ntvarm_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_launch PUBLIC ntvarm_controller_node ntvarm_estimator_pairing ntvarm_plant_config ntvarm_recorder_config ntvarm_io ntvarm_core ntvarm_node_common ntvarm_wire ntvarm_viz_config yaml-cpp
                                    nlohmann_json::nlohmann_json PRIVATE ntvarm_transport ntvarm_mcap)
