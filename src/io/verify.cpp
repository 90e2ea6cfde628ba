#include "src/io/verify.hpp"

#include "certify/arb/ball.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>

namespace algvor {

namespace {

// ---------------------------------------------------------------------------------------------
// Random points: xoshiro256** (Blackman and Vigna), seeded by splitmix64.

std::uint64_t splitmix64(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

class Xoshiro256 {
  public:
    explicit Xoshiro256(std::uint64_t seed) {
        for (auto& w : s_)
            w = splitmix64(seed);
    }
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    /// Uniform in [0, 1): the top 53 bits.
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }

  private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
};

// ---------------------------------------------------------------------------------------------
// Fields in doubles: monomial coefficients, x fastest.

constexpr double unit_roundoff = 0x1.0p-53;

struct DoubleField {
    int dx = 0, dy = 0;
    std::vector<double> c;   ///< (dx+1)(dy+1), index i + (dx+1) j: coefficient of x^i y^j
    std::vector<double> abs; ///< |c|
    double at(int i, int j) const { return c[std::size_t(i + (dx + 1) * j)]; }
    /// Rounding-error factor of a Horner evaluation or a Taylor shift, with room to spare
    /// (see value() and enclose()).
    double gamma() const { return double(4 * (dx + dy) + 8) * unit_roundoff; }
};

DoubleField to_double_field(const Polynomial& f) {
    const Grid<Rational> g = f.dense();
    DoubleField d;
    d.dx = g.deg[0];
    d.dy = g.nvars > 1 ? g.deg[1] : 0;
    const std::size_t n = std::size_t(d.dx + 1) * std::size_t(d.dy + 1);
    d.c.resize(n);
    d.abs.resize(n);
    for (int j = 0; j <= d.dy; ++j)
        for (int i = 0; i <= d.dx; ++i) {
            const std::size_t k = std::size_t(i + (d.dx + 1) * j);
            // the nearest double below: within one ulp, inside the error bound's room
            const double v = g.at(i, j).to_double_down();
            d.c[k] = v;
            d.abs[k] = std::fabs(v) + std::fabs(g.at(i, j).to_double_up() - v);
        }
    return d;
}

/// Value at (x, y) with an error bound: |f(x,y) - value| <= err. Nested Horner: the error is
/// at most gamma_{2dx+2dy+1} sum |c_ij| |x|^i |y|^j, plus the coefficients' rounding
/// (u |c_ij|); gamma() holds twice that, which also covers the rounding in the magnitude sum.
struct ValueBound {
    double v, err;
};

ValueBound value(const DoubleField& f, double x, double y) {
    const double ax = std::fabs(x), ay = std::fabs(y);
    double acc = 0, mag = 0;
    for (int j = f.dy; j >= 0; --j) {
        double q = 0, m = 0;
        for (int i = f.dx; i >= 0; --i) {
            const std::size_t k = std::size_t(i + (f.dx + 1) * j);
            q = q * x + f.c[k];
            m = m * ax + f.abs[k];
        }
        acc = acc * y + q;
        mag = mag * ay + m;
    }
    return {acc, f.gamma() * mag + std::numeric_limits<double>::denorm_min() * 16};
}

/// Range of f over the box [cx +- rx] x [cy +- ry]: the Taylor form at the centre,
/// f(c + h) = sum t_ij hx^i hy^j, encloses f in t_00 +- sum_{(i,j) != 0} |t_ij| rx^i ry^j
/// (quadratically tight). Rounding: the Taylor shift's error, weighted by rx^i ry^j, is at
/// most gamma * sum |c_kl| (|cx| + rx)^k (|cy| + ry)^l, which is added on both sides.
struct Range {
    double lo, hi;
};

Range enclose(const DoubleField& f, double cx, double cy, double rx, double ry,
              std::vector<double>& work) {
    const int nx = f.dx + 1, ny = f.dy + 1;
    const std::size_t count = f.c.size();
    double local[64]; // fields of degree <= 7 in x and y need no heap
    double* t = local;
    if (count > 64) {
        work.resize(count);
        t = work.data();
    }
    for (std::size_t k = 0; k < count; ++k)
        t[k] = f.c[k];
    // Shift in x: each row (fixed j) by repeated synthetic division at cx.
    for (int j = 0; j < ny; ++j) {
        double* row = t + std::size_t(nx * j);
        for (int k = 0; k < nx - 1; ++k)
            for (int i = nx - 2; i >= k; --i)
                row[i] += cx * row[i + 1];
    }
    // Shift in y: each column (fixed i).
    for (int i = 0; i < nx; ++i)
        for (int k = 0; k < ny - 1; ++k)
            for (int j = ny - 2; j >= k; --j)
                t[std::size_t(i + nx * j)] += cy * t[std::size_t(i + nx * (j + 1))];

    double spread = 0, ryj = 1;
    for (int j = 0; j < ny; ++j, ryj *= ry) {
        double rxi = 1;
        for (int i = 0; i < nx; ++i, rxi *= rx)
            if (i || j)
                spread += std::fabs(t[std::size_t(i + nx * j)]) * rxi * ryj;
    }
    const double X = std::fabs(cx) + rx, Y = std::fabs(cy) + ry;
    double mag = 0;
    for (int j = ny - 1; j >= 0; --j) {
        double m = 0;
        for (int i = nx - 1; i >= 0; --i)
            m = m * X + f.abs[std::size_t(i + nx * j)];
        mag = mag * Y + m;
    }
    const double pad = f.gamma() * mag + spread * 4 * unit_roundoff +
                       std::numeric_limits<double>::denorm_min() * 16;
    return {t[0] - spread - pad, t[0] + spread + pad};
}

// ---------------------------------------------------------------------------------------------
// Fields in Arb balls: the exact coefficients, rounded once to 512 bits into the radius.

struct BallField {
    int dx = 0, dy = 0;
    std::vector<Ball> c;
};

BallField to_ball_field(const Polynomial& f) {
    const Grid<Rational> g = f.dense();
    BallField b;
    b.dx = g.deg[0];
    b.dy = g.nvars > 1 ? g.deg[1] : 0;
    b.c.reserve(std::size_t(b.dx + 1) * std::size_t(b.dy + 1));
    for (int j = 0; j <= b.dy; ++j)
        for (int i = 0; i <= b.dx; ++i)
            b.c.push_back(Ball::from_rational(g.at(i, j), 512));
    return b;
}

/// A ball containing f(x, y) (x, y exact doubles), Horner in Arb at `prec` bits.
Ball evaluate(const BallField& f, const Ball& x, const Ball& y, slong prec) {
    Ball acc, q;
    for (int j = f.dy; j >= 0; --j) {
        arb_zero(q.get());
        for (int i = f.dx; i >= 0; --i) {
            arb_mul(q.get(), q.get(), x.get(), prec);
            arb_add(q.get(), q.get(), f.c[std::size_t(i + (f.dx + 1) * j)].get(), prec);
        }
        arb_mul(acc.get(), acc.get(), y.get(), prec);
        arb_add(acc.get(), acc.get(), q.get(), prec);
    }
    return acc;
}

// ---------------------------------------------------------------------------------------------
// The true argmin at a point.

class Oracle {
  public:
    Oracle(const Scene& scene) : scene_(scene), balls_(scene.sites.size()) {
        const std::size_t n = scene.sites.size();
        std::vector<char> duplicate(n, 0);
        for (const auto& [dup, owner] : scene.duplicates)
            if (dup >= 0 && std::size_t(dup) < n)
                duplicate[std::size_t(dup)] = 1;
        fields_.reserve(n);
        for (const Site& s : scene.sites)
            fields_.push_back(to_double_field(s.field));
        Node root;
        const auto& d = scene.domain;
        root.x0 = d[0], root.x1 = d[1], root.y0 = d[2], root.y1 = d[3];
        for (std::size_t i = 0; i < n; ++i)
            if (!duplicate[i])
                root.candidates.push_back(int(i));
        nodes_.push_back(std::move(root));
        settle(0);
    }

