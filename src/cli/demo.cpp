// The demonstration walks one step of the paper's method with the certified algebra: the
// fields of six sites as Bernstein patches on D0 = [-2, 2]^2, de Casteljau splits down to a
// small box, the min/max filter there (Algorithm 2), and the crossings of one bisector with
// the box's bottom side by root isolation. Each enclosure is checked against the exact
// rational computation, so the output shows certified bounds, not just numbers.
#include "src/cli/demo.hpp"

#include "algebra/bernstein/kernel.hpp"
#include "algebra/bernstein/patch.hpp"
#include "algebra/roots/isolate.hpp"

#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace algvor::cli {

namespace {

struct Site {
    std::string name;
    std::string field; // the distance field as polynomial text (FORMATS.md)
};

// The explicit sites of FORMATS.md's example scene.
const std::vector<Site> sites = {
    {"point p=(0.1,0.2)", "(x-0.1)^2 + (y-0.2)^2"},
    {"lp e=4 p=(0.3,-1)", "(x-0.3)^4 + (y+1)^4"},
    {"anisotropic p=(1,1)", "2*(x-1)^2 + 0.6*(x-1)*(y-1) + 0.5*(y-1)^2"},
    {"power p=(0,0.5) w=0.1", "x^2 + (y-0.5)^2 - 0.01"},
    {"moebius p=(-1,0.5) v=1.5 w=0.2", "1.5*((x+1)^2 + (y-0.5)^2) - 0.2"},
    {"polynomial", "(x-1)^2 + 2*(y+0.5)^4"},
};

std::string fmt(const char* f, double a, double b = 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, f, a, b);
    return buf;
}

// Exact Bernstein coefficients over the box, and whether the double patch encloses them all.
bool encloses_exact(const Patch& p, const Polynomial& f, const Box& box) {
    const RationalArith q;
    Rational lo[max_vars], w[max_vars];
    for (int a = 0; a < box.nvars; ++a) {
        lo[a] = Rational::from_double(box.lo[std::size_t(a)]);
        w[a] = Rational::from_double(box.hi[std::size_t(a)]) - lo[a];
    }
    Grid<Rational> exact;
    kernel::power_to_bernstein(q, f.dense(p.deg), lo, w, exact);
    const Rational rad = Rational::from_double(p.rad);
    for (std::size_t k = 0; k < exact.c.size(); ++k) {
        const Rational d = exact.c[k] - Rational::from_double(p.c[k]);
        if (rad < d || d < Rational(0) - rad)
            return false;
    }
    return true;
}

std::string box_str(const Box& b) {
    // Appended piece by piece: "literal" + std::string&& trips a false -Wrestrict in gcc 12.
    std::string s = "[";
    s += fmt("%g, %g", b.lo[0], b.hi[0]);
    s += "] x [";
    s += fmt("%g, %g", b.lo[1], b.hi[1]);
    s += "]";
    return s;
}

} // namespace

