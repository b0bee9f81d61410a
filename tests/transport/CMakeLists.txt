# The peer process of the two-process round trip (exec'd by test_two_process.cpp).
add_executable(transport_echo_peer transport_echo_peer.cpp)
target_link_libraries(transport_echo_peer PRIVATE ntvarm_transport)
set_target_properties(transport_echo_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

find_package(nlohmann_json REQUIRED)
ntvarm_add_test(test_transport transport
  SOURCES test_messages_roundtrip.cpp test_idl_text.cpp test_conversions.cpp test_cdr.cpp test_waitset.cpp
          test_discovery.cpp test_two_process.cpp test_loopback_config.cpp test_topic_remap.cpp
          test_published_counts.cpp
  LIBS ntvarm_transport nlohmann_json::nlohmann_json
  TIMEOUT 30)
target_compile_definitions(test_transport PRIVATE
  NTVARM_TRANSPORT_ECHO_PEER="$<TARGET_FILE:transport_echo_peer>"
  NTVARM_IDL_FILE="${CMAKE_CURRENT_SOURCE_DIR}/../../idl/ntvarm.idl")
add_dependencies(test_transport transport_echo_peer)
