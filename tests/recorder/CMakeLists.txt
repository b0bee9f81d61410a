# MCAP storage layer tests (label "recorder").
set(MCAP_TEST_LIBS ntvarm_mcap)

ntvarm_add_test(test_mcap_roundtrip recorder SOURCES test_mcap_roundtrip.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_mcap_damage recorder SOURCES test_mcap_damage.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_mcap_rotation recorder SOURCES test_mcap_rotation.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_text_and_time recorder SOURCES test_text_and_time.cpp LIBS ntvarm_recorder)
ntvarm_add_test(test_mcap_recover recorder SOURCES test_mcap_recover.cpp LIBS ${MCAP_TEST_LIBS})
target_compile_definitions(test_mcap_recover PRIVATE NTVARM_MCAP_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus")
ntvarm_add_test(test_mcap_fuzz_corpus recorder SOURCES test_mcap_fuzz_corpus.cpp LIBS ${MCAP_TEST_LIBS})
target_compile_definitions(test_mcap_fuzz_corpus PRIVATE
                           NTVARM_MCAP_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus")

# Writes the fuzz seed corpus (fuzz_corpus/ is kept in the source tree; regenerate by hand if the format changes).
add_executable(mcap_corpus_writer mcap_corpus_writer.cpp)
target_link_libraries(mcap_corpus_writer PRIVATE ntvarm_mcap)

# Independent checks with the reference TypeScript implementation (@mcap/core, @mcap/support and the
# compressors, pinned in tests/js and installed there by scripts/install-deps.sh). They are oracles, not
# extras: without node or tests/js/node_modules they fail with the reason.
set(NTVARM_JS_DIR ${CMAKE_SOURCE_DIR}/tests/js)
find_program(NTVARM_NODE node)
add_executable(mcap_js_sample mcap_js_sample.cpp)
target_link_libraries(mcap_js_sample PRIVATE ntvarm_mcap)
add_test(NAME mcap_reference_reader_js
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_js_check.sh $<TARGET_FILE:mcap_js_sample>
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap_js.mjs ${NTVARM_JS_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/js_check "${NTVARM_NODE}")
set_tests_properties(mcap_reference_reader_js PROPERTIES LABELS recorder TIMEOUT 300)

# Our reader on files the reference writer wrote (write_mcap_js.mjs runs first, as a CTest fixture).
set(NTVARM_JS_MCAP_DIR ${CMAKE_CURRENT_BINARY_DIR}/js_written)
add_test(NAME mcap_reference_writer_js
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh "${NTVARM_NODE}" ${NTVARM_JS_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/write_mcap_js.mjs ${NTVARM_JS_DIR} ${NTVARM_JS_MCAP_DIR})
set_tests_properties(mcap_reference_writer_js PROPERTIES LABELS recorder TIMEOUT 120
                     FIXTURES_SETUP mcap_js_written)
find_package(nlohmann_json REQUIRED)
add_executable(test_mcap_js_written test_mcap_js_written.cpp)
target_link_libraries(test_mcap_js_written PRIVATE GTest::gtest_main ntvarm_mcap nlohmann_json::nlohmann_json)
set_target_properties(test_mcap_js_written PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
target_compile_definitions(test_mcap_js_written PRIVATE NTVARM_JS_MCAP_DIR="${NTVARM_JS_MCAP_DIR}")
add_test(NAME mcap_js_written_read_back COMMAND test_mcap_js_written)
set_tests_properties(mcap_js_written_read_back PROPERTIES LABELS recorder TIMEOUT 120
                     FIXTURES_REQUIRED mcap_js_written)

# libFuzzer target: configure with CXX=clang++ -DNTVARM_FUZZ=ON. The library is rebuilt with the sanitizers.
# Run it on a copy of the corpus (libFuzzer adds the inputs it finds to the first directory it is given):
#   cp -r tests/recorder/fuzz_corpus /tmp/corpus && bin/mcap_reader_fuzz -max_total_time=60 /tmp/corpus
option(NTVARM_FUZZ "Build the libFuzzer target over the MCAP reader (clang only)" OFF)
if(NTVARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "NTVARM_FUZZ needs clang; the MCAP fuzzer is not built with ${CMAKE_CXX_COMPILER_ID}")
  else()
    pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
    pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
    get_target_property(mcap_sources ntvarm_mcap SOURCES)
    get_target_property(mcap_includes ntvarm_mcap INCLUDE_DIRECTORIES)
    add_executable(mcap_reader_fuzz mcap_reader_fuzz.cpp ${mcap_sources})
    target_include_directories(mcap_reader_fuzz PRIVATE ${mcap_includes})
    target_compile_options(mcap_reader_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
    target_link_options(mcap_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(mcap_reader_fuzz PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 Threads::Threads)
  endif()
endif()
