find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE STRATVIEW_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cc)
list(FILTER STRATVIEW_CORE_TESTS EXCLUDE REGEX ".*/core/vision/.*")
add_executable(stratview_core_tests ${STRATVIEW_CORE_TESTS})
target_include_directories(stratview_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(stratview_core_tests PRIVATE STRATVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(stratview_core_tests PRIVATE stratview::core GTest::gtest_main)
if(STRATVIEW_SANITIZE)
  target_compile_definitions(stratview_core_tests PRIVATE STRATVIEW_SANITIZER_BUILD=1)
endif()
gtest_discover_tests(stratview_core_tests DISCOVERY_TIMEOUT 60)

if(STRATVIEW_BUILD_VISION)
  file(GLOB_RECURSE STRATVIEW_VISION_TESTS CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/core/vision/*_test.cc)
  add_executable(stratview_vision_tests ${STRATVIEW_VISION_TESTS})
  target_link_libraries(stratview_vision_tests PRIVATE stratview::vision GTest::gtest_main)
  gtest_discover_tests(stratview_vision_tests DISCOVERY_TIMEOUT 60)
endif()

if(STRATVIEW_BUILD_COLMAP_PLUGIN)
  file(GLOB_RECURSE STRATVIEW_COLMAP_TESTS CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/colmap/*_test.cc)
  add_executable(stratview_colmap_tests ${STRATVIEW_COLMAP_TESTS})
  target_link_libraries(stratview_colmap_tests PRIVATE stratview::colmap GTest::gtest_main)
  target_compile_definitions(stratview_colmap_tests PRIVATE STRATVIEW_CLI="$<TARGET_FILE:stratview_cli>")
  add_dependencies(stratview_colmap_tests stratview_cli)
  gtest_discover_tests(stratview_colmap_tests DISCOVERY_TIMEOUT 60)
  add_subdirectory(fuzz)
endif()

# The areas' includes follow their declared dependencies (core/CMakeLists.txt).
add_test(NAME layering
         COMMAND ${CMAKE_COMMAND} -DLAYERS=${PROJECT_BINARY_DIR}/stratview_layers.cmake
                 -DSOURCE=${PROJECT_SOURCE_DIR}/core/stratview -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)

# Formatting (.clang-format) of every C and C++ file; clang-format comes with scripts/setup.sh.
find_program(STRATVIEW_CLANG_FORMAT NAMES clang-format clang-format-14)
if(STRATVIEW_CLANG_FORMAT AND NOT STRATVIEW_SANITIZE)
  add_test(NAME format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${STRATVIEW_CLANG_FORMAT} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
elseif(NOT STRATVIEW_SANITIZE)
  message(WARNING "clang-format not found: the format test is not run (scripts/setup.sh installs it)")
endif()

# A separate project must be able to find_package(stratview) from an install tree.
if(NOT STRATVIEW_SANITIZE)
  add_test(NAME consumer_find_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
endif()

# The C API from C99 (strict): every entry point, bad input included (also under ASan).
if(STRATVIEW_BUILD_COLMAP_PLUGIN)
  enable_language(C)
  add_executable(stratview_c_api_test c/c_api_test.c)
  set_target_properties(stratview_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(stratview_c_api_test PRIVATE -Wall -Wextra -Werror -pedantic)
  target_link_libraries(stratview_c_api_test PRIVATE stratview_colmap_c m)
  add_test(NAME c_api COMMAND stratview_c_api_test ${CMAKE_CURRENT_BINARY_DIR})
  if(NOT STRATVIEW_SANITIZE)
    # The installed library through pkg-config, from a plain C compiler.
    add_test(NAME consumer_c_pkg_config
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_c.sh ${CMAKE_BINARY_DIR}
                     ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
  endif()
endif()
