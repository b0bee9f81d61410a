# wire_node: the impairing relay (being written).
