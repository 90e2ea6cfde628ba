#include "certify/ladder/ladder.hpp"

#include "certify/arb/ball_patch.hpp"
#include "certify/exact/rational_patch.hpp"

namespace algvor {

bool precision_may_decide(const Patch& p) {
    bool pos = false, neg = false;
    for (double c : p.c) {
        if (c > 0)
            pos = true;
        else if (c < 0)
            neg = true;
        else
            return false; // a zero midpoint: the exact coefficient may be 0, or of either sign
    }
    return pos != neg;
}

bool precision_may_decide_difference(const Patch& a, const Patch& b) {
    if (a.nvars != b.nvars || a.deg != b.deg)
        return precision_may_decide(sub(a, b));
    bool pos = false, neg = false;
    for (std::size_t k = 0; k < a.c.size(); ++k) {
        const double d = a.c[k] - b.c[k]; // its sign is exact (Sterbenz, or no cancellation)
        if (d > 0)
            pos = true;
        else if (d < 0)
            neg = true;
        else
            return false;
    }
    return pos != neg;
}

namespace {

// Some coefficient certainly positive and another certainly negative: the exact control grid
// has both signs too, and no precision (nor the exact rung) can give the box one sign.
bool certainly_mixed(const BallPatch& b) {
    bool pos = false, neg = false;
    for (const Ball& v : b.c) {
        pos = pos || arb_is_positive(v.get()) != 0;
        neg = neg || arb_is_negative(v.get()) != 0;
    }
    return pos && neg;
}

} // namespace

Sign ladder_sign(const Polynomial& p, const Box& box, int axis, const LadderOptions& opt,
                 LadderCounts& counts, Interval* bounds) {
    auto decided = [](Sign s) { return s == Sign::positive || s == Sign::negative; };
    int level = 0;
    for (long prec = opt.first_prec; prec <= opt.max_prec; prec *= 2, ++level) {
        BallPatch b = ball_from_power(p, box, prec);
        if (axis >= 0)
            b = ball_derivative(b, axis, exact_width(box, axis), prec);
        const Sign s = ball_sign(b);
        if (decided(s)) {
            if (bounds)
                *bounds = {ball_min_bound(b), ball_max_bound(b)};
            ++counts.ball;
            ++counts.by_prec[level < 8 ? level : 7];
            return s;
        }
        if (certainly_mixed(b)) {
            ++counts.undecided;
            return Sign::unknown;
        }
    }
    if (opt.exact) {
        RationalPatch r = exact_from_power(p, box);
        if (axis >= 0)
            r = exact_derivative(r, axis, exact_width(box, axis));
        const Sign s = exact_sign(r);
        if (decided(s)) {
            if (bounds)
                *bounds = {exact_min_coefficient(r).to_double_down(),
                           exact_max_coefficient(r).to_double_up()};
            ++counts.exact;
            return s;
        }
    }
    ++counts.undecided;
    return Sign::unknown;
}

} // namespace algvor
