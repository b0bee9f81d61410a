add_subdirectory(mcap)

# ntvarm_recorder_config: the recording node's declared configuration (the launcher writes it).
add_library(ntvarm_recorder_config INTERFACE)
target_include_directories(ntvarm_recorder_config INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_recorder_config INTERFACE ntvarm_core)

# ntvarm_recorder: records the DDS bus into MCAP (raw CDR samples), plays recordings back, exports CSV.
file(GLOB NTVARM_RECORDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ntvarm_recorder STATIC ${NTVARM_RECORDER_SOURCES})
target_include_directories(ntvarm_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(nlohmann_json REQUIRED)
target_link_libraries(ntvarm_recorder PUBLIC ntvarm_mcap ntvarm_transport ntvarm_node_identity ntvarm_node_bus PRIVATE nlohmann_json::nlohmann_json)

add_executable(recorder main.cpp)
target_link_libraries(recorder PRIVATE ntvarm_recorder ntvarm_recorder_config ntvarm_node_bus CLI11::CLI11 nlohmann_json::nlohmann_json)
