// Root isolation on the ladder (certify/ladder/line_roots.hpp) against roots known exactly
// by construction: products of linear factors with rational roots, some closer together
// than doubles can separate, some on the ends of the interval or on a split point.
#include "certify/ladder/line_roots.hpp"

#include "algebra/bernstein/patch.hpp"
#include "algebra/roots/isolate.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace algvor;

namespace {

Polynomial poly1(const std::string& text) {
    return Polynomial::parse(text, 1);
}

// The unit parameter of u on [lo, hi], exactly.
Rational unit(const Rational& u, double lo, double hi) {
    return (u - Rational::from_double(lo)) /
           (Rational::from_double(hi) - Rational::from_double(lo));
}

// Every root is in exactly one enclosure and every enclosure holds exactly one root.
void check_enclosures(const LineRoots& r, const std::vector<Rational>& roots, double lo,
                      double hi) {
    REQUIRE(r.decided);
    REQUIRE(r.roots.size() == roots.size());
    for (std::size_t k = 0; k < roots.size(); ++k) {
        const Rational t = unit(roots[k], lo, hi);
        int holding = 0;
        for (const LineRoot& e : r.roots)
            holding += Rational::from_double(e.lo) <= t && t <= Rational::from_double(e.hi);
        INFO("root " << roots[k].str() << " (t = " << t.str() << ")");
        CHECK(holding == 1);
        CHECK(r.roots[k].hi - r.roots[k].lo <= 0x1p-43);
    }
    for (std::size_t k = 1; k < r.roots.size(); ++k)
        CHECK(r.roots[k - 1].hi < r.roots[k].lo);
}

} // namespace

TEST_CASE("restrict_to_line is p on the line, exactly", "[certify][line_roots]") {
    const Polynomial p = Polynomial::parse("x^3*y - 2*x*y^2 + 1/7*y^4 - 5*x + 1/3", 2);
    const Rational c(2, 3);
    for (int axis : {0, 1}) {
        const Polynomial q = restrict_to_line(p, axis, c);
        for (long k = -3; k <= 3; ++k) {
            const Rational u(k, 5);
            const Rational xy[2] = {axis == 0 ? c : u, axis == 0 ? u : c};
            CHECK(q.evaluate(&u) == p.evaluate(xy));
        }
    }
    CHECK_THROWS_AS(restrict_to_line(poly1("x"), 0, c), std::invalid_argument);
}

TEST_CASE("roots closer than doubles separate are isolated on balls", "[certify][line_roots]") {
    // Two roots 2^-50 apart at 1/3: the double patch sees a cluster there.
    const std::string r1 = "1/3", r2 = "(1/3 + 1/1125899906842624)";
    const Polynomial q = poly1("(x - " + r1 + ")*(x - " + r2 + ")*(x - 3/4)*(x + 2)");
    const Box box{1, {0, 0, 0}, {1, 0, 0}};
    bool cluster = false;
    for (const RootInterval& r :
         isolate_roots(from_power(q, box), IsolateOptions{0x1p-42, 0x1p-34}))
        cluster = cluster || r.kind == RootInterval::Kind::cluster;
    CHECK(cluster);
    LadderCounts counts;
    const LineRoots r = ladder_roots(q, 0, 1, LadderOptions{}, counts);
    Rational a, b;
    REQUIRE(Rational::parse("1/3", a));
    b = a + Rational(1, 1125899906842624UL);
    check_enclosures(r, {a, b, Rational(3, 4)}, 0, 1);
    CHECK(!r.zero_at_lo);
    CHECK(!r.zero_at_hi);
    CHECK(counts.ball == 1);
    CHECK(counts.undecided == 0);
}

TEST_CASE("zeros at the ends and on a split point", "[certify][line_roots]") {
    LadderCounts counts;
    // On [1/4, 1]: a zero at the low end (reported apart) and one at t = 1/3 inside.
    const LineRoots e =
        ladder_roots(poly1("(x - 1/4)*(x - 1/2)"), 0.25, 1, LadderOptions{}, counts);
    CHECK(e.zero_at_lo);
    CHECK(!e.zero_at_hi);
    check_enclosures(e, {Rational(1, 2)}, 0.25, 1);
    // A root on the first split point (t = 1/2) and one beside the high end, 2^-60 below it.
    const LineRoots m = ladder_roots(poly1("(x - 1/2)*(x - 1 + 1/1152921504606846976)*(x - 1)"), 0,
                                     1, LadderOptions{}, counts);
    CHECK(m.zero_at_hi);
    check_enclosures(m, {Rational(1, 2), Rational(1) - Rational(1, 1152921504606846976UL)}, 0, 1);
    // A root hidden by a tiny scale: 2^-300 (x - 0.3); doubles underflow nothing here, but the
    // value is far below any double radius of a sum with a larger field.
    Rational s;
    REQUIRE(Rational::parse("3/10", s));
    const LineRoots h = ladder_roots(poly1("(x - "
                                           "3/10)*1/"
                                           "2037035976334486086268445688409378161051468393665936250"
                                           "636140449354381299763336706183397376"),
                                     0, 1, LadderOptions{}, counts);
    check_enclosures(h, {s}, 0, 1);
}

TEST_CASE("a double root is not decided, and says so", "[certify][line_roots]") {
    LadderCounts counts;
    const LineRoots r = ladder_roots(poly1("(x - 1/3)^2*(x - 2)"), 0, 1, LadderOptions{}, counts);
    CHECK(!r.decided);
    CHECK(counts.undecided == 1);
    CHECK(counts.ball == 0);
    // Roots outside the interval are none of its business.
    const LineRoots none = ladder_roots(poly1("(x + 1)*(x - 3)"), 0, 1, LadderOptions{}, counts);
    CHECK(none.decided);
    CHECK(none.roots.empty());
    CHECK_THROWS_AS(ladder_roots(poly1("x"), 1, 1, LadderOptions{}, counts), std::invalid_argument);
}
