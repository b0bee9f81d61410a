# Two network namespaces joined by a veth pair: the plant in one, the controller in the other, over a real
# interface (not loopback), with tc netem on the link where the kernel has it. Skips (exit 77) without the
# privileges to create namespaces.
add_test(NAME multihost_veth COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_multihost.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(multihost_veth PROPERTIES LABELS multihost SKIP_RETURN_CODE 77 TIMEOUT 120)
