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
        FILES_MATCHING PATTERN "*.h" PATTERN "vision" EXCLUDE PATTERN "model_ladder.h" EXCLUDE PATTERN "motion_geometry.h" EXCLUDE
        PATTERN "quiet_ceres.h" EXCLUDE PATTERN "ceres_solver.h" EXCLUDE PATTERN "index_internal.h" EXCLUDE PATTERN "byte_io.h" EXCLUDE)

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

# stratview::c — the C API (<stratview/stratview.h>, C99) as a shared library: only the sv_*
# entry points are exported (the static core inside stays hidden). Found by CMake
# (stratview::c) and by pkg-config (stratview).
add_library(stratview_c SHARED c_api/stratview.cc)
add_library(stratview::c ALIAS stratview_c)
set_target_properties(stratview_c PROPERTIES EXPORT_NAME c VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(stratview_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/c_api)
target_link_libraries(stratview_c PRIVATE stratview_core)
target_link_options(stratview_c PRIVATE "LINKER:--exclude-libs,ALL")
target_compile_options(stratview_c PRIVATE -Wall -Wextra)
install(TARGETS stratview_c EXPORT stratviewTargets
        LIBRARY DESTINATION lib COMPONENT dev ARCHIVE DESTINATION lib COMPONENT dev)
if(DEFINED SKBUILD_PLATLIB_DIR)  # the wheel carries it too (ctypes users, stratview.c_library())
  install(TARGETS stratview_c LIBRARY DESTINATION stratview COMPONENT python NAMELINK_SKIP)
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/stratview.pc.in ${PROJECT_BINARY_DIR}/stratview.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/stratview.pc DESTINATION lib/pkgconfig COMPONENT dev)
