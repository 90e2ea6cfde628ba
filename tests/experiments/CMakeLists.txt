# Tests of the reproduction harness (experiments/): quick_test runs the real `table1 --quick`,
# `figures` and `bench_diagram --quick` binaries (named by ALGVOR_TABLE1_EXE,
# ALGVOR_FIGURES_EXE and ALGVOR_BENCH_EXE) and checks their
# outputs against papers/emm2013/ and against invariants of the diagrams. Label `experiments`;
# it takes about half a minute (the l_8 scene of 50 sites dominates).
algvor_add_test(NAME experiments.quick_test
    SOURCES quick_test.cpp
    LABELS experiments
    DEPS nlohmann_json::nlohmann_json
    TIMEOUT 600)
add_dependencies(experiments.quick_test table1 figures bench_diagram)
target_compile_definitions(experiments.quick_test PRIVATE
    ALGVOR_TABLE1_EXE="$<TARGET_FILE:table1>"
    ALGVOR_FIGURES_EXE="$<TARGET_FILE:figures>"
    ALGVOR_BENCH_EXE="$<TARGET_FILE:bench_diagram>"
    ALGVOR_EXPECT_JEMALLOC=$<STREQUAL:${ALGVOR_ALLOCATOR},jemalloc>)
