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
# assume round-to-nearest. (No FMA contraction either: the whole project is compiled with
# -ffp-contract=off, top-level CMakeLists.txt.)
target_compile_options(algvor_algebra PRIVATE -frounding-math)
# -O3 makes the small de Casteljau loops slower (BM_split/2: 85 ns at -O3, 64 ns at -O2;
# BM_split/8: 619 vs 352 ns, measured with g++ 12): Release builds this library at -O2.
target_compile_options(algvor_algebra PRIVATE $<$<CONFIG:Release>:-O2>)
