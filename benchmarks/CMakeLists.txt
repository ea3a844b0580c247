find_package(benchmark REQUIRED)
add_executable(stratview_benchmarks two_view_benchmark.cc)
target_link_libraries(stratview_benchmarks PRIVATE stratview::core benchmark::benchmark_main)
