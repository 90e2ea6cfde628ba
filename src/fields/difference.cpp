#include "src/fields/difference.hpp"

#include "algebra/numeric/rounding.hpp"
#include "certify/ladder/line_roots.hpp"
#include "src/fields/implicit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace algvor {

namespace {

int sign_of(const Interval& v) {
    return v.lo > 0 ? 1 : v.hi < 0 ? -1 : 0;
}

} // namespace

Interval difference_value(const Field& a, const Field& b, double x, double y) {
    const Interval va = a.value(x, y), vb = b.value(x, y);
    UpwardRounding guard;
    return isub(va, vb);
}

namespace {

// The mean-value form at the centre, from the fields' enclosures.
BoxEnclosure combine(const BoxEnclosure& ea, const BoxEnclosure& eb, const Box& box) {
    const std::array<double, 2> m = box_centre(box);
    UpwardRounding guard;
    const Interval dm = isub(ea.centre_value, eb.centre_value);
    BoxEnclosure out;
    out.gradient = {isub(ea.gradient[0], eb.gradient[0]), isub(ea.gradient[1], eb.gradient[1])};
    out.centre_value = dm;
    // Mean-value form: box - m taken from the (rounded) centre to the box's ends, exactly
    // enclosed by interval subtraction.
    Interval mv = dm;
    for (int k = 0; k < 2; ++k) {
        const Interval off = isub(Interval{box.lo[std::size_t(k)], box.hi[std::size_t(k)]},
                                  Interval::point(m[k]));
        if (off.lo != 0 || off.hi != 0)
            mv = iadd(mv, imul(out.gradient[std::size_t(k)], off));
    }
    const Interval hull = isub(ea.range, eb.range);
    out.range = {std::max(mv.lo, hull.lo), std::min(mv.hi, hull.hi)};
    if (!(out.range.lo <= out.range.hi)) // NaN from infinite enclosures: keep the hull
        out.range = hull;
    return out;
}

} // namespace

BoxEnclosure enclose_difference(const Field& a, const Field& b, const Box& box) {
    return combine(a.enclose(box), b.enclose(box), box);
}

const BoxEnclosure& DifferencesOnBox::entry(int site) {
    for (const Entry& e : entries_)
        if (e.site == site)
            return e.e;
    entries_.push_back({site, fs_.fields[std::size_t(site)]->enclose(box_)});
    return entries_.back().e;
}

BoxEnclosure DifferencesOnBox::operator()(int site_a, int site_b) {
    const BoxEnclosure ea = entry(site_a); // a copy: the second lookup may grow the vector
    return combine(ea, entry(site_b), box_);
}

bool rounding_noise(const Patch& d) {
    const double r = 0x1p8 * d.rad;
    for (const double c : d.c)
        if (!(std::fabs(c) < r))
            return false;
    return true;
}

Patch exact_difference(const Field& a, const Field& b, const Box& box, std::array<int, 3> deg) {
    if (!a.polynomial_patches() || !b.polynomial_patches() || a.exact().nvars() != 2 ||
        b.exact().nvars() != 2)
        throw std::invalid_argument("exact_difference: two explicit fields are needed");
    return from_power(a.exact() - b.exact(), box, deg);
}

bool tied_on_line(const Field& a, const Field& b, int fixed_axis, double c) {
    if (a.polynomial_patches() && b.polynomial_patches()) {
        // Explicit fields: the exact difference restricted to the line (c is a double, so
        // exactly rational) is the zero polynomial.
        const Polynomial &pa = a.exact(), &pb = b.exact();
        if (pa.nvars() != 2 || pb.nvars() != 2)
            return false;
        const Rational rc = Rational::from_double(c);
        return (restrict_to_line(pa, fixed_axis, rc) - restrict_to_line(pb, fixed_axis, rc))
            .is_zero();
    }
    const auto* ia = dynamic_cast<const ImplicitField*>(&a);
    const auto* ib = dynamic_cast<const ImplicitField*>(&b);
    return ia && ib && ia->mirror_of(*ib, fixed_axis, c);
}

