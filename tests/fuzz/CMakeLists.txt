# Fuzz targets, one per COLMAP reader (LLVMFuzzerTestOneInput). With Clang and
# -DSTRATVIEW_FUZZ=ON they link libFuzzer (coverage-guided, run them by hand:
#   build/fuzz/tests/fuzz/fuzz_images_bin -max_total_time=600 data/fuzz/images_bin).
# Otherwise each links the stand-alone mutation driver (fuzz_driver.cc) and ctest runs it on the
# seed corpus in data/fuzz/ with a fixed seed — under the sanitizer build that is a memory-safety
# check of every reader on every test run.
set(STRATVIEW_FUZZ_TARGETS cameras_bin images_bin points3d_bin rigs_bin frames_bin model_text database index)
if(STRATVIEW_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRATVIEW_FUZZ=ON needs Clang (libFuzzer); configure with CXX=clang++")
endif()
# Mutations per target and test run; the sanitizer build runs fewer (it is ~20× slower).
if(STRATVIEW_SANITIZE)
  set(STRATVIEW_FUZZ_RUNS 10000)
else()
  set(STRATVIEW_FUZZ_RUNS 200000)
endif()
foreach(t IN LISTS STRATVIEW_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_link_libraries(fuzz_${t} PRIVATE stratview::colmap)
  if(STRATVIEW_FUZZ)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${t} PRIVATE fuzz_driver.cc)
    set(runs ${STRATVIEW_FUZZ_RUNS})
    if(t STREQUAL "database" OR t STREQUAL "model_text" OR t STREQUAL "index")
      math(EXPR runs "${runs} / 10")  # file-backed targets: each run writes and reopens files
    endif()
    add_test(NAME fuzz_${t} COMMAND fuzz_${t} -runs=${runs} -seed=1 ${PROJECT_SOURCE_DIR}/data/fuzz/${t})
  endif()
endforeach()
