// Root isolation (algebra/roots/isolate.hpp) of 1-variable patches made from polynomials
// with known rational roots. Every certificate is checked exactly: the unit parameters of
// the returned intervals are mapped back to x = a + t (b - a) in Rationals, signs at the ends
// are signs of the exact polynomial, and root counts are counts of the known roots.
#include "oracle.hpp"

#include "algebra/roots/isolate.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <functional>
#include <stdexcept>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

using namespace algvor;
using namespace algvor::test;

namespace {

struct KnownRoot {
    Rational x;
    int mult = 1;
};

/// A polynomial with exactly the given real roots: lead prod (x - r)^m, times x^2 + q
/// (no real roots) when q > 0.
Polynomial from_roots(const std::vector<KnownRoot>& roots, const Rational& lead,
                      const Rational& q = Rational(0)) {
    const Polynomial x = Polynomial::variable(1, 0);
    Polynomial f(1, lead);
    for (const auto& r : roots)
        for (int k = 0; k < r.mult; ++k)
            f = f * (x - Polynomial(1, r.x));
    if (0 < q.sign())
        f = f * (x * x + Polynomial(1, q));
    return f;
}

std::string fmt(const RootInterval& r) {
    return "[" + algvor::test::fmt(r.lo) + ", " + algvor::test::fmt(r.hi) + "] " +
           (r.kind == RootInterval::Kind::isolated ? "isolated" : "cluster") + " max_roots " +
           std::to_string(r.max_roots) + (r.refined ? " refined" : "");
}

std::string fmt(const std::vector<RootInterval>& out) {
    std::string s = "\nintervals:";
    for (const auto& r : out)
        s += "\n  " + fmt(r);
    return s;
}

struct Problem {
    std::vector<KnownRoot> roots;
    Rational lead{1};
    Rational q; // x^2 + q factor when q > 0
    double a = 0, b = 1;

