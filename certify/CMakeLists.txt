# algvor::certify - the escalation ladder: the Bernstein patch operations over Arb balls at a
# chosen precision and over exact rationals (both by instantiating algebra's generic
# kernels), and exact elimination (resultants, discriminants, gcds over Q).
algvor_library(NAME algvor_certify EXPORT_NAME certify
    SOURCES
        arb/ball.cpp
        arb/ball_patch.cpp
        exact/rational_patch.cpp
        exact/resultant.cpp
        exact/implicitize.cpp
        exact/algebraic_point.cpp
        exact/apollonius.cpp
        ladder/ladder.cpp
        ladder/line_roots.cpp
        ladder/ball_vertex.cpp
        ladder/ball_krawczyk.cpp
    DEPS algvor::algebra Arb::Arb MPFR::MPFR
    HEADERS certify)
