cmake_minimum_required(VERSION 3.18)
project(stratview VERSION 0.1.0 DESCRIPTION "Stratified multi-view geometry" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRATVIEW_BUILD_TESTS "Build the C++ tests (gtest + ctest)" ON)
option(STRATVIEW_BUILD_PYTHON "Build the pybind11 module stratview._core" OFF)
option(STRATVIEW_BUILD_VISION "Build stratview::vision (OpenCV adapters)" ON)
option(STRATVIEW_BUILD_COLMAP_PLUGIN "Build stratview::colmap (COLMAP formats, SQLite3)" ON)
option(STRATVIEW_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(STRATVIEW_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(STRATVIEW_FUZZ "Link the fuzz targets with libFuzzer (Clang only)" OFF)

if(STRATVIEW_FUZZ)
  # Coverage instrumentation for everything the fuzz targets reach (the targets add -fsanitize=fuzzer).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(STRATVIEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
# Debian's Ceres config (its SuiteSparse targets, through FindBLAS) names ATLAS's own libraries
# (libf77blas, libatlas) beside libblas: loaded first, they supply dgemm & co. to CHOLMOD whatever
# BLAS the system selects. Without them BLAS comes through libblas.so.3 / liblapack.so.3, the
# system's alternative: OpenBLAS from scripts/setup.sh, with which the supernodal factorizations of
# large adjustments run 2-3x faster than with Debian's generic ATLAS build (the 1000-camera upgrade
# benchmark's projective iterations 1.7 -> 0.7 s).
foreach(_t Ceres::ceres SuiteSparse::CHOLMOD SuiteSparse::SPQR SuiteSparse::Config
        CXSparse::CXSparse BLAS::BLAS LAPACK::LAPACK)
  if(TARGET ${_t})
    get_target_property(_links ${_t} INTERFACE_LINK_LIBRARIES)
    if(_links)
      list(FILTER _links EXCLUDE REGEX "lib(f77blas|atlas)\\.(so|a)$")
      set_target_properties(${_t} PROPERTIES INTERFACE_LINK_LIBRARIES "${_links}")
    endif()
  endif()
endforeach()

set(STRATVIEW_PC_COLMAP_LIB "")
if(STRATVIEW_BUILD_COLMAP_PLUGIN)
  set(STRATVIEW_PC_COLMAP_LIB " -lstratview_colmap_c")
endif()
add_subdirectory(core)
if(STRATVIEW_BUILD_COLMAP_PLUGIN)
  add_subdirectory(colmap_plugin)
endif()
if(STRATVIEW_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(STRATVIEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATVIEW_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# ---- install / export: find_package(stratview) from another project ----
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)
set(STRATVIEW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stratview)
install(EXPORT stratviewTargets NAMESPACE stratview:: DESTINATION ${STRATVIEW_CMAKE_DIR}
        COMPONENT dev)
configure_package_config_file(cmake/stratviewConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/stratviewConfig.cmake INSTALL_DESTINATION ${STRATVIEW_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stratviewConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stratviewConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/stratviewConfigVersion.cmake
        DESTINATION ${STRATVIEW_CMAKE_DIR} COMPONENT dev)
