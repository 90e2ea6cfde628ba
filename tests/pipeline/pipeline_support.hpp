// Independent checks of whole diagrams, shared by the tests in tests/pipeline/.
//
// Nothing here uses the pipeline's own geometry or verifier: point location is an even-odd
// ray test written here, distances to cell boundaries are computed here, and the true
// argmin of the fields comes from the exact polynomials of the scene (Scene::sites[i].field),
// filtered in doubles with a rigorous error bound and decided in exact rationals
// (Polynomial::evaluate) whenever the double filter leaves more than one candidate.
#pragma once

#include "src/diagram/compute.hpp"
#include "src/diagram/diagram.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace pipeline {

using algvor::Cell;
using algvor::Diagram;
using algvor::Point2;
using algvor::Polygon;
using algvor::Rational;
using algvor::Ring;
using algvor::Scene;

/// A per-test random seed derived from Catch2's --rng-seed and a salt.
inline std::uint64_t test_seed(std::uint64_t salt) {
    std::uint64_t z = std::uint64_t(Catch::rngSeed()) * 0x9E3779B97F4A7C15ULL + salt;
    z ^= z >> 31;
    z *= 0xBF58476D1CE4E5B9ULL;
    z ^= z >> 27;
    return z;
}

inline double domain_area(const std::array<double, 4>& d) {
    return (d[1] - d[0]) * (d[3] - d[2]);
}

/// Twice the signed area (shoelace) of a closed ring.
inline double ring_area2(const Ring& r) {
    double s = 0;
    for (std::size_t k = 0; k + 1 < r.pts.size(); ++k)
        s += r.pts[k][0] * r.pts[k + 1][1] - r.pts[k + 1][0] * r.pts[k][1];
    return s;
}

inline double polygon_area(const Polygon& p) {
    double a = 0.5 * ring_area2(p.outer);
    for (const Ring& h : p.holes)
        a += 0.5 * ring_area2(h); // holes are clockwise: negative
    return a;
}

inline double cell_area(const Cell& c) {
    double a = 0;
    for (const Polygon& p : c.polygons)
        a += polygon_area(p);
    return a;
}

/// Even-odd crossing number of a horizontal ray to +x from q with the ring. Each segment is
/// taken in one canonical direction (lower end first), so that two rings sharing a segment
/// count a crossing for the same points.
inline int ring_crossings(const Ring& r, Point2 q) {
    int c = 0;
    for (std::size_t k = 0; k + 1 < r.pts.size(); ++k) {
        Point2 a = r.pts[k], b = r.pts[k + 1];
        if (a[1] == b[1])
            continue;
        if (a[1] > b[1])
            std::swap(a, b);
        if (!(a[1] <= q[1] && q[1] < b[1]))
            continue;
        const double x = a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
        if (q[0] < x)
            ++c;
    }
    return c;
}

inline bool in_polygon(const Polygon& p, Point2 q) {
    int c = ring_crossings(p.outer, q);
    for (const Ring& h : p.holes)
        c += ring_crossings(h, q);
    return c % 2 == 1;
}

inline double segment_distance(Point2 q, Point2 a, Point2 b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(q[0] - (a[0] + t * dx), q[1] - (a[1] + t * dy));
}

/// Point location over all cells with bounding-box pruning.
class Locator {
  public:
    explicit Locator(const Diagram& d) : d_(d) {
        for (std::size_t i = 0; i < d.cells.size(); ++i)
            for (std::size_t k = 0; k < d.cells[i].polygons.size(); ++k) {
                const Polygon& p = d.cells[i].polygons[k];
                Entry e{int(i), int(k), {INFINITY, -INFINITY, INFINITY, -INFINITY}};
                for (const Point2& v : p.outer.pts) {
                    e.bb[0] = std::min(e.bb[0], v[0]);
                    e.bb[1] = std::max(e.bb[1], v[0]);
                    e.bb[2] = std::min(e.bb[2], v[1]);
                    e.bb[3] = std::max(e.bb[3], v[1]);
                }
                entries_.push_back(e);
            }
    }
    /// The sites of the cells containing q, one entry per polygon that contains q.
    std::vector<int> cells_containing(Point2 q) const {
        std::vector<int> out;
        for (const Entry& e : entries_) {
            if (q[0] < e.bb[0] || q[0] > e.bb[1] || q[1] < e.bb[2] || q[1] > e.bb[3])
                continue;
            if (in_polygon(d_.cells[std::size_t(e.cell)].polygons[std::size_t(e.poly)], q))
                out.push_back(e.cell);
        }
        return out;
    }
    /// Distance from q to the boundary of cell i, leaving out the pieces on the domain's
    /// boundary (stops early once below `enough`).
    double boundary_distance(int i, Point2 q, double enough) const {
        const auto& dom = d_.domain;
        auto on_domain_side = [&](Point2 a, Point2 b) {
            return (a[0] == dom[0] && b[0] == dom[0]) || (a[0] == dom[1] && b[0] == dom[1]) ||
                   (a[1] == dom[2] && b[1] == dom[2]) || (a[1] == dom[3] && b[1] == dom[3]);
        };
        double best = INFINITY;
        auto ring = [&](const Ring& r) {
            for (std::size_t k = 0; k + 1 < r.pts.size() && best >= enough; ++k) {
                if (on_domain_side(r.pts[k], r.pts[k + 1]))
                    continue;
                best = std::min(best, segment_distance(q, r.pts[k], r.pts[k + 1]));
            }
        };
        for (const Polygon& p : d_.cells[std::size_t(i)].polygons) {
            ring(p.outer);
            for (const Ring& h : p.holes)
                ring(h);
        }
        return best;
    }

