# Two network namespaces joined by a veth pair: the plant in one, the controller in the other, over a real
# interface (not loopback). multihost_veth: the loop closes over the link; multihost_netem: a tc netem delay on
# the link shows in the latency (skipped, exit 77, where the kernel has no sch_netem). Both skip without the
# privileges to create namespaces.
add_test(NAME multihost_veth COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_multihost.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(multihost_veth PROPERTIES LABELS multihost SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME multihost_netem
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_multihost.sh ${CMAKE_BINARY_DIR}/bin --netem)
set_tests_properties(multihost_netem PROPERTIES LABELS multihost SKIP_RETURN_CODE 77 TIMEOUT 120)