    std::string describe(int case_no) const {
        std::string s = case_header(case_no) + "\nroots:";
        for (const auto& r : roots)
            s.append(" ").append(r.x.str() + (r.mult > 1 ? "^" + std::to_string(r.mult) : ""));
        s += "\nlead " + lead.str() + (q.sign() > 0 ? ", times x^2 + " + q.str() : "");
        s += "\ninterval [" + algvor::test::fmt(a) + ", " + algvor::test::fmt(b) + "]";
        return s;
    }
};

enum class Conversion { from_power, exact_rounded };

const char* to_string(Conversion c) {
    return c == Conversion::from_power ? "from_power" : "exact coefficients rounded";
}

/// The patch of f over [a, b]: from_power (the library's conversion), or the exact
/// Bernstein coefficients rounded down to doubles with rad = the largest rounding step (the
/// tightest enclosure doubles allow: it tests isolation apart from the conversion).
Patch patch_of(const Polynomial& f, double a, double b, Conversion conv = Conversion::from_power) {
    Box box;
    box.nvars = 1;
    box.lo[0] = a;
    box.hi[0] = b;
    if (conv == Conversion::from_power)
        return from_power(f, box);
    const Grid<Rational> e = exact_bernstein(f.dense(), ExactBox(box));
    Patch p(1, e.deg);
    for (std::size_t k = 0; k < e.c.size(); ++k) {
        p.c[k] = e.c[k].to_double_down();
        p.rad = std::max(p.rad, e.c[k].to_double_up() - p.c[k]); // exact: one ulp or zero
    }
    return p;
}

/// Checks every promise of isolate_roots' contract against the known roots; "" if all hold.
std::string isolation_failure(const Problem& pr, const Polynomial& f, const Patch& p,
                              const std::vector<RootInterval>& out, const IsolateOptions& opt) {
    const Rational A = Rational::from_double(pr.a), W = Rational::from_double(pr.b) - A;
    auto map = [&](double t) { return A + Rational::from_double(t) * W; };
    auto value_sign = [&](const Rational& x) { return f.evaluate(&x).sign(); };
    // Known roots in [X0, X1], with multiplicity.
    auto count = [&](const Rational& x0, const Rational& x1) {
        int n = 0;
        for (const auto& r : pr.roots)
            if (x0 <= r.x && r.x <= x1)
                n += r.mult;
        return n;
    };
    for (std::size_t k = 0; k < out.size(); ++k) {
        const RootInterval& r = out[k];
        const std::string which = "interval " + fmt(r) + ": ";
        if (!(0 <= r.lo && r.lo <= r.hi && r.hi <= 1))
            return which + "not inside [0, 1]";
        if (k > 0) {
            const RootInterval& prev = out[k - 1];
            if (!(prev.hi <= r.lo))
                return which + "not sorted and disjoint with " + fmt(prev);
            if (prev.hi == r.lo && value_sign(map(r.lo)) == 0)
                return which + "shares the root at its lower end with " + fmt(prev);
        }
        const Rational x0 = map(r.lo), x1 = map(r.hi);
        const int n = count(x0, x1);
        if (r.kind == RootInterval::Kind::isolated) {
            if (r.lo < r.hi) {
                const int s0 = value_sign(x0), s1 = value_sign(x1);
                if (s0 == 0 || s1 == 0 || s0 == s1)
                    return which + "no exact sign change: signs " + std::to_string(s0) + ", " +
                           std::to_string(s1) + " at x = " + x0.str() + ", " + x1.str();
            } else {
                if (r.lo != 0 && r.lo != 1)
                    return which + "a point interval inside (0, 1)";
                if (value_sign(x0) != 0)
                    return which + "a point interval at a non-root";
            }
            if (n != 1)
                return which + "isolated but holds " + std::to_string(n) +
                       " known roots (with multiplicity)";
            if (r.max_roots != 1)
                return which + "isolated with max_roots != 1";
        } else if (r.max_roots < n) {
            return which + "cluster holds " + std::to_string(n) + " roots (with multiplicity)";
        }
        if (r.refined && !(r.hi - r.lo <= opt.width))
            return which + "refined but wider than width";
        // Refinement may stop early only where the sign is undecidable: at the midpoint of
        // an unrefined isolating interval the value enclosure must contain zero.
        if (r.kind == RootInterval::Kind::isolated && r.lo < r.hi && !r.refined) {
            const double m = 0.5 * r.lo + 0.5 * r.hi;
            if (!evaluate_unit(p, &m).contains_zero())
                return which + "unrefined, yet the sign at its midpoint is certain";
        }
    }
    for (const auto& root : pr.roots) {
        if (root.x < A || A + W < root.x)
            continue;
        bool found = false;
        for (const auto& r : out)
            found = found || (map(r.lo) <= root.x && root.x <= map(r.hi));
        if (!found)
            return "root " + root.x.str() + " in no interval";
    }
    return "";
}

struct Outcome {
    std::vector<RootInterval> out;
    std::string msg;
};

bool far(const Problem& pr) {
    return std::fabs(pr.a) > 50 || std::fabs(pr.b) > 50;
}

/// Options for a random problem. Through from_power, far from the origin or near a triple
/// root, the enclosure decides nothing over a stretch (the radius exceeds |f|), and with the
/// default cluster width the subdivision then takes seconds to minutes (see "isolate_roots
/// gives up promptly ..."): there a coarse cluster width keeps the run short. The checks
/// are the same.
IsolateOptions options_for(const Problem& pr, Conversion conv) {
    IsolateOptions opt;
    bool hard = far(pr);
    for (const auto& r : pr.roots)
        hard = hard || r.mult >= 3;
    if (hard && conv == Conversion::from_power)
        opt.cluster_width = 0x1p-12;
    return opt;
}

Outcome run(const Problem& pr, int case_no, Conversion conv, const IsolateOptions& opt) {
    const Polynomial f = from_roots(pr.roots, pr.lead, pr.q);
    const Patch p = patch_of(f, pr.a, pr.b, conv);
    Outcome o;
    o.out = isolate_roots(p, opt);
    o.msg = isolation_failure(pr, f, p, o.out, opt);
    if (!o.msg.empty())
        o.msg += pr.describe(case_no) + "\npatch by " + to_string(conv) + ": " +
                 algvor::test::fmt(p) + fmt(o.out);
    return o;
}

Outcome run(const Problem& pr, int case_no, Conversion conv) {
    return run(pr, case_no, conv, options_for(pr, conv));
}

constexpr Conversion conversions[] = {Conversion::from_power, Conversion::exact_rounded};

/// A random rational p/q with q <= 1000 in [lo, hi] (doubles with few bits), roughly.
Rational random_rational_in(Rng& rng, double lo, double hi) {
    const long q = uniform_int(rng, 1, 1000);
    const double x = uniform_real(rng, lo, hi);
    return Rational(long(std::floor(x * double(q))), (unsigned long)q);
}

/// A random interval [a, b]: dyadic, arbitrary doubles, or far from the origin.
void random_interval(Rng& rng, double& a, double& b) {
    switch (uniform_int(rng, 0, 2)) {
    case 0:
        a = std::ldexp(double(uniform_int(rng, -8, 4)), -int(uniform_int(rng, 0, 2)));
        b = a + std::ldexp(1.0, int(uniform_int(rng, -1, 3)));
        break;
    case 1:
        a = uniform_real(rng, -5, 2);
        b = a + uniform_real(rng, 0.5, 6);
        break;
    default:
        a = uniform_real(rng, 100, 1000);
        b = a + uniform_real(rng, 0.5, 6);
        break;
    }
}

Rational random_lead(Rng& rng) {
    Rational l(uniform_int(rng, 1, 40), (unsigned long)uniform_int(rng, 1, 9));
    return coin(rng, 50) ? Rational(0) - l : l;
}

bool inside(const Rational& x, double a, double b) {
    return Rational::from_double(a) <= x && x <= Rational::from_double(b);
}

constexpr int cases = 150;

/// Whether the unit parameter t is a split point of the subdivision (k / 2^j, j <= 31).
bool on_split_point(const Rational& t) {
    const fmpz* den = fmpq_denref(t.get());
    return fmpz_bits(den) <= 32 && fmpz_val2(den) + 1 == fmpz_bits(den);
}

/// Runs f in a child process (fork): its exit status if it ends within `seconds`, else -1
/// (the child is killed). Keeps a test of a hang from hanging the test run.
int exit_status_within(double seconds, const std::function<int()>& f) {
    const pid_t pid = fork();
    if (pid < 0)
        return -2;
    if (pid == 0)
        _exit(f());
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
        if (waitpid(pid, &status, WNOHANG) == pid)
            return WIFEXITED(status) ? WEXITSTATUS(status) : -3;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
}

} // namespace

