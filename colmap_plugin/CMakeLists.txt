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
