find_package(GTest REQUIRED)
include(GoogleTest)

# Data the tests read: the shared PCL clouds and textures beside the checkout.
get_filename_component(GTS_SHARED_DIR_DEFAULT ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
set(GTS_SHARED_DIR ${GTS_SHARED_DIR_DEFAULT} CACHE PATH "The shared/ folder with data/pcl and data/textures")

# One GoogleTest executable per core module: tests/core/<module>/*.cpp -> gts_<module>_tests.
function(gts_core_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(gts_${module}_tests ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/core/test_support.cpp)
  gts_warnings(gts_${module}_tests)
  target_include_directories(gts_${module}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_link_libraries(gts_${module}_tests PRIVATE gts_${module} GTest::gtest GTest::gtest_main
    opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json ${ARGN})
  target_compile_definitions(gts_${module}_tests PRIVATE GTS_SHARED_DIR="${GTS_SHARED_DIR}"
    GTS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(gts_${module}_tests PROPERTIES LABELS core ${GTS_TEST_PROPERTIES_${module}}
                       DISCOVERY_TIMEOUT 60)
  # The modules that read or write files run every test again under a comma-decimal locale
  # (test_support.h), where strtod and printf would read and write "0,5".
  if(module IN_LIST GTS_LOCALE_TESTED_MODULES)
    gtest_discover_tests(gts_${module}_tests TEST_PREFIX "de_DE." DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS core ENVIRONMENT "GTS_TEST_LOCALE=de_DE.UTF-8")
  endif()
endfunction()

set(GTS_LOCALE_TESTED_MODULES common io annotate export)
# The detector's tests read one shared small dataset and its models, which the fixture below makes
# once for the whole run (tests/core/detect/detect_data.h says why).
set(GTS_DETECT_SHARED_DIR ${CMAKE_CURRENT_BINARY_DIR}/tmp/detect_shared)
set(GTS_TEST_PROPERTIES_detect FIXTURES_REQUIRED detect_shared
                               ENVIRONMENT GTS_DETECT_SHARED=${GTS_DETECT_SHARED_DIR})

foreach(m common dataset io render visibility synth detect eval annotate align export)
  gts_core_tests(${m})
endforeach()

add_subdirectory(e2e)
if(GTS_BUILD_GUI)
  add_subdirectory(ui)
endif()
# The Debian package of this build (both programs, so only with the GUI; man pages need help2man).
if(GTS_BUILD_GUI AND HELP2MAN_PROGRAM)
  add_test(NAME package_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/check_deb.sh
                                    ${PROJECT_BINARY_DIR})
  set_tests_properties(package_deb PROPERTIES LABELS package TIMEOUT 600)
endif()
# packaging/slurm on a single-node Slurm this test starts (root; slurm-wlm and munge).
add_test(NAME slurm_e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_e2e.sh
                                $<TARGET_FILE:gtstudio-cli> ${CMAKE_CURRENT_BINARY_DIR}/slurm_e2e)
set_tests_properties(slurm_e2e PROPERTIES LABELS slurm TIMEOUT 900 RUN_SERIAL TRUE
                                           SKIP_RETURN_CODE 77)
if(GTS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
target_link_libraries(gts_synth_tests PRIVATE gts_visibility gts_eval)
# Both test on generated datasets.
if(TARGET gts_align_tests)
  target_link_libraries(gts_align_tests PRIVATE gts_synth gts_visibility)
endif()
# The detector's tests train on generated datasets (and evaluate the methods of a run).
if(TARGET gts_detect_tests)
  target_link_libraries(gts_detect_tests PRIVATE gts_synth gts_eval)
  add_test(NAME detect_shared_data
    COMMAND gts_detect_tests --gtest_also_run_disabled_tests
            --gtest_filter=SharedDetectData.DISABLED_WrittenForTheOtherTestProcesses)
  set_tests_properties(detect_shared_data PROPERTIES LABELS core TIMEOUT 600
    FIXTURES_SETUP detect_shared ENVIRONMENT GTS_DETECT_SHARED=${GTS_DETECT_SHARED_DIR})
  add_test(NAME detect_shared_data_cleanup
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${GTS_DETECT_SHARED_DIR})
  set_tests_properties(detect_shared_data_cleanup PROPERTIES LABELS core
    FIXTURES_CLEANUP detect_shared)
endif()
if(TARGET gts_export_tests)
  target_link_libraries(gts_export_tests PRIVATE gts_synth)
endif()

# Test processes clean up after themselves (tests/core/tmp_cleanup.sh says why).
add_test(NAME core_tmp_cleanup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core/tmp_cleanup.sh $<TARGET_FILE:gts_io_tests>
          ${CMAKE_CURRENT_BINARY_DIR}/tmp_cleanup)
set_tests_properties(core_tmp_cleanup PROPERTIES LABELS core TIMEOUT 120)
# The fast PCD decoder is checked against PCL's own reader (test_pcd_fast_read.cpp).
target_link_libraries(gts_io_tests PRIVATE gts_pcl)