TEST_CASE("simple rational roots are isolated, certified and refined", "[isolate]") {
    Rng rng = make_rng(0x1501);
    int isolated = 0, expected = 0, refined = 0;
    for (int i = 0; i < cases; ++i) {
        Problem pr;
        random_interval(rng, pr.a, pr.b);
        pr.lead = random_lead(rng);
        if (coin(rng, 30))
            pr.q = Rational(uniform_int(rng, 1, 9), 4);
        const int n = int(uniform_int(rng, 1, 7));
        const double span = pr.b - pr.a;
        for (int k = 0; k < n; ++k) {
            // Mostly inside, some outside the interval.
            const Rational x = random_rational_in(rng, pr.a - 0.3 * span, pr.b + 0.3 * span);
            bool dup = false;
            for (const auto& r : pr.roots)
                dup = dup || r.x == x;
            if (!dup)
                pr.roots.push_back({x, 1});
        }
        // Tightness: with the tightest enclosure (rounded exact coefficients), roots at least
        // 1e-2 of the interval apart (and from its ends) are each in an isolating interval
        // of their own, never in a cluster. (Not so through from_power, whose radius can be
        // 1e-6 of max |b| already on [-3.5, -3] at degree 7: seed 20261213, case 22.)
        bool well_separated = true;
        int in_box = 0;
        const Rational gap = Rational::from_double(1e-2 * span);
        for (const auto& r : pr.roots) {
            if (!inside(r.x, pr.a, pr.b))
                continue;
            ++in_box;
            const Rational d0 = r.x - Rational::from_double(pr.a),
                           d1 = Rational::from_double(pr.b) - r.x;
            well_separated = well_separated && gap <= d0 && gap <= d1;
            // A root on a split point (a dyadic unit parameter) shows up on both sides and
            // comes out as a cluster, however simple it is: not counted here.
            well_separated = well_separated && !on_split_point(d0 / (d0 + d1));
            for (const auto& s : pr.roots) {
                if (&s == &r)
                    continue;
                const Rational d = r.x - s.x;
                well_separated = well_separated && !(Rational(0) - gap <= d && d <= gap);
            }
        }
        for (const Conversion conv : conversions) {
            const Outcome o = run(pr, i, conv);
            CHECK(o.msg == "");
            if (!well_separated || conv != Conversion::exact_rounded)
                continue;
            int good = 0;
            for (const auto& r : o.out) {
                good += r.kind == RootInterval::Kind::isolated;
                refined += r.refined;
            }
            std::string msg;
            if (good != in_box || int(o.out.size()) != in_box)
                msg = std::to_string(in_box) + " well separated roots, " + std::to_string(good) +
                      " isolating intervals, patch by " + to_string(conv) + pr.describe(i) +
                      fmt(o.out);
            CHECK(msg == "");
            expected += in_box;
            isolated += good;
        }
    }
    INFO(isolated << " of " << expected << " well separated roots isolated, " << refined
                  << " refined to the width");
    CHECK(expected > cases); // the tightness check did run
}

