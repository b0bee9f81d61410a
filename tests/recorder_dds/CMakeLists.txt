# The recorder over DDS (label "recorder"): record/play/export/info/recover with the plant and a controller peer.
ntvarm_add_test(test_recorder_files recorder SOURCES test_recorder_files.cpp LIBS ntvarm_recorder TIMEOUT 120)
add_dependencies(test_recorder_files recorder)

# The lockstep run is 10001 round trips; on 2 loaded cores that can take tens of seconds.
ntvarm_add_test(test_recorder_dds recorder SOURCES test_recorder_dds.cpp LIBS ntvarm_recorder TIMEOUT 400)
add_dependencies(test_recorder_dds recorder plant_node ntvarm_pd_peer)

# Decoding a recording from the bus with the official TypeScript omgidl deserializer (pinned in tests/js; an
# oracle, so it fails without node or the npm clients).
find_program(NTVARM_NODE node)
add_test(NAME recorder_omgidl_reader_js
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_omgidl_check.sh ${CMAKE_BINARY_DIR}/bin
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_omgidl_js.mjs ${CMAKE_SOURCE_DIR}/tests/js
                 ${CMAKE_CURRENT_BINARY_DIR}/omgidl_check "${NTVARM_NODE}")
set_tests_properties(recorder_omgidl_reader_js PROPERTIES LABELS recorder TIMEOUT 300)

# The player's schedule (pause, step, rate, catch-up) without DDS.
ntvarm_add_test(test_replay_pacer recorder SOURCES test_replay_pacer.cpp LIBS ntvarm_recorder)

# play --loop / --start-offset / --paused + steps / --topics / --remap, through the CLI.
ntvarm_add_test(test_recorder_play recorder SOURCES test_recorder_play.cpp LIBS ntvarm_recorder TIMEOUT 120)
add_dependencies(test_recorder_play recorder)

# record --split-duration from the bus.
ntvarm_add_test(test_recorder_split recorder SOURCES test_recorder_split.cpp LIBS ntvarm_recorder TIMEOUT 120)
add_dependencies(test_recorder_split recorder)
