# The geometric core (Eigen + Ceres only; no OpenCV, no COLMAP): one static library per area of
# the stratification with its declared dependencies (docs/architecture.md), and stratview::core,
# the umbrella target that links them all.
set(STRATVIEW_AREAS base camera projective affine metric invariants recognition io)
set(STRATVIEW_DEPS_base)
set(STRATVIEW_DEPS_camera base)
set(STRATVIEW_DEPS_projective camera)
set(STRATVIEW_DEPS_affine projective)
set(STRATVIEW_DEPS_metric affine)
set(STRATVIEW_DEPS_invariants projective)
set(STRATVIEW_DEPS_recognition invariants)
set(STRATVIEW_DEPS_io base)
add_library(stratview_core INTERFACE)
add_library(stratview::core ALIAS stratview_core)
set_target_properties(stratview_core PROPERTIES EXPORT_NAME core)
set(STRATVIEW_AREA_TARGETS)
foreach(area IN LISTS STRATVIEW_AREAS)
  file(GLOB STRATVIEW_${area}_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stratview/${area}/*.cc)
  add_library(stratview_${area} STATIC ${STRATVIEW_${area}_SOURCES})
  add_library(stratview::${area} ALIAS stratview_${area})
  set_target_properties(stratview_${area} PROPERTIES EXPORT_NAME ${area})
  target_include_directories(stratview_${area} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
  target_compile_options(stratview_${area} PRIVATE -Wall -Wextra)
  foreach(dep IN LISTS STRATVIEW_DEPS_${area})
    target_link_libraries(stratview_${area} PUBLIC stratview_${dep})
  endforeach()
  target_link_libraries(stratview_core INTERFACE stratview_${area})
  list(APPEND STRATVIEW_AREA_TARGETS stratview_${area})
endforeach()
target_link_libraries(stratview_base PUBLIC Eigen3::Eigen Ceres::ceres)
# The metric stage's Gauss–Newton analysis factorises with CHOLMOD when Ceres brings it (its
# SuiteSparse target: the headers here, the library already in Ceres' link interface).
if(TARGET SuiteSparse::CHOLMOD)
  get_target_property(_cholmod_include SuiteSparse::CHOLMOD INTERFACE_INCLUDE_DIRECTORIES)
  if(_cholmod_include)
    target_include_directories(stratview_metric PRIVATE ${_cholmod_include})
    target_compile_definitions(stratview_metric PRIVATE STRATVIEW_HAVE_CHOLMOD)
  endif()
endif()
# The same map for the include check (tests: layering, cmake/check_layering.cmake).
set(STRATVIEW_LAYERS_FILE ${PROJECT_BINARY_DIR}/stratview_layers.cmake)
file(WRITE ${STRATVIEW_LAYERS_FILE} "set(STRATVIEW_AREAS ${STRATVIEW_AREAS})\n")
foreach(area IN LISTS STRATVIEW_AREAS)
  file(APPEND ${STRATVIEW_LAYERS_FILE} "set(STRATVIEW_DEPS_${area} ${STRATVIEW_DEPS_${area}})\n")
endforeach()
install(TARGETS stratview_core ${STRATVIEW_AREA_TARGETS} EXPORT stratviewTargets
        ARCHIVE DESTINATION lib COMPONENT dev LIBRARY DESTINATION lib COMPONENT dev)

# The layering, enforced: each area's archive, whole, linked into a shared object with only its
# declared dependencies and --no-undefined — a symbol of an area further up the ladder (an
# include that runs up) fails this link. (Not under the sanitizers: their runtimes' symbols are
# resolved only in executables.)
if(NOT STRATVIEW_SANITIZE AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layer_check.cc "// layering check (core/CMakeLists.txt)\n")
  foreach(area IN LISTS STRATVIEW_AREAS)
    add_library(stratview_layer_check_${area} SHARED ${CMAKE_CURRENT_BINARY_DIR}/layer_check.cc)
    add_dependencies(stratview_layer_check_${area} stratview_${area})
    set_target_properties(stratview_layer_check_${area} PROPERTIES LINK_DEPENDS $<TARGET_FILE:stratview_${area}>)
    target_link_options(stratview_layer_check_${area} PRIVATE LINKER:--no-undefined
                        LINKER:--whole-archive $<TARGET_FILE:stratview_${area}> LINKER:--no-whole-archive)
    foreach(dep IN LISTS STRATVIEW_DEPS_${area})
      target_link_libraries(stratview_layer_check_${area} PRIVATE stratview_${dep})
    endforeach()
    target_link_libraries(stratview_layer_check_${area} PRIVATE Eigen3::Eigen Ceres::ceres)
  endforeach()
endif()
install(DIRECTORY stratview DESTINATION include COMPONENT dev
        FILES_MATCHING PATTERN "*.h" PATTERN "vision" EXCLUDE PATTERN "model_ladder.h" EXCLUDE PATTERN "motion_geometry.h" EXCLUDE PATTERN "reprojection_costs.h" EXCLUDE PATTERN "projective_cost.h" EXCLUDE PATTERN "normalization.h" EXCLUDE
        PATTERN "quiet_ceres.h" EXCLUDE PATTERN "ceres_solver.h" EXCLUDE PATTERN "index_internal.h" EXCLUDE PATTERN "index_memory.h" EXCLUDE PATTERN "byte_io.h" EXCLUDE PATTERN "text_io.h" EXCLUDE
        PATTERN "ransac.h" EXCLUDE)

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