TEST_CASE("roots 1e-8 apart are separated or share a cluster, never an isolating interval",
          "[isolate]") {
    Rng rng = make_rng(0x1502);
    int separated = 0, clustered = 0;
    for (int i = 0; i < cases; ++i) {
        Problem pr;
        random_interval(rng, pr.a, pr.b);
        pr.lead = random_lead(rng);
        const Rational r =
            random_rational_in(rng, pr.a + 0.1 * (pr.b - pr.a), pr.b - 0.1 * (pr.b - pr.a));
        const Rational r2 = r + Rational(1, 100000000);
        pr.roots = {{r, 1}, {r2, 1}};
        if (coin(rng, 50))
            pr.roots.push_back({random_rational_in(rng, pr.a, pr.b), 1});
        if (pr.roots.size() == 3 && (pr.roots[2].x == r || pr.roots[2].x == r2))
            pr.roots.pop_back();
        for (const Conversion conv : conversions) {
            const Outcome o = run(pr, i, conv);
            CHECK(o.msg == ""); // an isolated interval holding both would fail here
            const Rational A = Rational::from_double(pr.a), W = Rational::from_double(pr.b) - A;
            for (const auto& iv : o.out) {
                const Rational x0 = A + Rational::from_double(iv.lo) * W;
                const Rational x1 = A + Rational::from_double(iv.hi) * W;
                const bool has1 = x0 <= r && r <= x1, has2 = x0 <= r2 && r2 <= x1;
                if (has1 && has2)
                    ++clustered;
                if (has1 != has2)
                    ++separated;
            }
        }
    }
    INFO("pairs separated: " << separated / 2 << ", in one cluster: " << clustered);
    CHECK(separated + clustered >= cases);
}

