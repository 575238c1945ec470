cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's VTK config looks for MPI::MPI_C.
project(gtstudio VERSION 0.1.0 LANGUAGES C CXX)

option(GTS_BUILD_GUI "Build the Qt/VTK user interface (gts_ui, gtstudio)" ON)
option(GTS_BUILD_TESTS "Build the test suite" ON)
option(GTS_BUILD_BENCHMARKS "Build the benchmarks (CTest label bench)" ON)
option(GTS_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; CTest label fuzz)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GtsWarnings)

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d flann)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
# liblinear (Debian's liblinear-dev) solves the blending ranking SVM; it ships no CMake config.
find_path(LIBLINEAR_INCLUDE_DIR linear.h REQUIRED)
find_library(LIBLINEAR_LIBRARY linear REQUIRED)
add_library(gts_liblinear INTERFACE)
target_include_directories(gts_liblinear SYSTEM INTERFACE ${LIBLINEAR_INCLUDE_DIR})
target_link_libraries(gts_liblinear INTERFACE ${LIBLINEAR_LIBRARY})
# Bullet (libbullet-dev, single precision) settles the global verification's hypotheses; HACD
# (libbullet-extras-dev) decomposes their meshes into convex parts. Bullet's CMake config holds
# relative paths, so pkg-config finds it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_library(HACD_LIBRARY HACD REQUIRED)
add_library(gts_bullet INTERFACE)
target_link_libraries(gts_bullet INTERFACE PkgConfig::BULLET ${HACD_LIBRARY})
# Only the PCL modules the core uses; io pulls in VTK libraries underneath, which is fine: the
# project's own core code includes no VTK header.
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters sample_consensus search kdtree segmentation
  registration)

add_subdirectory(core)
add_subdirectory(app)
if(GTS_BUILD_GUI)
  add_subdirectory(ui)
endif()
include(GtsPackaging)

if(GTS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GTS_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
