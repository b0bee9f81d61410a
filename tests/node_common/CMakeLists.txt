# What the node executables share (node_common).
ntvarm_add_test(test_node_common node SOURCES test_latency_histogram.cpp LIBS ntvarm_node_common)
