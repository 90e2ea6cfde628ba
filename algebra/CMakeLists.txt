# algvor::algebra - numbers and polynomials: double enclosures, intervals, tensor Bernstein
# patches, univariate root isolation, exact rationals and FLINT polynomials.
algvor_library(NAME algvor_algebra EXPORT_NAME algebra
    SOURCES
        numeric/interval.cpp
        exact/rational.cpp
        poly/polynomial.cpp
        bernstein/patch.cpp
        roots/isolate.cpp
    DEPS FLINT::FLINT GMP::GMP
    HEADERS algebra)
# The interval code runs under an UpwardRounding guard: forbid folding and reordering that
# assume round-to-nearest, and FMA contraction (results must not depend on the machine).
target_compile_options(algvor_algebra PRIVATE -frounding-math -ffp-contract=off)
