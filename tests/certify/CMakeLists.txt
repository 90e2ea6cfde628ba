# Tests of algvor::certify: ball and exact patches against the exact oracle, resultants,
# offset implicitization, the ladder.
foreach(_test IN ITEMS ball_test ball_patch_test rational_patch_test resultant_test
                     implicitize_test ladder_test line_roots_test algebraic_point_test
                     ball_krawczyk_test apollonius_test)
    algvor_add_test(NAME certify.${_test}
        SOURCES ${_test}.cpp
        LABELS certify
        DEPS algvor::certify)
endforeach()
