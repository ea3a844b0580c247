find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
file(GLOB STRATVIEW_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cc)
pybind11_add_module(_core ${STRATVIEW_BINDINGS})
target_link_libraries(_core PRIVATE stratview::core)
install(TARGETS _core DESTINATION stratview COMPONENT python)

# stratview._colmap: the COLMAP plugin's bindings (COLMAP formats, SQLite3).
if(STRATVIEW_BUILD_COLMAP_PLUGIN)
  file(GLOB STRATVIEW_COLMAP_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/colmap_bindings/*.cc)
  pybind11_add_module(_colmap ${STRATVIEW_COLMAP_BINDINGS})
  target_link_libraries(_colmap PRIVATE stratview::colmap)
  install(TARGETS _colmap DESTINATION stratview COMPONENT python)
endif()

# stratview._vision: stratview::vision (OpenCV) — corners for image models and queries.
if(STRATVIEW_BUILD_VISION)
  file(GLOB STRATVIEW_VISION_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vision_bindings/*.cc)
  pybind11_add_module(_vision ${STRATVIEW_VISION_BINDINGS})
  target_link_libraries(_vision PRIVATE stratview::vision)
  install(TARGETS _vision DESTINATION stratview COMPONENT python)
endif()