bool tied_on_segment(const Field& a, const Field& b, int fixed_axis, double c, double lo,
                     double hi) {
    if (tied_on_line(a, b, fixed_axis, c))
        return true;
    const auto* ia = dynamic_cast<const ImplicitField*>(&a);
    const ImplicitField* g = ia ? ia : dynamic_cast<const ImplicitField*>(&b);
    if (!g || !std::isfinite(c) || !(lo <= hi) || (fixed_axis != 0 && fixed_axis != 1))
        return false;
    const Field& other = ia ? b : a;
    // Both fields' ranges over the segment, and their hull: the window.
    auto range = [&](const Field& f) {
        const Patch p = f.on_segment(fixed_axis, c, lo, hi);
        Interval r;
        bounds(p, r.lo, r.hi);
        return r;
    };
    const Interval ra = range(*g), rb = range(other);
    const Interval w{std::min(ra.lo, rb.lo), std::max(ra.hi, rb.hi)};
    Box seg{2, {0, 0, 0}, {0, 0, 0}};
    seg.lo[std::size_t(fixed_axis)] = seg.hi[std::size_t(fixed_axis)] = c;
    seg.lo[std::size_t(1 - fixed_axis)] = lo;
    seg.hi[std::size_t(1 - fixed_axis)] = hi;
    if (g->one_root_in(seg, w))
        return g->roots_shared_on_line(other, fixed_axis, c);
    // A multiple root of g along the line (gz0.json: z^2 - x^2 against x^2 on x = 0, g = z^2
    // there): one distinct root in the window is enough, both values being roots of g.
    return g->roots_shared_on_line(other, fixed_axis, c) &&
           g->one_distinct_root_on_line(fixed_axis, c, lo, hi, w);
}

bool tied_at(const Field& a, const Field& b, double x, double y) {
    const auto* ia = dynamic_cast<const ImplicitField*>(&a);
    const auto* ib = dynamic_cast<const ImplicitField*>(&b);
    return ia && ib && ia->mirror_through(*ib, x, y);
}

