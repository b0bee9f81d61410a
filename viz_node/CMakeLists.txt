# viz_node: the live view (see ntvarm/viz/viz_node.hpp, docs/live-view.md).
#  - ntvarm_viz_ws: the WebSocket/HTTP server over websocketpp and standalone asio. websocketpp 0.8.2's
#    headers do not compile as C++20 (template-ids on constructors), so this one file is built as C++17
#    behind a header free of websocketpp types.
#  - ntvarm_viz: the Foxglove protocol, the sessions (Bridge), the bus observer, derived frames, the robot
#    description, the tracking error, client requests, the run to watch, the page's static files.
#  - build/bin/viz_node.
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # the robot description's XML (urdfdom's own)

# The declared configuration alone (viz_config.hpp), for the launcher and `ntv describe`.
add_library(ntvarm_viz_config INTERFACE)
target_include_directories(ntvarm_viz_config INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_viz_config INTERFACE ntvarm_core)

add_library(ntvarm_viz_ws STATIC src/ws_server.cpp)
set_target_properties(ntvarm_viz_ws PROPERTIES CXX_STANDARD 17)
target_include_directories(ntvarm_viz_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(ntvarm_viz_ws PRIVATE ASIO_STANDALONE)
target_link_libraries(ntvarm_viz_ws PUBLIC Threads::Threads)

add_library(ntvarm_viz STATIC
  src/foxglove_protocol.cpp
  src/bridge.cpp
  src/bus_observer.cpp
  src/frame_transforms.cpp
  src/robot_description.cpp
  src/control_requests.cpp
  src/run_finder.cpp
  src/tracking_error.cpp
  src/static_files.cpp
  src/viz_node.cpp)
target_include_directories(ntvarm_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ntvarm_viz PUBLIC ntvarm_viz_ws ntvarm_recorder ntvarm_transport ntvarm_core ntvarm_io
                      ntvarm_controller_node ntvarm_node_common ntvarm_node_identity PRIVATE nlohmann_json::nlohmann_json
                      PkgConfig::TINYXML)

add_executable(viz_node main.cpp)
target_link_libraries(viz_node PRIVATE ntvarm_viz CLI11::CLI11)
target_compile_definitions(viz_node PRIVATE NTVARM_VIZ_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")