  private:
    struct Entry {
        int cell, poly;
        std::array<double, 4> bb;
    };
    const Diagram& d_;
    std::vector<Entry> entries_;
};

/// The exact argmin of the scene's fields: doubles with a rigorous a-priori error bound of
/// Horner's rule, then exact rationals for the candidates the bound cannot separate.
class ExactArgmin {
  public:
    explicit ExactArgmin(const Scene& s) : s_(s) {
        dup_.assign(s.sites.size(), false);
        for (const auto& [dup, owner] : s.duplicates)
            dup_[std::size_t(dup)] = true;
        for (const auto& site : s.sites) {
            const algvor::Grid<Rational> g = site.field.dense();
            F f;
            f.dx = g.deg[0];
            f.dy = g.deg[1];
            f.c.resize(g.count());
            f.a.resize(g.count());
            for (std::size_t k = 0; k < g.count(); ++k) {
                const double lo = g.c[k].to_double_down(), hi = g.c[k].to_double_up();
                f.c[k] = 0.5 * lo + 0.5 * hi;
                // |coefficient| bound including its rounding to double.
                f.a[k] = std::max(std::fabs(lo), std::fabs(hi));
            }
            fields_.push_back(std::move(f));
        }
    }

    /// The index of the unique minimal field at q (lowest index among identical fields), or
    /// -1 for a true tie between different fields.
    int operator()(Point2 q) {
        const std::size_t n = fields_.size();
        val_.resize(n);
        err_.resize(n);
        double best_hi = INFINITY;
        for (std::size_t i = 0; i < n; ++i) {
            if (dup_[i])
                continue;
            eval(fields_[i], q, val_[i], err_[i]);
            best_hi = std::min(best_hi, val_[i] + err_[i]);
        }
        cand_.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (!dup_[i] && val_[i] - err_[i] <= best_hi)
                cand_.push_back(int(i));
        if (cand_.size() == 1)
            return cand_[0];
        ++exact_calls;
        const Rational pt[2] = {Rational::from_double(q[0]), Rational::from_double(q[1])};
        int best = -1;
        Rational bv;
        bool tie = false;
        for (int i : cand_) {
            const Rational v = s_.sites[std::size_t(i)].field.evaluate(pt);
            if (best < 0 || v < bv) {
                best = i, bv = v, tie = false;
            } else if (v == bv) {
                tie = true;
            }
        }
        return tie ? -1 : best;
    }
    long exact_calls = 0;

  private:
    struct F {
        int dx = 0, dy = 0;
        std::vector<double> c, a; ///< monomial coefficients, x fastest; |coefficient| bounds
    };
    // Horner in x inside Horner in y; the error of the computed value is at most
    // gamma_{2(dx+dy)+2} * sum |a_ij| |x|^i |y|^j (Higham, Thm 5.1, for the nested rule, with
    // coefficient rounding folded in). The bound is itself computed in doubles and inflated.
    static void eval(const F& f, Point2 q, double& v, double& e) {
        const double ax = std::fabs(q[0]), ay = std::fabs(q[1]);
        double vy = 0, sy = 0;
        for (int j = f.dy; j >= 0; --j) {
            double vx = 0, sx = 0;
            for (int i = f.dx; i >= 0; --i) {
                const std::size_t k = std::size_t(i) + std::size_t(f.dx + 1) * std::size_t(j);
                vx = vx * q[0] + f.c[k];
                sx = sx * ax + f.a[k];
            }
            vy = vy * q[1] + vx;
            sy = sy * ay + sx;
        }
        const double u = std::numeric_limits<double>::epsilon() / 2;
        const double m = 2.0 * (f.dx + f.dy) + 4;
        v = vy;
        e = 2.0 * (m * u / (1 - m * u)) * sy + std::numeric_limits<double>::denorm_min();
    }
    const Scene& s_;
    std::vector<F> fields_;
    std::vector<bool> dup_;
    std::vector<double> val_, err_;
    std::vector<int> cand_;
};

