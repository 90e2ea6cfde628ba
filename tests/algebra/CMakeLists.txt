# Tests of algvor::algebra, one executable per source family (tests mirror sources):
# randomized containment checks against the exact oracle in oracle.hpp (RationalArith
# kernels, FLINT polynomials), seeded by Catch's --rng-seed.
foreach(_test IN ITEMS rational_test interval_test polynomial_test kernel_test patch_test
                      isolate_test split_half_test)
    algvor_add_test(NAME algebra.${_test}
        SOURCES ${_test}.cpp
        LABELS algebra
        DEPS algvor::algebra)
endforeach()