    enum class Answer { unique, tie };
    struct Result {
        Answer answer;
        int site;
    };

    Result argmin(double x, double y, long& arb_count) {
        const Node& leaf = nodes_[find_leaf(x, y)];
        // Doubles with error bounds first: the fields whose value may be the least.
        double least_hi = std::numeric_limits<double>::infinity();
        vals_.clear();
        for (int i : leaf.candidates) {
            const ValueBound v = value(fields_[std::size_t(i)], x, y);
            vals_.push_back(v);
            least_hi = std::min(least_hi, v.v + v.err);
        }
        near_.clear();
        for (std::size_t k = 0; k < leaf.candidates.size(); ++k)
            if (!(vals_[k].v - vals_[k].err > least_hi))
                near_.push_back(leaf.candidates[k]);
        if (near_.empty())
            return {Answer::tie, -1}; // only with non-finite values
        if (near_.size() == 1)
            return {Answer::unique, near_[0]};

        // Arb at 128 bits, then 512: the ball of least midpoint must lie certainly below
        // every other ball.
        ++arb_count;
        const Ball bx = Ball::from_double(x), by = Ball::from_double(y);
        std::vector<Ball> b(near_.size());
        for (slong prec : {slong(128), slong(512)}) {
            for (std::size_t k = 0; k < near_.size(); ++k)
                b[k] = evaluate(ball_field(near_[k]), bx, by, prec);
            std::size_t lowest = 0;
            for (std::size_t k = 1; k < b.size(); ++k)
                if (arf_cmp(arb_midref(b[k].get()), arb_midref(b[lowest].get())) < 0)
                    lowest = k;
            bool unique = true;
            for (std::size_t k = 0; k < b.size() && unique; ++k)
                if (k != lowest && !arb_lt(b[lowest].get(), b[k].get()))
                    unique = false;
            if (unique)
                return {Answer::unique, near_[lowest]};
        }
        return {Answer::tie, -1};
    }