struct SampleReport {
    long samples = 0;
    long not_in_one_cell = 0; ///< in no cell or in several: the cells do not tile
    long near_boundary = 0;   ///< within 2 eps of the boundary of its cell: not judged
    long ties = 0;
    long wrong = 0; ///< farther than 2 eps from its cell's boundary and not its argmin
    long exact_calls = 0;
    std::string first_failures; ///< at most 10 lines
};

/// Uniform samples in the domain: each must lie in exactly one cell, and, unless within
/// 2 eps of that cell's boundary, in the cell of the exact argmin.
inline SampleReport sample_check(const Scene& s, const Diagram& d, long samples,
                                 std::uint64_t seed) {
    SampleReport r;
    r.samples = samples;
    Locator loc(d);
    ExactArgmin argmin(s);
    std::mt19937_64 rng(seed);
    auto unit = [&]() { return double(rng() >> 11) * 0x1p-53; };
    const auto& dom = s.domain;
    int reported = 0;
    std::ostringstream msg;
    msg.precision(17);
    for (long k = 0; k < samples; ++k) {
        const Point2 q{dom[0] + (dom[1] - dom[0]) * unit(), dom[2] + (dom[3] - dom[2]) * unit()};
        const std::vector<int> in = loc.cells_containing(q);
        if (in.size() != 1) {
            ++r.not_in_one_cell;
            if (reported++ < 10) {
                msg << "  (" << q[0] << ", " << q[1] << ") in " << in.size() << " cells:";
                for (int c : in)
                    msg << " " << c;
                msg << "\n";
            }
            continue;
        }
        if (loc.boundary_distance(in[0], q, 2 * d.eps) < 2 * d.eps) {
            ++r.near_boundary;
            continue;
        }
        const int truth = argmin(q);
        if (truth < 0) {
            ++r.ties;
            continue;
        }
        if (truth != in[0]) {
            ++r.wrong;
            if (reported++ < 10)
                msg << "  (" << q[0] << ", " << q[1] << ") in cell " << in[0] << ", argmin "
                    << truth << ", distance to its cell's boundary "
                    << loc.boundary_distance(in[0], q, 0) << "\n";
        }
    }
    r.exact_calls = argmin.exact_calls;
    r.first_failures = msg.str();
    return r;
}

/// Structural checks of every cell: one per site in order, closed rings, orientation,
/// holes inside, stated area = shoelace area. Returns a description of the first problems.
inline std::string structure_problems(const Diagram& d, std::size_t nsites) {
    std::ostringstream out;
    out.precision(17);
    if (d.cells.size() != nsites)
        out << "cells: " << d.cells.size() << " for " << nsites << " sites\n";
    int problems = 0;
    auto bad = [&]() { return problems++ < 10; };
    for (std::size_t i = 0; i < d.cells.size(); ++i) {
        const Cell& c = d.cells[i];
        if (c.site != int(i) && bad())
            out << "cell " << i << " has site " << c.site << "\n";
        for (std::size_t k = 0; k < c.polygons.size(); ++k) {
            const Polygon& p = c.polygons[k];
            auto check_ring = [&](const Ring& r, bool outer) {
                if (r.pts.size() < 4 || r.pts.front() != r.pts.back()) {
                    if (bad())
                        out << "cell " << i << " polygon " << k << ": ring not closed\n";
                    return;
                }
                const double a2 = ring_area2(r);
                if ((outer ? a2 <= 0 : a2 >= 0) && bad())
                    out << "cell " << i << " polygon " << k << ": " << (outer ? "outer" : "hole")
                        << " ring has signed area " << 0.5 * a2 << "\n";
            };
            check_ring(p.outer, true);
            for (const Ring& h : p.holes) {
                check_ring(h, false);
                // A hole's vertices lie in (or on) the outer ring: test the midpoint of its
                // first segment against the outer ring only.
                if (h.pts.size() >= 2) {
                    const Point2 m{0.5 * (h.pts[0][0] + h.pts[1][0]),
                                   0.5 * (h.pts[0][1] + h.pts[1][1])};
                    Polygon outer_only{p.outer, {}};
                    if (!in_polygon(outer_only, m) && bad())
                        out << "cell " << i << " polygon " << k
                            << ": a hole outside its outer ring\n";
                }
            }
        }
        const double a = cell_area(c);
        if (std::fabs(a - c.area) > 1e-9 * std::max(1.0, std::fabs(a)) && bad())
            out << "cell " << i << ": stated area " << c.area << ", shoelace " << a << "\n";
        if (c.polygons.empty() && c.area != 0 && bad())
            out << "cell " << i << ": empty with area " << c.area << "\n";
    }
    return out.str();
}

