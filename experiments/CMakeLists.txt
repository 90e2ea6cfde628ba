# algvor experiments and benchmarks (google-benchmark; found by the top level).
#   bench_kernels   Google Benchmark of the algebra kernels
#   table1          the paper's Table 1 beside ours (papers/emm2013/)
#   figures         the paper's Figures 1 and 5, an Apollonius diagram and one of ellipses
#   bench_diagram   scaling beyond the paper (fresh processes, peak memory) and CGAL ratios
#   paper_readings  the readings of Algorithms 1-2 against Table 1's boxes (DISCUSSION.md)
# scripts/reproduce.sh runs the last three and assembles papers/emm2013/REPRODUCTION.md.

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_kernels.cpp)
    # bench_kernels.cpp provides its own main (BENCHMARK_MAIN()).
    add_executable(bench_kernels bench_kernels.cpp)
    target_link_libraries(bench_kernels PRIVATE benchmark::benchmark algvor::certify)
    algvor_set_warnings(bench_kernels)
endif()

if(TARGET algvor::core)
    # What the reproduction programs share (machine record, the paper's data, timed runs).
    string(TOUPPER "${CMAKE_BUILD_TYPE}" _exp_bt)
    add_library(algvor_experiments STATIC harness.cpp)
    target_link_libraries(algvor_experiments PUBLIC algvor::core)
    target_compile_definitions(algvor_experiments PRIVATE
        ALGVOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        ALGVOR_BENCH_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_exp_bt}}"
        ALGVOR_CLI_EXE="$<TARGET_FILE:algvor>")
    unset(_exp_bt)
    # cli_refusal runs the command line: build it first.
    add_dependencies(algvor_experiments algvor)
    algvor_set_warnings(algvor_experiments)
    foreach(_exp table1 figures paper_readings)
        if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_exp}.cpp)
            add_executable(${_exp} ${_exp}.cpp)
            target_link_libraries(${_exp} PRIVATE algvor_experiments)
            algvor_use_allocator(${_exp})
            algvor_set_warnings(${_exp})
        endif()
    endforeach()
    unset(_exp)
endif()

# bench_diagram: scaling beyond the paper and CGAL ratios (CGAL, header-only, is an optional
# baseline here and never a dependency of the library).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_diagram.cpp AND TARGET algvor_experiments)
    add_executable(bench_diagram bench_diagram.cpp)
    target_link_libraries(bench_diagram PRIVATE algvor_experiments)
    algvor_use_allocator(bench_diagram)
    algvor_set_warnings(bench_diagram)
    find_package(CGAL QUIET)
    if(CGAL_FOUND)
        target_link_libraries(bench_diagram PRIVATE CGAL::CGAL GMP::GMP MPFR::MPFR)
        target_compile_definitions(bench_diagram PRIVATE ALGVOR_BENCH_CGAL=1)
    else()
        target_compile_definitions(bench_diagram PRIVATE ALGVOR_BENCH_CGAL=0)
    endif()
endif()

# `--paper` against an independent run of Algorithms 1-2 (paper_readings --check: its boxes,
# leaves and graph_boxes must be the literal reading's). Label `experiments`; a few seconds.
if(TARGET paper_readings AND ALGVOR_BUILD_TESTS)
    add_test(NAME experiments.paper_readings_check
        COMMAND paper_readings --types point,anisotropic,lp4 --n 50,100 --seeds 2 --check)
    set_tests_properties(experiments.paper_readings_check PROPERTIES LABELS experiments TIMEOUT 300)
endif()