  private:
    struct Node {
        double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
        std::vector<int> candidates;
        int child = -1; ///< index of the first of four children, -1 for a leaf
        int depth = 0;
        bool leaf = false;
    };

    const BallField& ball_field(int i) {
        auto& slot = balls_[std::size_t(i)];
        if (!slot)
            slot = std::make_unique<BallField>(to_ball_field(scene_.sites[std::size_t(i)].field));
        return *slot;
    }

    /// Keeps the candidates of node k that may be minimal somewhere on its box, and marks it
    /// a leaf when few are left or the box is small.
    void settle(std::size_t k) {
        Node& n = nodes_[k];
        const double cx = 0.5 * (n.x0 + n.x1), cy = 0.5 * (n.y0 + n.y1);
        // radii rounded up so that the box [c +- r] covers [x0, x1] x [y0, y1]
        const double rx = std::max(n.x1 - cx, cx - n.x0) * (1 + 4 * unit_roundoff);
        const double ry = std::max(n.y1 - cy, cy - n.y0) * (1 + 4 * unit_roundoff);
        ranges_.resize(n.candidates.size());
        double least_hi = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < n.candidates.size(); ++a) {
            ranges_[a] = enclose(fields_[std::size_t(n.candidates[a])], cx, cy, rx, ry, work_);
            least_hi = std::min(least_hi, ranges_[a].hi);
        }
        std::size_t kept = 0;
        for (std::size_t a = 0; a < n.candidates.size(); ++a)
            if (!(ranges_[a].lo > least_hi))
                n.candidates[kept++] = n.candidates[a];
        n.candidates.resize(kept);
        n.candidates.shrink_to_fit();
        const double side = std::max(n.x1 - n.x0, n.y1 - n.y0);
        const double root_side = std::max(nodes_[0].x1 - nodes_[0].x0, nodes_[0].y1 - nodes_[0].y0);
        n.leaf = n.candidates.size() <= 4 || n.depth >= 40 || side <= root_side * 0x1.0p-40;
    }

    std::size_t find_leaf(double x, double y) {
        std::size_t k = 0;
        while (!nodes_[k].leaf) {
            if (nodes_[k].child < 0)
                split(k);
            const Node& n = nodes_[k];
            const double mx = 0.5 * (n.x0 + n.x1), my = 0.5 * (n.y0 + n.y1);
            k = std::size_t(n.child + (x < mx ? 0 : 1) + (y < my ? 0 : 2));
        }
        return k;
    }

    void split(std::size_t k) {
        const std::size_t first = nodes_.size();
        for (int q = 0; q < 4; ++q) {
            const Node& n = nodes_[k]; // nodes_ may have grown
            const double mx = 0.5 * (n.x0 + n.x1), my = 0.5 * (n.y0 + n.y1);
            Node c;
            c.x0 = (q & 1) ? mx : n.x0;
            c.x1 = (q & 1) ? n.x1 : mx;
            c.y0 = (q & 2) ? my : n.y0;
            c.y1 = (q & 2) ? n.y1 : my;
            c.depth = n.depth + 1;
            c.candidates = n.candidates;
            nodes_.push_back(std::move(c));
            settle(nodes_.size() - 1);
        }
        nodes_[k].child = int(first);
        std::vector<int>().swap(nodes_[k].candidates); // inner nodes need no list
    }