inline double total_area(const Diagram& d) {
    double a = 0;
    for (const Cell& c : d.cells)
        a += c.area;
    return a;
}

/// Everything above for one scene: structure, areas summing to the domain, samples.
inline void check_diagram_against_fields(const Scene& s, const Diagram& d, long samples,
                                         std::uint64_t sample_seed) {
    const std::string problems = structure_problems(d, s.sites.size());
    INFO(problems);
    CHECK(problems.empty());
    const double A = domain_area(s.domain);
    INFO("sum of cell areas " << total_area(d) << ", domain area " << A);
    CHECK(std::fabs(total_area(d) - A) <= 1e-9 * A);
    const SampleReport r = sample_check(s, d, samples, sample_seed);
    INFO("samples " << r.samples << ": not in exactly one cell " << r.not_in_one_cell
                    << ", near a boundary " << r.near_boundary << ", ties " << r.ties << ", wrong "
                    << r.wrong << "\n"
                    << r.first_failures);
    CHECK(r.not_in_one_cell == 0);
    CHECK(r.wrong == 0);
    CHECK(r.ties == 0);
}

/// A circle site |q - c| - r, in long double: the closed form of its distance, independent
/// of src/fields (the implicit-site tests' oracle).
struct Circle {
    long double x, y, r;
    long double distance(Point2 q) const {
        return std::hypot((long double)q[0] - x, (long double)q[1] - y) - r;
    }
};

/// For a diagram of circle sites `c`: structure, no unmeshed leaf, the areas summing to the
/// domain's, and `samples` uniform samples (seeded by `seed`) each in exactly one cell and,
/// unless within 2 eps of its cell's boundary, in the nearest circle's (samples where two
/// circles are within 1e-12 are ties, not judged); at least judged_fraction of them
/// judged.
inline void check_circles(const Scene& s, const Diagram& d, const std::vector<Circle>& c,
                          int samples, std::uint64_t seed, double judged_fraction = 0.95) {
    const std::string problems = structure_problems(d, s.sites.size());
    INFO(problems);
    CHECK(problems.empty());
    CHECK(d.stats.unmeshed_leaves == 0);
    const double A = domain_area(s.domain);
    INFO("sum of cell areas " << total_area(d) << ", domain area " << A);
    CHECK(std::fabs(total_area(d) - A) <= 1e-9 * A);
    Locator loc(d);
    std::mt19937_64 rng(seed);
    auto unit = [&]() { return double(rng() >> 11) * 0x1p-53; };
    const auto& dom = s.domain;
    long not_one = 0, wrong = 0, judged = 0;
    for (int k = 0; k < samples; ++k) {
        const Point2 q{dom[0] + (dom[1] - dom[0]) * unit(), dom[2] + (dom[3] - dom[2]) * unit()};
        const std::vector<int> in = loc.cells_containing(q);
        if (in.size() != 1) {
            ++not_one;
            continue;
        }
        if (loc.boundary_distance(in[0], q, 2 * d.eps) < 2 * d.eps)
            continue;
        int best = -1;
        long double vb = INFINITY, second = INFINITY;
        for (std::size_t i = 0; i < c.size(); ++i) {
            const long double v = c[i].distance(q);
            if (v < vb)
                second = vb, vb = v, best = int(i);
            else if (v < second)
                second = v;
        }
        if (second - vb < 1e-12L)
            continue;
        ++judged;
        wrong += best != in[0];
    }
    INFO("samples in not exactly one cell " << not_one << ", wrong " << wrong << " of "
                                            << judged);
    CHECK(not_one == 0);
    CHECK(wrong == 0);
    CHECK(double(judged) >= judged_fraction * samples);
}

/// Bitwise equality of doubles (distinguishes -0 and +0, equates identical NaNs).
inline bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace pipeline
