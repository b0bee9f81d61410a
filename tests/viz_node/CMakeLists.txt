# The live view (label "viz"): the Foxglove sessions, frames, robot description and tracking error without
# sockets, the choice of run from announced nodes, then the real clients (the official npm client, Chromium,
# hostile clients) against viz_node in a run.
find_package(nlohmann_json REQUIRED)
ntvarm_add_test(test_viz_bridge viz SOURCES test_viz_bridge.cpp LIBS ntvarm_viz nlohmann_json::nlohmann_json)
ntvarm_add_test(test_viz_frames viz SOURCES test_viz_frames.cpp LIBS ntvarm_viz ntvarm_io nlohmann_json::nlohmann_json)
ntvarm_add_test(test_viz_tracking_error viz SOURCES test_viz_tracking_error.cpp LIBS ntvarm_viz
                nlohmann_json::nlohmann_json)
ntvarm_add_test(test_viz_run_finder viz SOURCES test_viz_run_finder.cpp LIBS ntvarm_viz ntvarm_node_bus)

find_program(NTVARM_NODE node)
foreach(mode npm_client live_page hostile)
  add_test(NAME viz_${mode}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_viz_js.sh ${mode} ${CMAKE_BINARY_DIR}/bin "${NTVARM_NODE}"
                   ${CMAKE_SOURCE_DIR}/tests/js ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${mode})
  set_tests_properties(viz_${mode} PROPERTIES LABELS viz TIMEOUT 300)
endforeach()
ntvarm_add_test(test_viz_duration viz SOURCES test_viz_duration.cpp LIBS ntvarm_viz)
target_compile_definitions(test_viz_duration PRIVATE NTVARM_VIZ_WEB_DIR="${CMAKE_SOURCE_DIR}/viz_node/web")