    const Scene& scene_;
    std::vector<DoubleField> fields_;
    std::vector<std::unique_ptr<BallField>> balls_;
    std::vector<Node> nodes_;
    std::vector<Range> ranges_;
    std::vector<double> work_;
    std::vector<ValueBound> vals_;
    std::vector<int> near_;
};

// ---------------------------------------------------------------------------------------------
// Cells: polygons, a uniform grid over their bounding boxes, point location.

struct PolyRef {
    const Polygon* poly;
    int site;
    double x0, x1, y0, y1; ///< bounding box of the outer ring
};

/// Even-odd crossing parity of the horizontal ray from p to +x with ring r. Each segment is
/// taken from its lower end to its upper end, so that the rings of two cells that share a
/// segment compute the same predicate for it: a point is on one side for both.
bool ray_parity(const Ring& r, double px, double py) {
    bool inside = false;
    const auto& v = r.pts;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
        const Point2* a = &v[i];
        const Point2* b = &v[i + 1];
        if ((*a)[1] > (*b)[1])
            std::swap(a, b);
        if (!((*a)[1] <= py && py < (*b)[1]))
            continue;
        const double orient =
            ((*b)[0] - (*a)[0]) * (py - (*a)[1]) - ((*b)[1] - (*a)[1]) * (px - (*a)[0]);
        if (orient > 0)
            inside = !inside;
    }
    return inside;
}

bool contains(const PolyRef& r, double px, double py) {
    if (px < r.x0 || px > r.x1 || py < r.y0 || py > r.y1)
        return false;
    bool in = ray_parity(r.poly->outer, px, py);
    for (const Ring& h : r.poly->holes)
        in ^= ray_parity(h, px, py);
    return in;
}

double segment_distance2(const Point2& a, const Point2& b, double px, double py) {
    const double ux = b[0] - a[0], uy = b[1] - a[1];
    const double wx = px - a[0], wy = py - a[1];
    const double len2 = ux * ux + uy * uy;
    double t = len2 > 0 ? (wx * ux + wy * uy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double dx = wx - t * ux, dy = wy - t * uy;
    return dx * dx + dy * dy;
}

/// True when p is within `tol` of a ring of the polygon, not counting the segments that lie
/// on the domain's boundary (the cells end there for every diagram).
bool near_boundary(const Polygon& poly, const std::array<double, 4>& dom, double px, double py,
                   double tol) {
    const double tol2 = tol * tol;
    auto on_domain_side = [&](const Point2& a, const Point2& b) {
        return (a[0] == b[0] && (a[0] == dom[0] || a[0] == dom[1])) ||
               (a[1] == b[1] && (a[1] == dom[2] || a[1] == dom[3]));
    };
    auto ring_near = [&](const Ring& r) {
        for (std::size_t i = 0; i + 1 < r.pts.size(); ++i) {
            const Point2& a = r.pts[i];
            const Point2& b = r.pts[i + 1];
            // cheap reject by the segment's box grown by tol
            if (px < std::min(a[0], b[0]) - tol || px > std::max(a[0], b[0]) + tol ||
                py < std::min(a[1], b[1]) - tol || py > std::max(a[1], b[1]) + tol)
                continue;
            if (on_domain_side(a, b))
                continue;
            if (segment_distance2(a, b, px, py) < tol2)
                return true;
        }
        return false;
    };
    if (ring_near(poly.outer))
        return true;
    for (const Ring& h : poly.holes)
        if (ring_near(h))
            return true;
    return false;
}

class CellIndex {
  public:
    CellIndex(const Diagram& d) : dom_(d.domain) {
        for (const Cell& c : d.cells)
            for (const Polygon& p : c.polygons) {
                PolyRef r{&p, c.site, 0, 0, 0, 0};
                r.x0 = r.y0 = std::numeric_limits<double>::infinity();
                r.x1 = r.y1 = -std::numeric_limits<double>::infinity();
                for (const Point2& q : p.outer.pts) {
                    r.x0 = std::min(r.x0, q[0]);
                    r.x1 = std::max(r.x1, q[0]);
                    r.y0 = std::min(r.y0, q[1]);
                    r.y1 = std::max(r.y1, q[1]);
                }
                if (p.outer.pts.empty())
                    continue;
                polys_.push_back(r);
            }
        n_ = int(std::clamp(std::ceil(std::sqrt(double(polys_.size()))), 1.0, 2048.0));
        sx_ = double(n_) / (dom_[1] - dom_[0]);
        sy_ = double(n_) / (dom_[3] - dom_[2]);
        // Counting sort of (grid cell, polygon) pairs into a CSR layout.
        start_.assign(std::size_t(n_) * std::size_t(n_) + 1, 0);
        auto each_cell = [&](const PolyRef& r, auto&& f) {
            const int i0 = col(r.x0), i1 = col(r.x1), j0 = row(r.y0), j1 = row(r.y1);
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i)
                    f(std::size_t(i + n_ * j));
        };
        for (const PolyRef& r : polys_)
            each_cell(r, [&](std::size_t g) { ++start_[g + 1]; });
        for (std::size_t g = 1; g < start_.size(); ++g)
            start_[g] += start_[g - 1];
        items_.resize(start_.back());
        std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t k = 0; k < polys_.size(); ++k)
            each_cell(polys_[k], [&](std::size_t g) { items_[fill[g]++] = int(k); });
    }

    /// The polygons containing p (indices into polys()).
    void locate(double px, double py, std::vector<int>& out) const {
        out.clear();
        const std::size_t g = std::size_t(col(px) + n_ * row(py));
        for (std::size_t k = start_[g]; k < start_[g + 1]; ++k)
            if (contains(polys_[std::size_t(items_[k])], px, py))
                out.push_back(items_[k]);
    }
    const std::vector<PolyRef>& polys() const { return polys_; }

  private:
    int col(double x) const {
        const double t = std::floor((x - dom_[0]) * sx_);
        return int(std::clamp(t, 0.0, double(n_ - 1)));
    }
    int row(double y) const {
        const double t = std::floor((y - dom_[2]) * sy_);
        return int(std::clamp(t, 0.0, double(n_ - 1)));
    }

    std::array<double, 4> dom_;
    std::vector<PolyRef> polys_;
    int n_ = 1;
    double sx_ = 1, sy_ = 1;
    std::vector<std::size_t> start_;
    std::vector<int> items_;
};

} // namespace

