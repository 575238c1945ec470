# GUI tests: real widgets (QtTest) under Xvfb (packaging/test.sh wraps ctest in xvfb-run).
find_package(Qt5 5.15 REQUIRED COMPONENTS Test)
set(CMAKE_AUTOMOC ON)
# gts_ui_test(NAME [ENV VAR=VALUE ...]): one test binary, run under the given extra environment.
function(gts_ui_test name)
  cmake_parse_arguments(T "" "" "ENV" ${ARGN})
  add_executable(${name} ${name}.cpp)
  gts_warnings(${name})
  target_link_libraries(${name} PRIVATE gts_ui Qt5::Test opencv_imgproc)
  target_compile_definitions(${name} PRIVATE GTS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    GTS_SHARED_DIR="${GTS_SHARED_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set(env "QT_QPA_PLATFORM=xcb;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config/${name};XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/data/${name}")
  list(APPEND env ${T_ENV})
  set_tests_properties(${name} PROPERTIES LABELS ui TIMEOUT 300 ENVIRONMENT "${env}")
endfunction()
gts_ui_test(test_main_window)
gts_ui_test(test_image_view)
gts_ui_test(test_image_labels)
gts_ui_test(test_cloud_view)
gts_ui_test(test_autosave)
gts_ui_test(test_pose_edit)
gts_ui_test(test_view_state)
gts_ui_test(test_jobs)
gts_ui_test(test_detection)
gts_ui_test(test_evaluation)
gts_ui_test(test_instance_edits)
# A German desktop: QApplication adopts LC_ALL, and with it strtod and printf would use commas.
gts_ui_test(test_locale ENV LC_ALL=de_DE.UTF-8)

# GUI benchmarks need a display too; they are benches (they print figures), not ui tests:
# bench_view_switch (switching views), bench_pose_drag (the live update while a pose is dragged).
function(gts_ui_bench name)
  add_executable(${name} ${name}.cpp)
  gts_warnings(${name})
  target_link_libraries(${name} PRIVATE gts_ui Qt5::Test)
  target_compile_definitions(${name} PRIVATE GTS_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS bench TIMEOUT 600
    ENVIRONMENT "QT_QPA_PLATFORM=xcb;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config/${name};XDG_DATA_HOME=${CMAKE_CURRENT_BINARY_DIR}/data/${name}")
endfunction()
gts_ui_bench(bench_view_switch)
gts_ui_bench(bench_pose_drag)
