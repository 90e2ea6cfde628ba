# Tests of algvor::certify: ball and exact patches against the exact oracle, resultants.
foreach(_test IN ITEMS ball_test ball_patch_test rational_patch_test resultant_test)
    algvor_add_test(NAME certify.${_test}
        SOURCES ${_test}.cpp
        LABELS certify
        DEPS algvor::certify)
endforeach()
