# ntvarm_mcap: MCAP storage layer of the recorder (writer, reader, recovery); knows nothing of DDS.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

# Absolute paths so other targets (the fuzzer build) can reuse the list through the SOURCES property.
set(NTVARM_MCAP_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/byte_source.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/compression.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/crc32.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/info.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/reader.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/record_io.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/recover.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/rotating_writer.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/writer.cpp)

add_library(ntvarm_mcap STATIC ${NTVARM_MCAP_SOURCES})
target_include_directories(ntvarm_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ntvarm_mcap PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)
find_package(Threads REQUIRED)
target_link_libraries(ntvarm_mcap PUBLIC Threads::Threads)
set_target_properties(ntvarm_mcap PROPERTIES POSITION_INDEPENDENT_CODE ON)
