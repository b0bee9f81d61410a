# AddressSanitizer + UBSan in the normal suite, over the code that reads untrusted files: the MCAP corpus test
# and the MCAP reader's libFuzzer target, and a libFuzzer target over the scenario parser (YAML, every key's
# checks, the controller configuration, scenario_checks). A small clang build of just these targets
# (project/), configured and built with the main build; the scenario parser's sources are compiled there
# with the sanitizers and coverage (with ntvarm_launch's include folders and definitions), the libraries
# under them are the main build's (ntvarm_launch's link closure).
find_program(NTVARM_CLANGXX NAMES clang++ clang++-14)
find_program(NTVARM_CLANG NAMES clang clang-14)
if(NOT NTVARM_CLANGXX OR NOT NTVARM_CLANG)
  add_test(NAME sanitizers_need_clang COMMAND sh -c "echo 'clang++ not found: the sanitizer build is skipped (scripts/install-deps.sh installs clang)'; exit 77")
  set_tests_properties(sanitizers_need_clang PROPERTIES LABELS sanitizers SKIP_RETURN_CODE 77)
  return()
endif()

# The scenario parser's code is ntvarm_launch's: the sanitizer build links what linking ntvarm_launch links.
include(${CMAKE_SOURCE_DIR}/cmake/link_closure.cmake)
ntvarm_link_closure(ntvarm_launch NTVARM_SANITIZER_LIBS external_link_items)
set(paths_content "set(NTVARM_INCLUDES \"$<TARGET_PROPERTY:ntvarm_launch,INCLUDE_DIRECTORIES>\")\n")
string(APPEND paths_content "set(NTVARM_DEFINITIONS \"$<TARGET_PROPERTY:ntvarm_launch,COMPILE_DEFINITIONS>\")\n")
foreach(lib ${NTVARM_SANITIZER_LIBS})
  string(APPEND paths_content "list(APPEND NTVARM_MAIN_LIBS \"$<TARGET_LINKER_FILE:${lib}>\")\n")
endforeach()
foreach(item ${external_link_items})
  string(APPEND paths_content "list(APPEND NTVARM_EXTERNAL_LIBS \"${item}\")\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/sanitizers-paths.cmake CONTENT "${paths_content}")

find_program(NTVARM_CCACHE ccache)
set(launcher_args "")
if(NTVARM_CCACHE)
  set(launcher_args -DCMAKE_CXX_COMPILER_LAUNCHER=${NTVARM_CCACHE} -DCMAKE_C_COMPILER_LAUNCHER=${NTVARM_CCACHE})
endif()
set(sanitizer_build ${CMAKE_BINARY_DIR}/sanitizers)
include(ExternalProject)
ExternalProject_Add(ntvarm_sanitizers
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/project
  BINARY_DIR ${sanitizer_build}
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${NTVARM_CLANGXX} -DCMAKE_C_COMPILER=${NTVARM_CLANG}
             -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNTVARM_SOURCE_DIR=${CMAKE_SOURCE_DIR}
             -DNTVARM_PATHS=${CMAKE_BINARY_DIR}/sanitizers-paths.cmake ${launcher_args}
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON
  DEPENDS ${NTVARM_SANITIZER_LIBS})

set(recorder_corpus ${CMAKE_SOURCE_DIR}/tests/recorder/fuzz_corpus)
set(scenario_corpus ${CMAKE_CURRENT_SOURCE_DIR}/scenario_corpus)
set(asan_env "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1" "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

add_test(NAME sanitized_mcap_fuzz_corpus COMMAND ${sanitizer_build}/test_mcap_fuzz_corpus)
# libFuzzer writes the inputs it finds into the first folder: a scratch one, the seeds stay untouched.
# Bounded runs: -max_total_time seconds, a crash, leak, UB report or a slow or huge input fails the test.
foreach(fuzzer mcap_reader_fuzz scenario_fuzz)
  if(fuzzer STREQUAL mcap_reader_fuzz)
    set(seeds ${recorder_corpus})
    set(seconds 20)
  else()
    set(seeds ${scenario_corpus})
    set(seconds 25)
  endif()
  set(scratch ${CMAKE_BINARY_DIR}/test_scratch/${fuzzer}_corpus)
  add_test(NAME sanitized_${fuzzer}
           COMMAND sh -c "rm -rf '${scratch}' && mkdir -p '${scratch}' && exec '${sanitizer_build}/${fuzzer}' -max_total_time=${seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix='${scratch}/' '${scratch}' '${seeds}'")
endforeach()
set_tests_properties(sanitized_mcap_fuzz_corpus sanitized_mcap_reader_fuzz sanitized_scenario_fuzz
                     PROPERTIES LABELS sanitizers TIMEOUT 300 ENVIRONMENT "${asan_env}"
                                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/tests/sanitizers/scenario_corpus)