int run_demo(std::ostream& out) {
    bool ok = true;
    Box box{2, {-2, -2, 0}, {2, 2, 0}};
    out << "algvor demo: certified Bernstein enclosures of distance fields\n\n"
        << "1. Fields on D0 = " << box_str(box) << " (double patches; exact coefficients\n"
        << "   lie within +- rad of the stored ones, checked here against exact FLINT "
           "rationals)\n\n";
    std::vector<Polynomial> fields;
    std::vector<Patch> patches;
    char line[256];
    std::snprintf(line, sizeof line, "   %-32s %-7s %-26s %-9s %s\n", "site", "degree",
                  "bounds on D0", "rad", "exact check");
    out << line;
    for (const Site& s : sites) {
        fields.push_back(Polynomial::parse(s.field, 2));
        patches.push_back(from_power(fields.back(), box));
        const Patch& p = patches.back();
        const bool enc = encloses_exact(p, fields.back(), box);
        ok = ok && enc;
        std::snprintf(line, sizeof line, "   %-32s (%d,%d)   [%10.5f, %10.5f]   %-9.2e %s\n",
                      s.name.c_str(), p.deg[0], p.deg[1], min_bound(p), max_bound(p), p.rad,
                      enc ? "encloses" : "FAILED");
        out << line;
    }

    // 2. Halve D0 towards the anisotropic site's corner: four midpoint splits.
    const double target[2] = {0.2, 0.3};
    out << "\n2. de Casteljau midpoint splits, longest side first, towards (" << target[0] << ", "
        << target[1] << "):\n";
    Patch lo, hi;
    for (int step = 0; step < 6; ++step) {
        const int axis = box.width(0) >= box.width(1) ? 0 : 1;
        const double mid = 0.5 * (box.lo[std::size_t(axis)] + box.hi[std::size_t(axis)]);
        const bool upper = target[axis] >= mid;
        for (Patch& p : patches) {
            split(p, axis, lo, hi);
            p = upper ? hi : lo;
        }
        (upper ? box.lo : box.hi)[std::size_t(axis)] = mid;
        out << "   split " << (axis == 0 ? "x" : "y") << " at " << mid << " -> " << box_str(box)
            << "\n";
    }
    for (std::size_t i = 0; i < patches.size(); ++i) {
        const bool enc = encloses_exact(patches[i], fields[i], box);
        ok = ok && enc;
        if (!enc)
            out << "   enclosure FAILED for site " << i << "\n";
    }
    out << "   all " << patches.size()
        << " split patches enclose the exact coefficients on the sub-box\n";

    // 3. The paper's filter (Algorithm 2) on that box.
    double U = max_bound(patches[0]);
    for (const Patch& p : patches)
        U = std::min(U, max_bound(p));
    out << "\n3. Filter on " << box_str(box) << ": U = min_i maxcoef(f_i) = " << fmt("%.6f", U)
        << "\n";
    std::vector<std::size_t> active;
    for (std::size_t i = 0; i < patches.size(); ++i) {
        const bool keep = min_bound(patches[i]) < U;
        if (keep)
            active.push_back(i);
        std::snprintf(line, sizeof line, "   site %zu %-32s mincoef %10.6f  %s\n", i,
                      sites[i].name.c_str(), min_bound(patches[i]),
                      keep ? "active" : "dropped (mincoef >= U)");
        out << line;
    }

    // 4. A bisector of two active fields: its crossings with the four sides of the box.
    if (active.size() >= 2) {
        const std::size_t i = active[0], j = active[1];
        const Patch b = sub(patches[i], patches[j]);
        const Polynomial bf = fields[i] - fields[j];
        out << "\n4. Bisector f_" << i << " - f_" << j
            << " (sign on the box: " << to_string(sign(b))
            << ").\n   Its crossings with the box sides by root isolation, each certified by an "
               "exact\n"
            << "   sign change of the bisector polynomial at the interval's ends:\n";
        for (int fixed = 0; fixed < 2; ++fixed) {
            for (int side = 0; side < 2; ++side) {
                const int free = 1 - fixed;
                const double c = side ? box.hi[std::size_t(fixed)] : box.lo[std::size_t(fixed)];
                const auto roots = isolate_roots(restrict_to_side(b, fixed, side),
                                                 IsolateOptions{0x1p-40, 0x1p-30});
                out << "   side " << (fixed == 0 ? "x = " : "y = ") << c << ": "
                    << (roots.empty() ? "no crossing" : "") << "\n";
                for (const RootInterval& r : roots) {
                    const double w = box.width(free);
                    // Dyadic box and dyadic parameters: these products and sums are exact.
                    const double t0 = box.lo[std::size_t(free)] + r.lo * w,
                                 t1 = box.lo[std::size_t(free)] + r.hi * w;
                    Rational pa[2], pb[2];
                    pa[fixed] = pb[fixed] = Rational::from_double(c);
                    pa[free] = Rational::from_double(t0);
                    pb[free] = Rational::from_double(t1);
                    const int sa = bf.evaluate(pa).sign(), sb = bf.evaluate(pb).sign();
                    const bool isolated = r.kind == RootInterval::Kind::isolated;
                    ok = ok && (!isolated || sa * sb < 0);
                    std::snprintf(
                        line, sizeof line,
                        "     %s in [%.15f, %.15f]  %s; exact signs at the ends %+d %+d\n",
                        free == 0 ? "x" : "y", t0, t1, isolated ? "isolated" : "cluster", sa, sb);
                    out << line;
                }
            }
        }
    }
    out << "\n" << (ok ? "All certificates checked." : "A CERTIFICATE CHECK FAILED.") << "\n";
    return ok ? 0 : 1;
}

} // namespace algvor::cli
