# The core under AddressSanitizer + UBSan (preset debug-asan, ALGVOR_CORE_SMOKE_TESTS): what of
# src/ fits CI's time in a Debug (-O0) build. Label `sanitize` on all of them.
#
# - Some of tests/src, built from there under their own names (src.<name>, labels src and
#   sanitize): the leaves' lists, shared blocks and arena, the cells' record store, the two
#   paths of the leaf analysis, of the meshing and of the cells' assembly, the subdivision's
#   closed leaves (the code that places objects in raw storage, shares and frees blocks),
#   bisectors through box corners and the refusal of domains too narrow for their offset.
# - The command line (cli.<scene>, labels cli and sanitize): `algvor random`, `algvor diagram`
#   and `algvor verify` on small scenes of each kind of field (run_scene.cmake), and a
#   lattice of points whose cocircular vertices only the exact rung decides (its GeoJSON must
#   hold an `exact` vertex).
set(_sanitize_src_tests leaf_lists_test leaf_arena_test chunks_test leaf_zeros_test
    leaf_paths_test subdivision_closed_leaves_test mesh_paths_test cells_paths_test
    degenerate_filter_test field_terms_test corner_crossings_test domain_offset_test
    affine_side_tie_test)
foreach(_test IN LISTS _sanitize_src_tests)
    algvor_add_test(NAME src.${_test}
        SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../src/${_test}.cpp
        LABELS src sanitize
        DEPS algvor::core)
endforeach()
# leaf_lists_test and leaf_arena_test replace operator new(size_t) and delete (they count the
# allocations); under ASan, operator new(size_t, nothrow_t), which Catch2 calls, stays ASan's
# own instead of calling the replacement (as the standard's default does), and the replaced
# delete's free of such a block is reported as an alloc-dealloc mismatch that is none
# (measured on leaf_lists_test: at exit, in Catch2's test registry). That check is off for
# these two tests only.
set_tests_properties(src.leaf_lists_test src.leaf_arena_test PROPERTIES
    ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::alloc_dealloc_mismatch=0")

# cli.<name>: TYPE N SEED for `algvor random`, or SCENE (a file here); EXPECT: text that the
# diagram's GeoJSON must contain.
function(algvor_sanitize_scene NAME)
    cmake_parse_arguments(PARSE_ARGV 1 ARG "" "TYPE;N;SEED;SCENE;EXPECT" "")
    add_test(NAME cli.${NAME}
        COMMAND ${CMAKE_COMMAND}
            -DALGVOR_EXE=$<TARGET_FILE:algvor>
            -DNAME=${NAME} "-DTYPE=${ARG_TYPE}" "-DN=${ARG_N}" "-DSEED=${ARG_SEED}"
            "-DSCENE=${ARG_SCENE}" "-DEXPECT=${ARG_EXPECT}"
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_scene.cmake)
    set_tests_properties(cli.${NAME} PROPERTIES LABELS "cli;sanitize" TIMEOUT 600)
endfunction()

algvor_sanitize_scene(point TYPE point N 200 SEED 1)
algvor_sanitize_scene(power TYPE power N 100 SEED 1)
algvor_sanitize_scene(anisotropic TYPE anisotropic N 40 SEED 1)
algvor_sanitize_scene(lp4 TYPE lp4 N 30 SEED 1)
algvor_sanitize_scene(moebius TYPE moebius N 40 SEED 1)
algvor_sanitize_scene(circle TYPE circle N 30 SEED 1)
algvor_sanitize_scene(mixed TYPE mixed N 30 SEED 1)
algvor_sanitize_scene(lattice SCENE ${CMAKE_CURRENT_SOURCE_DIR}/lattice.json
    EXPECT "\"certificate\": \"exact\"")
unset(_sanitize_src_tests)
unset(_test)
