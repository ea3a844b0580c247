# stratview::core — the geometric core (Eigen + Ceres only; no OpenCV, no COLMAP).
file(GLOB_RECURSE STRATVIEW_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/stratview/*.cc)
list(FILTER STRATVIEW_CORE_SOURCES EXCLUDE REGEX ".*/stratview/vision/.*")
add_library(stratview_core STATIC ${STRATVIEW_CORE_SOURCES})
add_library(stratview::core ALIAS stratview_core)
set_target_properties(stratview_core PROPERTIES EXPORT_NAME core OUTPUT_NAME stratview_core)
target_include_directories(stratview_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(stratview_core PUBLIC Eigen3::Eigen Ceres::ceres)
target_compile_options(stratview_core PRIVATE -Wall -Wextra)
install(TARGETS stratview_core EXPORT stratviewTargets
        ARCHIVE DESTINATION lib COMPONENT dev LIBRARY DESTINATION lib COMPONENT dev)
install(DIRECTORY stratview DESTINATION include COMPONENT dev
        FILES_MATCHING PATTERN "*.h" PATTERN "vision" EXCLUDE PATTERN "model_ladder.h" EXCLUDE
        PATTERN "quiet_ceres.h" EXCLUDE PATTERN "ceres_solver.h" EXCLUDE)

# stratview::vision — OpenCV adapters at the edge (features, lines, conics, drawing).
if(STRATVIEW_BUILD_VISION)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d imgcodecs)
  file(GLOB_RECURSE STRATVIEW_VISION_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/stratview/vision/*.cc)
  add_library(stratview_vision STATIC ${STRATVIEW_VISION_SOURCES})
  add_library(stratview::vision ALIAS stratview_vision)
  set_target_properties(stratview_vision PROPERTIES EXPORT_NAME vision)
  target_link_libraries(stratview_vision PUBLIC stratview_core ${OpenCV_LIBS})
  target_include_directories(stratview_vision PUBLIC ${OpenCV_INCLUDE_DIRS})
  install(TARGETS stratview_vision EXPORT stratviewTargets
          ARCHIVE DESTINATION lib COMPONENT dev LIBRARY DESTINATION lib COMPONENT dev)
  install(DIRECTORY stratview/vision DESTINATION include/stratview COMPONENT dev
          FILES_MATCHING PATTERN "*.h")
endif()
