add_subdirectory(sim)
find_package(nlohmann_json REQUIRED)

# ntvarm_plant_config: the plant's declared configuration (read by the launcher as well as the node).
add_library(ntvarm_plant_config STATIC src/plant_config.cpp)
target_include_directories(ntvarm_plant_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_plant_config PUBLIC ntvarm_node_common)

# ntvarm_plant: the plant node's logic (command gate and intake, rogue writers, safe hold, noise, events, the
# bus, the two loops, the log and the summary); the executable is a thin command-line front.
add_library(ntvarm_plant STATIC
  src/command_gate.cpp
  src/rogue_writer_monitor.cpp
  src/command_intake.cpp
  src/measurement_noise.cpp
  src/measured_state.cpp
  src/safe_hold.cpp
  src/hold_supervisor.cpp
  src/plant_events.cpp
  src/event_schedule.cpp
  src/plant_bus.cpp
  src/plant_log.cpp
  src/plant_summary.cpp
  src/realtime_schedule.cpp
  src/state_write_priority.cpp
  src/plant.cpp
  src/lockstep_loop.cpp
  src/lockstep_wait.cpp
  src/command_source_watch.cpp
  src/step_pause.cpp
  src/realtime_loop.cpp
  src/plant_node.cpp)
target_include_directories(ntvarm_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_plant PUBLIC ntvarm_plant_config ntvarm_sim ntvarm_core ntvarm_transport ntvarm_node_common ntvarm_node_bus
                                   PRIVATE ntvarm_node_identity yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json)

add_executable(plant_node main.cpp)
target_link_libraries(plant_node PRIVATE ntvarm_plant ntvarm_io ntvarm_node_bus CLI11::CLI11 spdlog::spdlog)
