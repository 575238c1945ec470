find_package(benchmark REQUIRED)
# Each benchmark prints its figures; CTest runs them under the `bench` label with a short
# minimum time so the suite stays fast, and they fail only if the code under test fails. They
# run alone (RUN_SERIAL): on two cores a test beside them would halve their figures and fail
# their time bounds for a reason that is not the code's.
function(gts_benchmark name)
  add_executable(${name} ${name}.cpp)
  gts_warnings(${name})
  target_link_libraries(${name} PRIVATE gts_core benchmark::benchmark ${ARGN})
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.2)
  set_tests_properties(${name} PROPERTIES LABELS bench RUN_SERIAL TRUE)
endfunction()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  gts_benchmark(${name})
endforeach()
