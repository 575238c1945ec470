# gts_ui: Qt Widgets (+ Qt Charts for the evaluation dashboard) and VTK views on top of gts_core.
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Charts)
find_package(VTK 9 REQUIRED COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore
  InteractionStyle InteractionWidgets CommonCore CommonDataModel RenderingAnnotation)

set(CMAKE_AUTOMOC ON)
file(GLOB ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/gts/ui/*.h)
add_library(gts_ui STATIC ${ui_sources})
gts_warnings(gts_ui)
target_include_directories(gts_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# QT_NO_KEYWORDS: Qt's `forever`/`signals` macros clash with PCL and other headers.
target_compile_definitions(gts_ui PUBLIC QT_NO_KEYWORDS)
target_link_libraries(gts_ui PUBLIC gts_core Qt5::Widgets Qt5::Charts ${VTK_LIBRARIES}
  PRIVATE opencv_imgproc)
vtk_module_autoinit(TARGETS gts_ui MODULES ${VTK_LIBRARIES})