TEST_CASE("a double root lies in a cluster with max_roots >= 2", "[isolate]") {
    Rng rng = make_rng(0x1503);
    for (int i = 0; i < cases; ++i) {
        Problem pr;
        random_interval(rng, pr.a, pr.b);
        pr.lead = random_lead(rng);
        const Rational r =
            random_rational_in(rng, pr.a + 0.05 * (pr.b - pr.a), pr.b - 0.05 * (pr.b - pr.a));
        pr.roots = {{r, int(uniform_int(rng, 2, 3))}};
        for (int k = int(uniform_int(rng, 0, 3)); k > 0; --k) {
            const Rational s = random_rational_in(rng, pr.a, pr.b);
            if (!(s == r))
                pr.roots.push_back({s, 1});
        }
        for (const Conversion conv : conversions) {
            const Outcome o = run(pr, i, conv);
            CHECK(o.msg == "");
            // The interval holding r: a cluster with room for the multiplicity.
            const Rational A = Rational::from_double(pr.a), W = Rational::from_double(pr.b) - A;
            std::string msg = "no cluster with max_roots >= " + std::to_string(pr.roots[0].mult) +
                              " holds the multiple root, patch by " + to_string(conv) +
                              pr.describe(i) + fmt(o.out);
            for (const auto& iv : o.out)
                if (A + Rational::from_double(iv.lo) * W <= r &&
                    r <= A + Rational::from_double(iv.hi) * W &&
                    iv.kind == RootInterval::Kind::cluster && iv.max_roots >= pr.roots[0].mult)
                    msg = "";
            CHECK(msg == "");
        }
    }
}

TEST_CASE("roots exactly at the ends of the interval are found", "[isolate]") {
    Rng rng = make_rng(0x1504);
    for (int i = 0; i < cases; ++i) {
        Problem pr;
        random_interval(rng, pr.a, pr.b);
        if (coin(rng, 40)) { // integer ends: exact conversions, rad may be 0
            pr.a = double(uniform_int(rng, -3, 2));
            pr.b = pr.a + double(uniform_int(rng, 1, 3));
        }
        pr.lead = coin(rng, 50) ? Rational(1) : random_lead(rng);
        const long ends = uniform_int(rng, 1, 3); // 1: a, 2: b, 3: both
        if (ends & 1)
            pr.roots.push_back({Rational::from_double(pr.a), 1});
        if (ends & 2)
            pr.roots.push_back({Rational::from_double(pr.b), 1});
        for (int k = int(uniform_int(rng, 0, 3)); k > 0; --k) {
            const Rational s = random_rational_in(rng, pr.a, pr.b);
            bool dup = false;
            for (const auto& r : pr.roots)
                dup = dup || r.x == s;
            if (!dup)
                pr.roots.push_back({s, 1});
        }
        for (const Conversion conv : conversions)
            CHECK(run(pr, i, conv).msg == "");
    }
}

TEST_CASE("roots just outside the interval give no isolating interval", "[isolate]") {
    Rng rng = make_rng(0x1505);
    for (int i = 0; i < cases; ++i) {
        Problem pr;
        random_interval(rng, pr.a, pr.b);
        pr.lead = random_lead(rng);
        const Rational A = Rational::from_double(pr.a), B = Rational::from_double(pr.b);
        const Rational W = B - A;
        // delta = W 10^-e: from clearly outside to within rounding of the end.
        Rational delta = W;
        for (int e = int(uniform_int(rng, 3, 16)); e > 0; --e)
            delta = delta / Rational(10);
        const long which = uniform_int(rng, 1, 3);
        if (which & 1)
            pr.roots.push_back({A - delta, 1});
        if (which & 2)
            pr.roots.push_back({B + delta, 1});
        if (coin(rng, 50))
            pr.roots.push_back({A - delta - delta, 1}); // a close pair outside
        // An isolating interval would need a known root inside: isolation_failure says so.
        for (const Conversion conv : conversions)
            CHECK(run(pr, i, conv).msg == "");
    }
}

