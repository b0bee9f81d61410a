# The sanitizer build (see ../CMakeLists.txt): clang, -fsanitize=address,undefined; the fuzz targets also
# with libFuzzer's coverage. NTVARM_PATHS (written by the main build) names the include folders, definitions
# and libraries of the main build's ntvarm_launch.
cmake_minimum_required(VERSION 3.20)
project(ntvarm_sanitizers LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(${NTVARM_PATHS})
set(SRC ${NTVARM_SOURCE_DIR})

find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# The imported targets the main build's ntvarm_launch links by name (NTVARM_EXTERNAL_LIBS); one it starts to
# link is reported here, at configure time, rather than as undefined symbols at the link.
find_package(nlohmann_json REQUIRED)
find_package(CycloneDDS REQUIRED)
foreach(item ${NTVARM_EXTERNAL_LIBS})
  if(item MATCHES "::" AND NOT TARGET ${item})
    message(FATAL_ERROR "the main build's ntvarm_launch links ${item}: find its package in "
                        "${CMAKE_CURRENT_LIST_FILE}")
  endif()
endforeach()

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 -Wall -Wextra ${SANITIZE})
add_link_options(${SANITIZE})

# The MCAP library, whole (it is small), with coverage for the fuzzer.
file(GLOB mcap_sources ${SRC}/recorder/mcap/src/*.cpp)
add_library(mcap_sanitized STATIC ${mcap_sources})
target_include_directories(mcap_sanitized PUBLIC ${SRC}/recorder/mcap/include ${SRC}/recorder/mcap/src)
target_compile_options(mcap_sanitized PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(mcap_sanitized PUBLIC PkgConfig::ZSTD PkgConfig::LZ4 Threads::Threads)

add_executable(test_mcap_fuzz_corpus ${SRC}/tests/recorder/test_mcap_fuzz_corpus.cpp)
target_link_libraries(test_mcap_fuzz_corpus PRIVATE mcap_sanitized GTest::gtest_main)
target_compile_definitions(test_mcap_fuzz_corpus PRIVATE
                           NTVARM_MCAP_CORPUS_DIR="${SRC}/tests/recorder/fuzz_corpus")

add_executable(mcap_reader_fuzz ${SRC}/tests/recorder/mcap_reader_fuzz.cpp)
target_compile_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer)
target_link_libraries(mcap_reader_fuzz PRIVATE mcap_sanitized)

# The scenario parser: its own sources instrumented, linked before the main build's libraries (which hold
# uninstrumented copies of them, left unused).
add_executable(scenario_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/../scenario_fuzz.cpp ${SRC}/launch/src/scenario.cpp
               ${SRC}/launch/src/scenario_checks.cpp ${SRC}/node_common/src/yaml_fields.cpp
               ${SRC}/node_common/src/yaml_checks.cpp ${SRC}/controller_node/src/node_config.cpp)
target_compile_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
target_include_directories(scenario_fuzz PRIVATE ${NTVARM_INCLUDES})
target_compile_definitions(scenario_fuzz PRIVATE ${NTVARM_DEFINITIONS})
target_link_libraries(scenario_fuzz PRIVATE -Wl,--start-group ${NTVARM_MAIN_LIBS} -Wl,--end-group
                      ${NTVARM_EXTERNAL_LIBS} Threads::Threads)
