# algvor experiments and benchmarks (google-benchmark; found by the top level).
# Stub: each experiment is added once its source exists.

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_kernels.cpp)
    # bench_kernels.cpp provides its own main (BENCHMARK_MAIN()).
    add_executable(bench_kernels bench_kernels.cpp)
    target_link_libraries(bench_kernels PRIVATE benchmark::benchmark algvor::certify)
    algvor_set_warnings(bench_kernels)
endif()