TEST_CASE("Wilkinson-like clustered roots", "[isolate]") {
    // from_power runs with a coarse cluster width: with the default, these take minutes
    // ("isolate_roots gives up promptly ..."). Rounded exact coefficients use the defaults.
    std::vector<Problem> problems;
    std::vector<std::string> names;
    {
        Problem pr;
        for (int k = 1; k <= 20; ++k)
            pr.roots.push_back({Rational(k, 21), 1});
        problems.push_back(pr);
        names.push_back("20 equally spaced roots k/21 in [0, 1]");
    }
    {
        Problem pr;
        pr.b = 21;
        for (int k = 1; k <= 20; ++k)
            pr.roots.push_back({Rational(k), 1});
        problems.push_back(pr);
        names.push_back("Wilkinson's polynomial, roots 1..20 on [0, 21]");
    }
    {
        Problem pr;
        for (int k = 0; k < 6; ++k)
            pr.roots.push_back({Rational(1, 2) + Rational(k, 1ul << 20), 1});
        pr.roots.push_back({Rational(1, 10), 1});
        problems.push_back(pr);
        names.push_back("six roots 1/2 + k 2^-20, and 1/10");
    }
    {
        Problem pr;
        pr.a = 1000;
        pr.b = 1001.5;
        for (int k = 0; k < 5; ++k)
            pr.roots.push_back({Rational(1000) + Rational(1, 3) + Rational(k, 1000000), 1});
        problems.push_back(pr);
        names.push_back("roots 1000 + 1/3 + k 1e-6 on [1000, 1001.5]");
    }
    for (int m = 1; m <= 3; ++m) {
        Problem pr;
        pr.a = -1;
        pr.b = 3; // unit parameter 1/2 (the first split point) is x = 1
        pr.roots = {{Rational(1), m}, {Rational(1, 7), 1}};
        problems.push_back(pr);
        names.push_back("a root of multiplicity " + std::to_string(m) +
                        " on the first split point");
    }
    {
        // Closer than cluster_width, either side of a split point: two touching clusters,
        // one root each, whose merged bound must count both.
        Problem pr;
        pr.roots = {{Rational(1, 2) - Rational::from_double(0x1p-45), 1},
                    {Rational(1, 2) + Rational::from_double(0x1p-45), 1},
                    {Rational(1, 5), 1}};
        problems.push_back(pr);
        names.push_back("two roots 2^-45 either side of the first split point");
    }
    {
        Problem pr;
        for (int k = 0; k < 4; ++k)
            pr.roots.push_back({Rational(1, 3) + Rational(k, 1000), 1});
        pr.roots.push_back({Rational(4, 5), 2});
        problems.push_back(pr);
        names.push_back("four roots 1e-3 apart and a double root");
    }
    for (std::size_t k = 0; k < problems.size(); ++k) {
        INFO(names[k]);
        IsolateOptions coarse;
        coarse.cluster_width = 0x1p-12;
        CHECK(run(problems[k], int(k), Conversion::from_power, coarse).msg == "");
        const Outcome o = run(problems[k], int(k), Conversion::exact_rounded, IsolateOptions{});
        CHECK(o.msg == "");
        if (k < 2) {
            // With the tightest enclosure each of the 20 roots is certified on its own.
            int isolated = 0;
            for (const auto& r : o.out)
                isolated += r.kind == RootInterval::Kind::isolated;
            CHECK(isolated == 20);
        }
    }
}

