# Whole-pipeline tests (label `pipeline`): random and constructed scenes through
# compute_diagram, checked against the exact fields and, where CGAL is installed, against
# CGAL's exact Delaunay and regular triangulations (CGAL is a test oracle only; the library
# never links it). Run them in a Release build: ctest -L pipeline.
set(_pipeline_tests tiling_test topology_test invariance_test coincident_test lp8_test
    implicit_tie_test ball_vertex_test thin_cell_test boundary_edge_test
    tied_line_test tied_curved_test corner_vertex_test qa4_test short_edge_test
    touching_test near_equal_fields_test)
foreach(_test IN LISTS _pipeline_tests)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_test}.cpp)
        algvor_add_test(NAME pipeline.${_test}
            SOURCES ${_test}.cpp
            LABELS pipeline
            DEPS algvor::core
            TIMEOUT 900)
    endif()
endforeach()
unset(_pipeline_tests)

# The GeoJSON comparison of the invariance test needs the writer.
if(TARGET pipeline.invariance_test AND EXISTS ${PROJECT_SOURCE_DIR}/src/io/geojson.cpp)
    target_compile_definitions(pipeline.invariance_test PRIVATE ALGVOR_TEST_GEOJSON=1)
endif()

find_package(CGAL QUIET)
if(CGAL_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cgal_test.cpp)
    algvor_add_test(NAME pipeline.cgal_test
        SOURCES cgal_test.cpp
        LABELS pipeline cgal
        DEPS algvor::core CGAL::CGAL GMP::GMP MPFR::MPFR
        TIMEOUT 900)
    # GCC 12 warns inside Boost.Tuple for CGAL's Weighted_point_2 (maybe-uninitialized, a
    # false positive in a system header instantiated here); keep -Werror builds working.
    target_compile_options(pipeline.cgal_test PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
elseif(NOT CGAL_FOUND)
    message(STATUS "algvor: CGAL not found, pipeline.cgal_test is not built")
endif()

if(CGAL_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/degenerate_test.cpp)
    algvor_add_test(NAME pipeline.degenerate_test
        SOURCES degenerate_test.cpp
        LABELS pipeline cgal
        DEPS algvor::core CGAL::CGAL GMP::GMP MPFR::MPFR
        TIMEOUT 900)
    target_compile_options(pipeline.degenerate_test PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

# Circle (Apollonius) scenes against CGAL's Apollonius_graph_2.
if(CGAL_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apollonius_test.cpp)
    algvor_add_test(NAME pipeline.apollonius_test
        SOURCES apollonius_test.cpp
        LABELS pipeline cgal
        DEPS algvor::core CGAL::CGAL GMP::GMP MPFR::MPFR
        TIMEOUT 900)
    target_compile_options(pipeline.apollonius_test PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

# Ellipse and support-curve diagrams against the verifier's parametrization oracle.
algvor_add_test(NAME pipeline.implicit_verify_test
    SOURCES implicit_verify_test.cpp
    LABELS pipeline
    DEPS algvor::core
    TIMEOUT 900)

# An implicit field tied with one of another kind on a split line (the review's impl_lin.json
# and impl_cone_vs_circle.json, which ran without end): a hang fails it by the timeout.
algvor_add_test(NAME pipeline.implicit_mixed_tie_test
    SOURCES implicit_mixed_tie_test.cpp
    LABELS pipeline
    DEPS algvor::core
    TIMEOUT 120)

# The late review's scenes that ran for minutes or without end (/work/notes/review-repro-1225/
# late: dbl.json, gz0.json, off2.json): a hang fails it by the timeout. Its command-line cases
# run the real `algvor` binary.
algvor_add_test(NAME pipeline.late_hang_test
    SOURCES late_hang_test.cpp
    LABELS pipeline
    DEPS algvor::core
    TIMEOUT 120)
if(TARGET pipeline.late_hang_test AND TARGET algvor)
    add_dependencies(pipeline.late_hang_test algvor)
    target_compile_definitions(pipeline.late_hang_test PRIVATE ALGVOR_EXE="$<TARGET_FILE:algvor>")
endif()
