# libFuzzer harnesses, one per parser, built with clang, ASan and UBSan (the `fuzz` preset).
# CTest (label fuzz) runs each for GTS_FUZZ_SECONDS on a scratch copy of its committed seed
# corpus (corpus/<name>/); a crash, a leak, undefined behaviour or an exception other than
# gts::Error fails the test and leaves the input in the build tree.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GTS_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
endif()
set(GTS_FUZZ_SECONDS 30 CACHE STRING "Seconds each harness runs under CTest")

add_custom_target(gts_fuzzers)
function(gts_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  gts_warnings(fuzz_${name})
  # The io module's private headers: some parsers are internal to it.
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/io
    ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(gts_fuzzers fuzz_${name})
  add_test(NAME fuzz_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/work/${name}
            ${GTS_FUZZ_SECONDS})
  math(EXPR timeout "${GTS_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

gts_fuzzer(pcd gts_io)
gts_fuzzer(ply gts_io)
gts_fuzzer(obj gts_io)
gts_fuzzer(willow_text gts_io)
gts_fuzzer(bop_json gts_io)
gts_fuzzer(png gts_io opencv_imgcodecs)
gts_fuzzer(results_csv gts_io)
gts_fuzzer(project gts_annotate)
gts_fuzzer(sidecar gts_io)

# The seed maker (not a test): writes corpus/ from the project's own writers.
add_executable(make_seeds make_seeds.cpp)
gts_warnings(make_seeds)
target_include_directories(make_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_seeds PRIVATE gts_io gts_annotate opencv_imgcodecs)
target_link_options(make_seeds PRIVATE -fsanitize=address,undefined)
