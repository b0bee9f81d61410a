# MCAP storage layer tests (label "recorder").
set(MCAP_TEST_LIBS ntvarm_mcap)

ntvarm_add_test(test_mcap_roundtrip recorder SOURCES test_mcap_roundtrip.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_mcap_damage recorder SOURCES test_mcap_damage.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_mcap_rotation recorder SOURCES test_mcap_rotation.cpp LIBS ${MCAP_TEST_LIBS})
ntvarm_add_test(test_mcap_fuzz_corpus recorder SOURCES test_mcap_fuzz_corpus.cpp LIBS ${MCAP_TEST_LIBS})
target_compile_definitions(test_mcap_fuzz_corpus PRIVATE
                           NTVARM_MCAP_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus")

# Writes the fuzz seed corpus (fuzz_corpus/ is kept in the source tree; regenerate by hand if the format changes).
add_executable(mcap_corpus_writer mcap_corpus_writer.cpp)
target_link_libraries(mcap_corpus_writer PRIVATE ntvarm_mcap)

# Independent check with the reference TypeScript implementation (@mcap/core, @mcap/support), installed with
# npm into the build directory. Skipped (exit 77) when npm or its registry is unreachable.
add_executable(mcap_js_sample mcap_js_sample.cpp)
target_link_libraries(mcap_js_sample PRIVATE ntvarm_mcap)
find_program(NTVARM_NODE node)
find_program(NTVARM_NPM npm)
add_test(NAME mcap_reference_reader_js
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_js_check.sh $<TARGET_FILE:mcap_js_sample>
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_mcap_js.mjs ${CMAKE_BINARY_DIR}/npm
                 ${CMAKE_CURRENT_BINARY_DIR}/js_check "${NTVARM_NODE}" "${NTVARM_NPM}")
set_tests_properties(mcap_reference_reader_js PROPERTIES LABELS recorder SKIP_RETURN_CODE 77 TIMEOUT 300)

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
