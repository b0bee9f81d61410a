add_subdirectory(sim)

# ntvarm_plant: the plant node's logic (command gate, safe hold, noise, events, the loop); the executable is a
# thin command-line front.
add_library(ntvarm_plant STATIC src/command_gate.cpp src/measurement_noise.cpp src/safe_hold.cpp
                                src/plant_events.cpp src/plant_node.cpp)
target_include_directories(ntvarm_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_plant PUBLIC ntvarm_sim ntvarm_core ntvarm_transport ntvarm_node_common
                                   PRIVATE yaml-cpp spdlog::spdlog)

add_executable(plant_node main.cpp)
target_link_libraries(plant_node PRIVATE ntvarm_plant ntvarm_io CLI11::CLI11 spdlog::spdlog)
