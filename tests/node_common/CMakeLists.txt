# What the node executables share (node_common).
ntvarm_add_test(test_node_common node SOURCES test_latency_histogram.cpp test_realtime_threads.cpp
  test_request_ledger.cpp test_saturating_seconds.cpp test_csv_line.cpp
  LIBS ntvarm_node_common)
ntvarm_add_test(test_node_options node SOURCES test_common_node_options.cpp LIBS ntvarm_node_bus)