TEST_CASE("isolate_roots gives up promptly where the enclosure carries no sign information",
          "[isolate][performance]") {
    // Where |f| < rad over a stretch, no coefficient there is ever decided, yet the
    // subdivision goes on down to cluster_width = 2^-30 all along it: 2^30 pieces per unit
    // length, time doubling per level (minutes). With every coefficient undecided
    // (|c_k| <= rad), every sub-piece's are too, so splitting cannot help. Real inputs hit
    // this: Wilkinson-like roots k/21 (from_power gives rad 5.7e-13 > |f| ~ 1e-15 in the
    // middle), or 7 roots near x = 827 on [825.96, 828.31] (rad 1.9e7 > |c_k| ~ 4.3e6).
    SECTION("every coefficient undecided") {
        Patch p(1, {7, 0, 0});
        for (auto& c : p.c)
            c = -1;
        p.rad = 4;
        // The answer must be a cluster covering [0, 1] (the zero polynomial is admitted).
        const int status = exit_status_within(5.0, [&p] {
            const auto out = isolate_roots(p);
            const bool ok = out.size() == 1 && out[0].kind == RootInterval::Kind::cluster &&
                            out[0].lo == 0 && out[0].hi == 1 && out[0].max_roots >= 7;
            return ok ? 0 : 1;
        });
        INFO("exit status " << status << " (-1: did not finish within 5 s, 1: wrong answer)");
        CHECK(status == 0);
    }
    SECTION("roots k/21, k = 1..20, through from_power over [0, 1]") {
        Problem pr;
        for (int k = 1; k <= 20; ++k)
            pr.roots.push_back({Rational(k, 21), 1});
        const int status = exit_status_within(5.0, [&pr] {
            return run(pr, 0, Conversion::from_power, IsolateOptions{}).msg.empty() ? 0 : 1;
        });
        INFO("exit status " << status << " (-1: did not finish within 5 s, 1: contract broken)");
        CHECK(status == 0);
    }
    SECTION("a simple root away from an undecided stretch is still isolated") {
        // (x - 1/4)^6 (x - 4/5) with rad raised to 1e-7: undecided on about [0.18, 0.32].
        // A work limit spent there would leave the simple root 4/5 in a cluster; stopping
        // where nothing is decided (or where nothing can be) isolates it.
        Problem pr;
        pr.roots = {{Rational(1, 4), 6}, {Rational(4, 5), 1}};
        const Polynomial f = from_roots(pr.roots, pr.lead);
        Patch p = patch_of(f, 0, 1, Conversion::exact_rounded);
        p.rad = 1e-7; // still an enclosure: only wider
        const int status = exit_status_within(5.0, [&] {
            const IsolateOptions opt;
            const auto out = isolate_roots(p, opt);
            if (!isolation_failure(pr, f, p, out, opt).empty())
                return 1;
            for (const auto& r : out)
                if (r.kind == RootInterval::Kind::isolated && r.lo <= 0.8 && 0.8 <= r.hi)
                    return 0;
            return 2;
        });
        INFO("exit status "
             << status
             << " (-1: did not finish within 5 s, 1: contract broken, 2: 4/5 not isolated)");
        CHECK(status == 0);
    }
}

TEST_CASE("a root proved exact at an end (rad == 0) next to a root within width",
          "[isolate][end-root]") {
    // f = x (x - 2^-45) on [0, 1]: integer-friendly coefficients, so the conversion is
    // exact (rad == 0) and the end root 0 is "proved". The second root lies below the
    // refinement width 2^-40 from it.
    Problem pr;
    pr.roots = {{Rational(0), 1}, {Rational::from_double(0x1p-45), 1}};
    const Polynomial f = from_roots(pr.roots, pr.lead);
    const Patch p = patch_of(f, 0, 1);
    REQUIRE(p.rad == 0); // the premise: an exact patch
    const IsolateOptions opt;
    const auto out = isolate_roots(p, opt);
    CHECK(isolation_failure(pr, f, p, out, opt) == "");
}

TEST_CASE("a double root proved exact at an end (rad == 0)", "[isolate][end-root]") {
    // f = x^2 (x^2 - 6x + 6) on [0, 1]: Bernstein coefficients 0, 0, 1, 3/2, 1, all exact.
    // 0 is a double root; the other roots 3 +- sqrt(3) lie outside.
    Problem pr;
    pr.roots = {{Rational(0), 2}};
    const Polynomial f = Polynomial::parse("x^2*(x^2 - 6*x + 6)", 1);
    const Patch p = patch_of(f, 0, 1);
    REQUIRE(p.rad == 0);
    const IsolateOptions opt;
    const auto out = isolate_roots(p, opt);
    CHECK(isolation_failure(pr, f, p, out, opt) == "");
}

