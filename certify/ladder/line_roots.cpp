#include "certify/ladder/line_roots.hpp"

#include "certify/arb/ball_patch.hpp"

#include <algorithm>
#include <optional>

namespace algvor {

Polynomial restrict_to_line(const Polynomial& p, int fixed_axis, const Rational& c) {
    if (p.nvars() != 2 || (fixed_axis != 0 && fixed_axis != 1))
        throw std::invalid_argument("restrict_to_line: a polynomial in x, y and an axis 0 or 1");
    const Grid<Rational> a = p.dense();
    const int free = 1 - fixed_axis;
    const Polynomial u = Polynomial::variable(1, 0);
    Polynomial q(1);
    for (int j = 0; j <= a.deg[std::size_t(free)]; ++j) {
        // The coefficient of u^j: sum over i of a(i, j) c^i (Horner in c).
        Rational s(0);
        for (int i = a.deg[std::size_t(fixed_axis)]; i >= 0; --i)
            s = s * c + (fixed_axis == 0 ? a.at(i, j) : a.at(j, i));
        if (s.sign() != 0)
            q = q + Polynomial(1, s) * u.pow(unsigned(j));
    }
    return q;
}

namespace {

constexpr int max_depth = 64;    // pieces of width 2^-64 of the interval, at most
constexpr int refine_bits = 44;  // enclosures refined to width 2^-44 or less
constexpr int max_refine = 1100; // exact bisections per root, at most

struct Piece {
    BallPatch b;
    Rational t0, t1;
    bool z0 = false, z1 = false; // q vanishes exactly at t0 / t1
    int depth = 0;
};

class Isolator {
  public:
    Isolator(const Polynomial& q, double lo, double hi)
        : q_(q), lo_(Rational::from_double(lo)), len_(Rational::from_double(hi) - lo_) {}

    /// The sign of q at the unit parameter t, exactly.
    int sign_at(const Rational& t) const {
        const Rational u = lo_ + t * len_;
        return q_.evaluate(&u).sign();
    }

    /// One precision: the roots, or nothing when some piece stayed undecided.
    std::optional<std::vector<LineRoot>> run(const Box& box, slong prec, bool z0, bool z1) {
        std::vector<LineRoot> roots;
        std::vector<Piece> stack;
        stack.push_back({ball_from_power(q_, box, prec), Rational(0), Rational(1), z0, z1, 0});
        while (!stack.empty()) {
            Piece p = std::move(stack.back());
            stack.pop_back();
            const std::size_t n = p.b.c.size();
            // Descartes on the coefficients, without an exact zero at an end (q = t r or
            // (1 - t) r there, and r's coefficients have the signs of the others).
            int variations = 0, last = 0;
            bool unclear = false;
            for (std::size_t k = p.z0 ? 1 : 0; k + (p.z1 ? 1 : 0) < n; ++k) {
                const arb_srcptr v = p.b.c[k].get();
                const int s = arb_is_positive(v) ? 1 : arb_is_negative(v) ? -1 : 0;
                if (s == 0) {
                    unclear = true;
                    break;
                }
                if (last != 0 && s != last)
                    ++variations;
                last = s;
            }
            if (!unclear && variations == 0)
                continue;
            if (!unclear && variations == 1) {
                roots.push_back(refine(p));
                continue;
            }
            if (p.depth >= max_depth)
                return std::nullopt;
            Piece a, b;
            ball_split(p.b, 0, prec, a.b, b.b);
            const Rational tm = (p.t0 + p.t1) / Rational(2);
            // The value at the split point: an exact zero there is a root of its own.
            const bool zm = arb_contains_zero(b.b.c[0].get()) && sign_at(tm) == 0;
            a.t0 = p.t0, a.t1 = tm, a.z0 = p.z0, a.z1 = zm, a.depth = p.depth + 1;
            b.t0 = tm, b.t1 = p.t1, b.z0 = zm, b.z1 = p.z1, b.depth = p.depth + 1;
            stack.push_back(std::move(b)); // a (lower t) is taken first; sorted below anyway
            stack.push_back(std::move(a));
            if (zm)
                roots.push_back({tm.to_double_down(), tm.to_double_up()});
        }
        std::sort(roots.begin(), roots.end(),
                  [](const LineRoot& x, const LineRoot& y) { return x.lo < y.lo; });
        return roots;
    }

  private:
    // Exact bisection of a piece with one sign variation: the sign just inside its low end
    // is that of its first nonzero coefficient. It goes on until the enclosure is narrow and
    // has left both ends of the piece (the root is not on them), so that the enclosures of
    // neighbouring pieces do not touch; a root nearer an end than 2^-max_refine stays
    // touching it (the caller sees the contact).
    LineRoot refine(const Piece& p) const {
        Rational t0 = p.t0, t1 = p.t1;
        const int s0 = arb_is_positive(p.b.c[p.z0 ? 1 : 0].get()) ? 1 : -1;
        const Rational tol = Rational(1, 1UL << refine_bits);
        for (int step = 0; step < max_refine && (tol < t1 - t0 || t0 == p.t0 || t1 == p.t1);
             ++step) {
            const Rational tm = (t0 + t1) / Rational(2);
            const int s = sign_at(tm);
            if (s == 0) {
                t0 = t1 = tm;
                break;
            }
            (s == s0 ? t0 : t1) = tm;
        }
        return {t0.to_double_down(), t1.to_double_up()};
    }

    const Polynomial& q_;
    Rational lo_, len_;
};

} // namespace

LineRoots ladder_roots(const Polynomial& q, double lo, double hi, const LadderOptions& opt,
                       LadderCounts& counts) {
    if (q.nvars() != 1 || !(lo < hi))
        throw std::invalid_argument("ladder_roots: a polynomial in one variable and lo < hi");
    LineRoots out;
    if (q.is_zero()) {
        ++counts.undecided;
        return out;
    }
    Isolator iso(q, lo, hi);
    out.zero_at_lo = iso.sign_at(Rational(0)) == 0;
    out.zero_at_hi = iso.sign_at(Rational(1)) == 0;
    const Box box{1, {lo, 0, 0}, {hi, 0, 0}};
    int level = 0;
    for (long prec = opt.first_prec; prec <= opt.max_prec; prec *= 2, ++level) {
        if (auto r = iso.run(box, prec, out.zero_at_lo, out.zero_at_hi)) {
            out.roots = std::move(*r);
            out.decided = true;
            ++counts.ball;
            ++counts.by_prec[level < 8 ? level : 7];
            return out;
        }
    }
    ++counts.undecided;
    return out;
}

} // namespace algvor