std::vector<RootInterval> difference_roots(const Field& a, const Field& b, int fixed_axis, double c,
                                           double lo, double hi, const IsolateOptions& opt) {
    if (!needs_enclosures(a, b))
        return isolate_roots(
            sub(a.on_segment(fixed_axis, c, lo, hi), b.on_segment(fixed_axis, c, lo, hi)), opt);
    const std::size_t fa = std::size_t(fixed_axis), fr = 1 - fa;
    auto value_at = [&](double u) {
        return fixed_axis == 0 ? difference_value(a, b, c, u) : difference_value(a, b, u, c);
    };
    auto piece = [&](double u0, double u1) {
        Box bx{2, {0, 0, 0}, {0, 0, 0}};
        bx.lo[fa] = bx.hi[fa] = c;
        bx.lo[fr] = u0;
        bx.hi[fr] = u1;
        return enclose_difference(a, b, bx);
    };
    // Unit parameters, rounded outward (two ulps cover the subtraction and the division).
    const double len = hi - lo;
    auto unit_down = [&](double u) {
        if (u <= lo)
            return 0.0;
        const double t = (u - lo) / len;
        return std::max(0.0, std::nextafter(std::nextafter(t, -INFINITY), -INFINITY));
    };
    auto unit_up = [&](double u) {
        if (u >= hi)
            return 1.0;
        const double t = (u - lo) / len;
        return std::min(1.0, std::nextafter(std::nextafter(t, INFINITY), INFINITY));
    };

    struct Piece {
        double u0, u1;
        Interval f0, f1;
    };
    std::vector<RootInterval> out;
    const Interval v_lo = value_at(lo), v_hi = value_at(hi);
    // D vanishing on the whole segment (two mirror images about its line) would be bisected
    // to the work limit, every piece's range holding 0; a zero exactly at an end (the
    // segment crosses such a line there) would be bisected down to the cluster width, each
    // piece an enclosure (hundreds of microseconds for an ellipse). Both give a cluster
    // touching an end, which every caller takes as a failure: one cluster at once. A zero at
    // an end is proved by tied_at, or by tied_on_segment at that one point of the line across
    // the segment (gz0.json's sides y = c from x = 0, where |x| and x^2 are tied on x = 0:
    // each was bisected to the cluster width, 34 implicit enclosures, on every side of the
    // two columns of eps-sized boxes along x = 0).
    auto tied_at_end = [&](double u) {
        return (fixed_axis == 0 ? tied_at(a, b, c, u) : tied_at(a, b, u, c)) ||
               tied_on_segment(a, b, 1 - fixed_axis, u, c, c);
    };
    if ((sign_of(v_lo) == 0 && sign_of(v_hi) == 0 && sign_of(value_at(0.5 * (lo + hi))) == 0 &&
         tied_on_segment(a, b, fixed_axis, c, lo, hi)) ||
        (sign_of(v_lo) == 0 && tied_at_end(lo)) || (sign_of(v_hi) == 0 && tied_at_end(hi))) {
        RootInterval r;
        r.lo = 0;
        r.hi = 1;
        r.kind = RootInterval::Kind::cluster;
        r.max_roots = -1;
        return {r};
    }
    std::vector<Piece> stack{{lo, hi, v_lo, v_hi}};
    long pieces = 0;
    while (!stack.empty()) {
        const Piece p = stack.back();
        stack.pop_back();
        const BoxEnclosure e = piece(p.u0, p.u1);
        if (e.range.lo > 0 || e.range.hi < 0)
            continue;
        const int s0 = sign_of(p.f0), s1 = sign_of(p.f1);
        const Interval& g = e.gradient[fr];
        const bool monotone = g.lo > 0 || g.hi < 0;
        if (monotone && s0 != 0 && s1 != 0) {
            if (s0 == s1)
                continue; // monotone and of one sign at both ends: no zero
            // One simple zero: refine the bracket on certain signs. Regula falsi (Illinois
            // variant) moves one end towards the zero superlinearly; once its steps are
            // small, a probe by the target width beyond the new end closes the bracket from
            // the other side. Values are costly (an ellipse's is a branch and bound), so a
            // few steps of this beat the 40 of bisection. Bisection takes over when it stalls.
            double l = p.u0, h = p.u1, fl = p.f0.mid(), fh = p.f1.mid();
            const double delta = 0.5 * opt.width * len;
            int last = 0; // which end moved last: -1 low, +1 high
            bool force_bisect = false;
            bool refined = false;
            double checkpoint = h - l, prev = INFINITY;
            for (int it = 0; it < 200; ++it) {
                if ((h - l) <= opt.width * len) {
                    refined = true;
                    break;
                }
                double m = (l * fh - h * fl) / (fh - fl);
                bool bisect = force_bisect || !(m > l && m < h);
                force_bisect = false;
                if (it % 4 == 3) { // four steps that did not halve the bracket: bisect
                    bisect = bisect || (h - l) > 0.5 * checkpoint;
                    checkpoint = h - l;
                }
                if (bisect)
                    m = 0.5 * (l + h);
                if (!(m > l && m < h))
                    break;
                const Interval vm = value_at(m);
                const int sm = sign_of(vm);
                if (sm == 0) {
                    if (bisect)
                        break; // undecidable at this precision: still isolated
                    // On the zero within the values' precision: bracket it by probes at
                    // growing distances (the target width, then 4, 16, ... times it); the
                    // first pair of certain, opposite signs is as narrow as the values allow.
                    bool closed = false;
                    for (double d = delta; !closed && d < 0.5 * (h - l); d *= 4) {
                        const double ua = m - d, ub = m + d;
                        if (sign_of(value_at(ua)) == s0 && sign_of(value_at(ub)) == -s0) {
                            l = ua;
                            h = ub;
                            closed = true;
                        }
                    }
                    if (closed)
                        break;
                    force_bisect = true;
                    continue;
                }
                const bool small = std::fabs(m - prev) < 64 * delta;
                prev = m;
                if (sm == s0) {
                    l = m;
                    fl = vm.mid();
                    if (last == -1)
                        fh *= 0.5; // Illinois: the stale end's value halved
                    last = -1;
                    const double t = m + delta;
                    if (small && t < h && sign_of(value_at(t)) == -s0)
                        h = t;
                } else {
                    h = m;
                    fh = vm.mid();
                    if (last == 1)
                        fl *= 0.5;
                    last = 1;
                    const double t = m - delta;
                    if (small && t > l && sign_of(value_at(t)) == s0)
                        l = t;
                }
            }
            RootInterval r;
            r.lo = unit_down(l);
            r.hi = unit_up(h);
            r.refined = refined;
            out.push_back(r);
            continue;
        }
        const double mid = 0.5 * (p.u0 + p.u1);
        if (p.u1 - p.u0 <= opt.cluster_width * len || ++pieces > opt.max_pieces ||
            !(mid > p.u0 && mid < p.u1)) {
            RootInterval r;
            r.lo = unit_down(p.u0);
            r.hi = unit_up(p.u1);
            r.kind = RootInterval::Kind::cluster;
            r.max_roots = -1;
            out.push_back(r);
            continue;
        }
        const Interval fm = value_at(mid);
        // The upper half is pushed first so that the lower one comes out first (sorted output).
        stack.push_back({mid, p.u1, fm, p.f1});
        stack.push_back({p.u0, mid, p.f0, fm});
    }
    // Adjacent clusters (pieces that met at a shared end) are one cluster.
    std::vector<RootInterval> merged;
    for (const RootInterval& r : out) {
        if (!merged.empty() && merged.back().kind == RootInterval::Kind::cluster &&
            r.kind == RootInterval::Kind::cluster && r.lo <= merged.back().hi) {
            merged.back().hi = std::max(merged.back().hi, r.hi);
            continue;
        }
        merged.push_back(r);
    }
    return merged;
}

} // namespace algvor