VerifyReport verify_diagram(const Scene& scene, const Diagram& diagram, long samples,
                            std::uint64_t seed) {
    const std::size_t n = scene.sites.size();
    if (diagram.cells.size() != n)
        throw VerifyError("the diagram has " + std::to_string(diagram.cells.size()) +
                          " cells, the scene " + std::to_string(n) + " sites");
    for (std::size_t i = 0; i < n; ++i) {
        const int s = diagram.cells[i].site;
        if (s < 0 || std::size_t(s) >= n)
            throw VerifyError("cell " + std::to_string(i) + " names site " + std::to_string(s) +
                              ", which the scene does not have");
    }
    if (diagram.domain != scene.domain)
        throw VerifyError("the diagram's domain is not the scene's");
    if (samples < 0)
        throw VerifyError("the number of samples is negative");

    const auto& dom = scene.domain;
    const double eps = diagram.eps > 0 ? diagram.eps : scene.eps;
    const CellIndex index(diagram);
    Oracle oracle(scene);
    Xoshiro256 rng(seed);

    VerifyReport rep;
    rep.samples = samples;
    std::vector<int> found;
    for (long s = 0; s < samples; ++s) {
        const double px = std::min(dom[0] + rng.uniform() * (dom[1] - dom[0]), dom[1]);
        const double py = std::min(dom[2] + rng.uniform() * (dom[3] - dom[2]), dom[3]);
        index.locate(px, py, found);
        auto wrong = [&](int truth) {
            ++rep.wrong;
            if (rep.first_wrong.size() < 10) {
                WrongSample w;
                w.p = {px, py};
                for (int k : found)
                    w.cells.push_back(index.polys()[std::size_t(k)].site);
                w.truth = truth;
                rep.first_wrong.push_back(std::move(w));
            }
        };
        if (found.size() != 1) {
            ++rep.counted;
            wrong(-1);
            continue;
        }
        const PolyRef& cell = index.polys()[std::size_t(found[0])];
        if (near_boundary(*cell.poly, dom, px, py, 2 * eps)) {
            ++rep.skipped;
            ++rep.skipped_boundary;
            continue;
        }
        const Oracle::Result r = oracle.argmin(px, py, rep.arb_evaluations);
        if (r.answer == Oracle::Answer::tie) {
            ++rep.skipped;
            ++rep.skipped_tie;
            continue;
        }
        ++rep.counted;
        if (r.site != cell.site)
            wrong(r.site);
    }
    return rep;
}

std::vector<int> true_argmin(const Scene& scene, const std::vector<Point2>& points) {
    Oracle oracle(scene);
    long arb = 0;
    std::vector<int> out;
    out.reserve(points.size());
    const auto& d = scene.domain;
    for (const Point2& p : points) {
        if (!(p[0] >= d[0] && p[0] <= d[1] && p[1] >= d[2] && p[1] <= d[3]))
            throw std::invalid_argument("true_argmin: a point lies outside the domain");
        const Oracle::Result r = oracle.argmin(p[0], p[1], arb);
        out.push_back(r.answer == Oracle::Answer::unique ? r.site : -1);
    }
    return out;
}

std::string summary(const VerifyReport& r) {
    return "wrong " + std::to_string(r.wrong) + ", counted " + std::to_string(r.counted) +
           ", skipped-as-ties " + std::to_string(r.skipped);
}

} // namespace algvor
