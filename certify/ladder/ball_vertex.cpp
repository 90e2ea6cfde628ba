#include "certify/ladder/ball_vertex.hpp"

#include "certify/arb_compat.hpp"

namespace algvor {

namespace {

// RAII for a handful of arb_t.
struct Balls {
    arb_t v[9];
    Balls() {
        for (auto& b : v)
            arb_init(b);
    }
    ~Balls() {
        for (auto& b : v)
            arb_clear(b);
    }
    Balls(const Balls&) = delete;
    Balls& operator=(const Balls&) = delete;
};

double mid_double(const arb_t x) {
    return arf_get_d(arb_midref(x), ARF_RND_NEAR);
}

double rad_up(const arb_t x) {
    // |mid - double(mid)| + rad, rounded up.
    arb_t d;
    arb_init(d);
    arb_set_d(d, mid_double(x));
    arb_sub(d, d, x, 128);
    arf_t m;
    arf_init(m);
    arb_get_abs_ubound_arf(m, d, 53);
    const double r = arf_get_d(m, ARF_RND_UP);
    arf_clear(m);
    arb_clear(d);
    return r;
}

} // namespace

std::optional<BallPoint> ball_line_intersection(const std::array<Rational, 3>& l1,
                                                const std::array<Rational, 3>& l2) {
    for (const long prec : {128L, 256L, 512L}) {
        Balls b; // a1 b1 c1 a2 b2 c2 det t u
        for (int k = 0; k < 3; ++k) {
            arb_set_fmpq(b.v[k], l1[std::size_t(k)].get(), prec);
            arb_set_fmpq(b.v[3 + k], l2[std::size_t(k)].get(), prec);
        }
        arb_t& det = b.v[6];
        arb_t& t = b.v[7];
        arb_t& u = b.v[8];
        arb_mul(det, b.v[0], b.v[4], prec);
        arb_mul(t, b.v[3], b.v[1], prec);
        arb_sub(det, det, t, prec);
        if (arb_contains_zero(det))
            continue;
        // (v_p v_q - v_r v_s) / det into coordinate k of the answer.
        BallPoint p;
        auto coordinate = [&](int k, int i, int j, int m, int n) {
            arb_mul(t, b.v[i], b.v[j], prec);
            arb_mul(u, b.v[m], b.v[n], prec);
            arb_sub(t, t, u, prec);
            arb_div(t, t, det, prec);
            p.mid[std::size_t(k)] = mid_double(t);
            p.rad[std::size_t(k)] = rad_up(t);
        };
        coordinate(0, 1, 5, 4, 2); // x = (b1 c2 - b2 c1) / det
        coordinate(1, 3, 2, 0, 5); // y = (a2 c1 - a1 c2) / det
        return p;
    }
    return std::nullopt;
}

} // namespace algvor
