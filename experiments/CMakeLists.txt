# algvor experiments and benchmarks (google-benchmark; found by the top level).
# Stub: each experiment is added once its source exists.

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_kernels.cpp)
    # bench_kernels.cpp provides its own main (BENCHMARK_MAIN()).
    add_executable(bench_kernels bench_kernels.cpp)
    target_link_libraries(bench_kernels PRIVATE benchmark::benchmark algvor::certify)
    algvor_set_warnings(bench_kernels)
endif()

# bench_diagram: whole diagrams beside the paper's Table 1 and CGAL (a plain main; CGAL,
# header-only, is an optional baseline here and never a dependency of the library).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_diagram.cpp AND TARGET algvor::core)
    add_executable(bench_diagram bench_diagram.cpp)
    target_link_libraries(bench_diagram PRIVATE algvor::core)
    algvor_set_warnings(bench_diagram)
    string(TOUPPER "${CMAKE_BUILD_TYPE}" _bench_bt)
    target_compile_definitions(bench_diagram PRIVATE
        ALGVOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        ALGVOR_BENCH_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bench_bt}}")
    unset(_bench_bt)
    find_package(CGAL QUIET)
    if(CGAL_FOUND)
        target_link_libraries(bench_diagram PRIVATE CGAL::CGAL GMP::GMP MPFR::MPFR)
        target_compile_definitions(bench_diagram PRIVATE ALGVOR_BENCH_CGAL=1)
    else()
        target_compile_definitions(bench_diagram PRIVATE ALGVOR_BENCH_CGAL=0)
    endif()
endif()
