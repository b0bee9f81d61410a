# ntvarm_add_libfuzzer_test(NAME LABEL SOURCES src... [INCLUDES dir...] [LINK flag...] CORPUS dir SECONDS n
#                           [LSAN_SUPPRESSIONS file])
#
# A libFuzzer target run for a bounded time as a CTest test. libFuzzer needs clang (-fsanitize=fuzzer) while
# the rest of the build may use GCC, so the target is one clang++ command over the sources it needs (the code
# under test is compiled into it with AddressSanitizer and UBSan, not linked from the GCC-built libraries).
# The test copies CORPUS into the build tree (libFuzzer adds what it finds to the first directory) and fuzzes
# for SECONDS: a crash, a sanitizer report, a leak, an input slower than 10 s or more than 2 GB of memory
# fails it (LSAN_SUPPRESSIONS: leaks of a third-party library to ignore, each with its reason in the file).
# Without clang++ it reports skipped (exit 77) with the reason.
find_program(NTVARM_CLANGXX NAMES clang++ clang++-14 clang++-15 clang++-16)

function(ntvarm_add_libfuzzer_test name label)
  cmake_parse_arguments(ARG "" "CORPUS;SECONDS;LSAN_SUPPRESSIONS" "SOURCES;INCLUDES;LINK" ${ARGN})
  set(runner ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/run_libfuzzer.sh)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  if(NOT NTVARM_CLANGXX)
    add_test(NAME ${name} COMMAND ${runner} --no-clang)
  else()
    set(binary ${CMAKE_BINARY_DIR}/bin/${name})
    list(TRANSFORM ARG_INCLUDES PREPEND -I OUTPUT_VARIABLE include_flags)
    add_custom_command(
      OUTPUT ${binary}
      COMMAND ${NTVARM_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
              -fno-sanitize-recover=undefined -MD -MF ${binary}.d ${include_flags} ${ARG_SOURCES} ${ARG_LINK}
              -o ${binary}
      DEPENDS ${ARG_SOURCES}
      DEPFILE ${binary}.d
      COMMENT "libFuzzer target ${name} (clang++, ASan, UBSan)"
      COMMAND_EXPAND_LISTS VERBATIM)
    add_custom_target(${name} ALL DEPENDS ${binary})
    add_test(NAME ${name} COMMAND ${runner} ${binary} ${ARG_CORPUS} ${work} ${ARG_SECONDS})
  endif()
  math(EXPR timeout "${ARG_SECONDS} + 120")
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
  if(ARG_LSAN_SUPPRESSIONS)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${ARG_LSAN_SUPPRESSIONS}")
  endif()
endfunction()
