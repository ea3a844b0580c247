# stratview::colmap — COLMAP model/database formats (SQLite3). Never writes to a user's database.
find_package(SQLite3 REQUIRED)
file(GLOB_RECURSE STRATVIEW_COLMAP_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/stratview/colmap/*.cc)
add_library(stratview_colmap STATIC ${STRATVIEW_COLMAP_SOURCES})
add_library(stratview::colmap ALIAS stratview_colmap)
set_target_properties(stratview_colmap PROPERTIES EXPORT_NAME colmap)
target_include_directories(stratview_colmap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(stratview_colmap PUBLIC stratview_core SQLite::SQLite3)
install(TARGETS stratview_colmap EXPORT stratviewTargets
        ARCHIVE DESTINATION lib COMPONENT dev LIBRARY DESTINATION lib COMPONENT dev)
install(DIRECTORY stratview DESTINATION include COMPONENT dev FILES_MATCHING PATTERN "*.h")

# stratview::colmap_c — the plugin's C API (<stratview/stratview_colmap.h>), a shared library on
# top of stratview::c.
add_library(stratview_colmap_c SHARED c_api/stratview_colmap.cc)
add_library(stratview::colmap_c ALIAS stratview_colmap_c)
set_target_properties(stratview_colmap_c PROPERTIES EXPORT_NAME colmap_c VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(stratview_colmap_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/core/c_api)
target_link_libraries(stratview_colmap_c PUBLIC stratview_c PRIVATE stratview_colmap)
target_link_options(stratview_colmap_c PRIVATE "LINKER:--exclude-libs,ALL")
set_target_properties(stratview_colmap_c PROPERTIES INSTALL_RPATH "$ORIGIN")  # beside libstratview_c
install(TARGETS stratview_colmap_c EXPORT stratviewTargets
        LIBRARY DESTINATION lib COMPONENT dev ARCHIVE DESTINATION lib COMPONENT dev)
if(DEFINED SKBUILD_PLATLIB_DIR)
  install(TARGETS stratview_colmap_c LIBRARY DESTINATION stratview COMPONENT python NAMELINK_SKIP)
endif()

# The stratview command-line tool (COLMAP-style flags), installed with the library.
add_executable(stratview_cli tools/stratview_cli.cc)
set_target_properties(stratview_cli PROPERTIES OUTPUT_NAME stratview)
target_link_libraries(stratview_cli PRIVATE stratview_colmap)
if(TARGET stratview_vision)  # image models and queries (corners) for `stratview index`
  target_link_libraries(stratview_cli PRIVATE stratview_vision)
  target_compile_definitions(stratview_cli PRIVATE STRATVIEW_CLI_VISION=1)
endif()
install(TARGETS stratview_cli RUNTIME DESTINATION bin COMPONENT dev)
# `pip install .` puts the same executable on the environment's PATH (scikit-build-core's
# scripts directory, i.e. .venv/bin/stratview).
if(DEFINED SKBUILD_SCRIPTS_DIR)
  install(TARGETS stratview_cli RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR} COMPONENT python)
endif()