TEST_CASE("max_sign_variations counts Descartes' bound over the admitted signs",
          "[isolate][descartes]") {
    auto patch = [](std::vector<double> c, double rad) {
        Patch p(1, {int(c.size()) - 1, 0, 0});
        p.c = std::move(c);
        p.rad = rad;
        return p;
    };
    // Hand counts.
    CHECK(max_sign_variations(patch({1, -1, 1}, 0)) == 2);
    CHECK(max_sign_variations(patch({1, 0, -1}, 0)) == 1); // exact zeros do not count
    CHECK(max_sign_variations(patch({1, 0, 0, 1}, 0)) == 0);
    CHECK(max_sign_variations(patch({0, 0, 0}, 0)) == 0);
    CHECK(max_sign_variations(patch({-2, -1, 3, 4, -5}, 0)) == 2);
    CHECK(max_sign_variations(patch({1, 0.1, -1}, 0.5)) == 1); // + ? -
    CHECK(max_sign_variations(patch({1, 0, 1}, 0.5)) == 2);    // + ? +
    CHECK(max_sign_variations(patch({0.1, 0.1, 0.1}, 1)) == 2);
    CHECK(max_sign_variations(patch({0.1, 0.1, 0.1, 0.1}, 1)) == 3);
    CHECK(max_sign_variations(patch({5, 4, 3}, 2.9999999999999996)) == 0); // 3 - rad > 0
    CHECK(max_sign_variations(patch({5, 4, 3}, 3)) == 1); // 3 - rad = 0: the end may be 0
    CHECK(max_sign_variations(patch({5, 4, 3, -1}, 2.5)) == 1);

    // Brute force over the sign choices of the undecided coefficients.
    Rng rng = make_rng(0x1507);
    for (int i = 0; i < 300; ++i) {
        const int n = int(uniform_int(rng, 0, 8));
        std::vector<double> c(std::size_t(n) + 1);
        for (auto& v : c)
            v = coin(rng, 20) ? 0.0 : double(uniform_int(rng, -4, 4)) / 2;
        const double rad = coin(rng, 30) ? 0.0 : double(uniform_int(rng, 0, 4)) / 4;
        // Signs a coefficient may take: certain when |c| > rad (c = 0, rad = 0 is skipped).
        std::vector<std::vector<int>> options;
        for (double v : c) {
            if (rad == 0 && v == 0)
                continue;
            if (v - rad > 0)
                options.push_back({1});
            else if (v + rad < 0)
                options.push_back({-1});
            else
                options.push_back({-1, 1});
        }
        int best = 0;
        std::vector<std::size_t> pick(options.size(), 0);
        while (true) {
            int var = 0;
            for (std::size_t k = 1; k < options.size(); ++k)
                var += options[k][pick[k]] != options[k - 1][pick[k - 1]];
            best = std::max(best, var);
            std::size_t k = 0;
            while (k < pick.size() && ++pick[k] == options[k].size())
                pick[k++] = 0;
            if (k == pick.size())
                break;
        }
        std::string msg;
        const Patch p = patch(c, rad);
        if (max_sign_variations(p) != best)
            msg = "got " + std::to_string(max_sign_variations(p)) + ", brute force " +
                  std::to_string(best) + " for " + algvor::test::fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("isolate_roots on degenerate patches", "[isolate]") {
    Patch zero(1, {3, 0, 0});
    auto out = isolate_roots(zero);
    REQUIRE(out.size() == 1);
    CHECK(out[0].kind == RootInterval::Kind::cluster);
    CHECK(out[0].lo == 0);
    CHECK(out[0].hi == 1);

    Patch c(1, {0, 0, 0});
    c.c[0] = 2;
    c.rad = 1;
    CHECK(isolate_roots(c).empty()); // a constant of certain sign has no root
    c.rad = 2;
    out = isolate_roots(c);
    REQUIRE(out.size() == 1);
    CHECK(out[0].kind == RootInterval::Kind::cluster);

    // A linear patch with a root at 1/3: one refined isolating interval around it.
    Patch lin(1, {1, 0, 0});
    lin.c = {-1, 2};
    out = isolate_roots(lin);
    REQUIRE(out.size() == 1);
    CHECK(out[0].kind == RootInterval::Kind::isolated);
    CHECK(out[0].refined);
    CHECK(out[0].lo < 1.0 / 3);
    CHECK(1.0 / 3 < out[0].hi);

    Patch two(2, {1, 1, 0});
    CHECK_THROWS_AS(isolate_roots(two), std::invalid_argument);
    CHECK_THROWS_AS(max_sign_variations(two), std::invalid_argument);
}
