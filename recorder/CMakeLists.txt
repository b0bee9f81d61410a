add_subdirectory(mcap)
