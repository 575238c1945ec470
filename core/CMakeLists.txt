# The Qt-free, VTK-free core: one static library per module (folder), public headers in
# include/gts/<module>/. gts_core is all of them.
function(gts_core_module name)
  cmake_parse_arguments(M "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(sources)
    add_library(gts_${name} STATIC ${sources})
    gts_warnings(gts_${name})
    target_include_directories(gts_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(gts_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  else()
    add_library(gts_${name} INTERFACE)
    target_include_directories(gts_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(gts_${name} INTERFACE ${M_PUBLIC_DEPS})
  endif()
endfunction()

# PCL is a private dependency of io only, so its heavy headers stay in io's .cpp files.
add_library(gts_pcl INTERFACE)
target_include_directories(gts_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(gts_pcl INTERFACE ${PCL_DEFINITIONS})
target_link_libraries(gts_pcl INTERFACE ${PCL_LIBRARIES})

gts_core_module(common PUBLIC_DEPS Threads::Threads PRIVATE_DEPS TBB::tbb)
gts_core_module(dataset PUBLIC_DEPS gts_common Eigen3::Eigen opencv_core)
gts_core_module(io PUBLIC_DEPS gts_dataset
  PRIVATE_DEPS gts_pcl opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
gts_core_module(render PUBLIC_DEPS gts_dataset PRIVATE_DEPS embree opencv_imgproc)
gts_core_module(synth PUBLIC_DEPS gts_io gts_render
  PRIVATE_DEPS gts_pcl opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)

gts_core_module(visibility PUBLIC_DEPS gts_render gts_dataset)
# The detector: features, trained models (read through io, stored in a staged folder), the
# pipeline's stages. PCL (plane, clusters) and OpenCV's SIFT and FLANN stay private; the
# generator's camera rings and sensor model render training views for objects with a mesh only,
# and the simulated occlusions blending learns from; liblinear solves blending's ranking SVM;
# Bullet, in physics.cpp alone, settles the global verification's hypotheses; nanoflann answers
# the single-point nearest-neighbour queries of refine.cpp and verify.cpp (point_tree.h).
gts_core_module(detect PUBLIC_DEPS gts_dataset gts_io opencv_core
  PRIVATE_DEPS gts_pcl gts_synth opencv_imgproc opencv_features2d opencv_flann
  nlohmann_json::nlohmann_json gts_liblinear gts_bullet nanoflann::nanoflann)
# PCL's ICP templates inline Eigen's SSE loads, which GCC 12 flags as reading past a 3-vector
# (-Warray-bounds, a known false positive for Eigen's unaligned packet loads); only there.
set_source_files_properties(detect/refine.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
gts_core_module(annotate PUBLIC_DEPS gts_dataset gts_io PRIVATE_DEPS nlohmann_json::nlohmann_json)
# eval also measures sensors (sensor_stats): PCL's plane RANSAC stays private; it renders models
# for the VSD pose error.
# It also decides stored detection runs again under other thresholds and methods (detect's rules
# and blenders), for leave-one-out threshold selection.
gts_core_module(eval PUBLIC_DEPS gts_dataset gts_detect
  PRIVATE_DEPS gts_pcl gts_render opencv_imgproc opencv_imgcodecs opencv_flann
  nlohmann_json::nlohmann_json)
# Pose alignment (ICP snap, point-pair placement): PCL stays private, as in io.
# The project finds PCL's common/io/filters only; registration (ICP) is linked by library name,
# which resolves to PCL's imported target if that component is ever found too.
gts_core_module(align PUBLIC_DEPS gts_dataset
  PRIVATE_DEPS gts_pcl pcl_registration)
# Export of corrected ground truth (Willow / Willow-Vis / Willow-20 / BOP and a change summary).
gts_core_module(export PUBLIC_DEPS gts_annotate gts_io gts_visibility gts_eval
  PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc)

add_library(gts_core INTERFACE)
target_link_libraries(gts_core INTERFACE gts_common gts_dataset gts_io gts_render gts_synth
  gts_visibility gts_detect gts_eval gts_annotate gts_align gts_export)
