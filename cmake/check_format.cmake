# ctest `format`: every C and C++ file of the repository is as clang-format (the repository's
# .clang-format: Google, 100 columns) leaves it.
#   cmake -DCLANG_FORMAT=/usr/bin/clang-format -DSOURCE=<repo> -P check_format.cmake
cmake_minimum_required(VERSION 3.18)
set(files)
foreach(dir core colmap_plugin python tests benchmarks)
  file(GLOB_RECURSE found ${SOURCE}/${dir}/*.h ${SOURCE}/${dir}/*.cc ${SOURCE}/${dir}/*.c)
  list(APPEND files ${found})
endforeach()
list(LENGTH files n)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror --style=file ${files}
                WORKING_DIRECTORY ${SOURCE} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${err}\nnot formatted: run clang-format -i on the files above (.clang-format)")
endif()
message(STATUS "format: ${n} files as clang-format leaves them")
