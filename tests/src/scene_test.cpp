// Tests of src/scene: parsing and validation of scenes (FORMATS.md), exact fields, duplicates,
// and the random scenes of src/scene/random.hpp.
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using namespace algvor;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;

namespace {

const std::array<double, 4> square{-2, 2, -2, 2};

/// A valid scene whose second site (sites[1]) is `site`.
std::string with_site(const std::string& site) {
    return R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [0, 0]}, )" + site + "]}";
}

/// A valid scene with more top-level members.
std::string with_top(const std::string& members) {
    return R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [0, 0]}], )" + members +
           "}";
}

/// A scene with the given domain text.
std::string with_domain(const std::string& domain) {
    return "{\"domain\": " + domain + R"(, "sites": [{"type": "point", "p": [0, 0]}]})";
}

std::string error_of(const std::string& text) {
    try {
        parse_scene(text);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "(no error)";
}

std::string error_of_file(const std::string& path) {
    try {
        load_scene(path);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "(no error)";
}

Rational q(const char* text) {
    Rational r;
    REQUIRE(Rational::parse(text, r));
    return r;
}

Polynomial poly(const char* text) {
    return Polynomial::parse(text, 2);
}

/// The exact coefficient of x^i y^j.
Rational coeff(const Polynomial& f, int i, int j) {
    if (f.degree(0) < i || f.degree(1) < j)
        return Rational(0);
    return f.dense().at(i, j, 0);
}

Rational value_at(const Polynomial& f, const Rational& x, const Rational& y) {
    const Rational pt[2] = {x, y};
    return f.evaluate(pt);
}

struct Bad {
    std::string text;
    std::string message;
};

void check_all(const std::vector<Bad>& cases) {
    for (const auto& c : cases) {
        INFO("scene: " << c.text);
        CHECK(error_of(c.text) == c.message);
    }
}

Site only_site(const std::string& site_json) {
    const Scene s = parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [)" + site_json + "]}");
    REQUIRE(s.sites.size() == 1);
    return s.sites[0];
}

} // namespace

// ---- malformed JSON ----------------------------------------------------------------------------

TEST_CASE("scene: malformed JSON is named by line and column", "[scene][errors]") {
    CHECK(error_of("") == "line 1, column 1: empty file (no JSON value)");
    CHECK(error_of("  \n\t ") == "line 1, column 1: empty file (no JSON value)");
    CHECK(error_of(R"({"domain": [-2, 2,)") ==
          "line 1, column 19: unexpected end of file (the scene is truncated)");
    CHECK(error_of("{\"domain\": [-2, 2, -2, 2],\n \"sites\": [{\"type\": \"poi") ==
          "line 2, column 25: unexpected end of file (the scene is truncated)");
    // The fault is the '}' at line 2, column 1.
    CHECK_THAT(error_of("{\"domain\":\n}"), StartsWith("line 2, column 1: unexpected '}'"));
    // A bad literal is reported at the character that ends it.
    CHECK_THAT(error_of("{\"domain\": [1, 2, 3, 4],\n  \"sites\": tru }"),
               StartsWith("line 2, column 15: invalid literal"));
    CHECK_THAT(error_of("{\"a\": 1,}"), StartsWith("line 1, column 9: unexpected '}'"));
    CHECK_THAT(error_of("{\"b\": []} x"), StartsWith("line 1, column 11: "));
    // Columns count code points, not bytes ("\xc3\xa9" is one character in two bytes).
    CHECK_THAT(error_of("{\"\xc3\xa9\": x}"), StartsWith("line 1, column 7: invalid literal"));
    CHECK_THAT(error_of("{\"a\": \"\xff\"}"), StartsWith("line 1, column 8: invalid string"));
    // nlohmann would take a NUL for the end of the text: refused wherever it is.
    CHECK(error_of(std::string("{\"a\": \0}", 8)) ==
          "line 1, column 7: NUL byte (the file is not JSON text)");
    CHECK(error_of(with_site(R"({"type": "point", "p": [0, 0]})") + std::string("\n\0\0", 3)) ==
          "line 2, column 1: NUL byte (the file is not JSON text)");
    CHECK(error_of(R"({"domain": [1e400, 2, 0, 1], "sites": []})") ==
          "line 1, column 17: number beyond the range of doubles");
    CHECK_THAT(error_of("// comment\n{}"), StartsWith("line 1, column 1: "));
}

// ---- the top level -----------------------------------------------------------------------------

TEST_CASE("scene: top-level errors", "[scene][errors]") {
    check_all({
        {"[1, 2]", "top level: expected an object, found an array"},
        {"3", "top level: expected an object, found a number"},
        {R"({"sites": [{"type": "point", "p": [0, 0]}]})", "top level: missing member 'domain'"},
        {R"({"domain": [0, 1, 0, 1]})", "top level: missing member 'sites'"},
        {with_top(R"("epsilon": 0.1)"), "top level: unknown member 'epsilon'"},
        {with_top(R"("eps": 0.1, "eps": 0.2)"), "top level: duplicate member 'eps'"},
        {with_top(R"("sites": [])"), "top level: duplicate member 'sites'"},
        {R"({"domain": [0, 1, 0, 1], "sites": {"type": "point"}})",
         "sites: expected an array of sites, found an object"},
        {R"({"domain": [0, 1, 0, 1], "sites": 7})",
         "sites: expected an array of sites, found a number"},
        {R"({"domain": [0, 1, 0, 1], "sites": []})",
         "sites: no sites (a scene needs at least one)"},
    });
}

TEST_CASE("scene: domain, eps and max_box errors", "[scene][errors]") {
    check_all({
        {with_domain("[0, 1, 0]"), "domain: expected [xmin, xmax, ymin, ymax], four numbers"},
        {with_domain("[0, 1, 0, 1, 2]"), "domain: expected [xmin, xmax, ymin, ymax], four numbers"},
        {with_domain("{}"), "domain: expected [xmin, xmax, ymin, ymax], four numbers"},
        {with_domain("[1, 1, 0, 1]"), "domain is empty (xmin < xmax and ymin < ymax are required)"},
        {with_domain("[0, 1, 1, 0]"), "domain is empty (xmin < xmax and ymin < ymax are required)"},
        // Two different rationals with the same nearest double: empty as doubles.
        {with_domain(R"([0, 1, "1/3", 0.333333333333333314829616256247])"),
         "domain is empty (xmin < xmax and ymin < ymax are required)"},
        {with_domain("[0, [1], 0, 1]"), "domain[1]: expected a number, found an array"},
        {with_domain("[0, 1, null, 1]"), "domain[2]: expected a number, found null"},
        {with_domain(R"([0, 1, 0, "big"])"),
         R"(domain[3]: "big" is not a number (a string holds an exact rational such as "1/3" or "0.1"))"},
        {with_domain(R"([0, "1e400", 0, 1])"),
         R"(domain[1]: "1e400" is beyond the range of doubles)"},
        {with_domain(R"([0, 1, 0, "inf"])"),
         R"(domain[3]: "inf" is not a number (a string holds an exact rational such as "1/3" or "0.1"))"},
        {with_domain("[-1e308, 1e308, 0, 1]"), "domain is too large (its sides overflow)"},
        {with_top(R"("eps": 0)"), "eps is not positive"},
        {with_top(R"("eps": -0.5)"), "eps is not positive"},
        {with_top(R"("eps": "1e-400")"), "eps is not positive"}, // rounds to the double 0
        {with_top(R"("eps": true)"), "eps: expected a number, found a boolean"},
        {with_top(R"("max_box": 0)"), "max_box is not positive"},
        {with_top(R"("max_box": "-1/2")"), "max_box is not positive"},
        {with_top(R"("max_box": [0.1])"), "max_box: expected a number, found an array"},
    });
}

// ---- sites -------------------------------------------------------------------------------------

TEST_CASE("scene: site structure errors", "[scene][errors]") {
    const std::string types = "(one of point, lp, anisotropic, power, moebius, polynomial; "
                              "circle, ellipse, support, implicit)";
    check_all({
        {with_site("3"), "sites[1]: expected an object, found a number"},
        {with_site("[0, 0]"), "sites[1]: expected an object, found an array"},
        {with_site(R"({"p": [0, 0]})"), "sites[1]: missing member 'type'"},
        {with_site(R"({"type": 1, "p": [0, 0]})"),
         "sites[1].type: expected a string, found a number"},
        {with_site(R"({"type": "triangle", "p": [0, 0]})"),
         "sites[1].type: unknown type 'triangle' " + types},
        {with_site(R"({"type": "Point", "p": [0, 0]})"),
         "sites[1].type: unknown type 'Point' " + types},
        {with_site(R"({"type": "point", "p": [0, 0], "q": 1})"), "sites[1]: unknown member 'q'"},
        {with_site(R"({"type": "point", "p": [0, 0], "w": 1})"), "sites[1]: unknown member 'w'"},
        {with_site(R"({"type": "point", "P": [0, 0]})"), "sites[1]: unknown member 'P'"},
        {with_site(R"({"type": "point", "p": [0, 0], "p": [1, 1]})"),
         "sites[1]: duplicate member 'p'"},
        {with_site(R"({"type": "point"})"), "sites[1]: missing member 'p'"},
        {with_site(R"({"type": "lp", "p": [0, 0]})"), "sites[1]: missing member 'exponent'"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0]})"), "sites[1]: missing member 'M'"},
        {with_site(R"({"type": "power", "p": [0, 0]})"), "sites[1]: missing member 'w'"},
        {with_site(R"({"type": "moebius", "p": [0, 0], "w": 1})"), "sites[1]: missing member 'v'"},
        {with_site(R"({"type": "moebius", "p": [0, 0], "v": 1})"), "sites[1]: missing member 'w'"},
        {with_site(R"({"type": "polynomial"})"), "sites[1]: missing member 'f'"},
        {with_site(R"({"type": "polynomial", "f": "x", "p": [0, 0]})"),
         "sites[1]: unknown member 'p'"},
    });
}

TEST_CASE("scene: implicit sites parse into their exact g", "[scene][implicit]") {
    // FORMATS.md's example scene, whole.
    const std::string formats_example = R"({
  "domain": [-2, 2, -2, 2], "eps": 0.001, "max_box": 0.05,
  "sites": [
    {"type": "point",       "p": [0.1, 0.2]},
    {"type": "lp",          "p": [0.3, -1.0], "exponent": 4},
    {"type": "anisotropic", "p": [1.0, 1.0], "M": [[2.0, 0.3], [0.3, 0.5]], "w": 0.0},
    {"type": "power",       "p": [0.0, 0.5], "w": 0.1},
    {"type": "moebius",     "p": [-1.0, 0.5], "v": 1.5, "w": 0.2},
    {"type": "circle",      "c": [0.5, 0.5], "r": 0.1},
    {"type": "ellipse",     "c": [-0.5, 0.2], "a": 0.3, "b": 0.1, "angle": 0.5},
    {"type": "support",     "c": [1.2, -1.2], "fourier": [0.3, 0.0, 0.0, 0.05, 0.02]},
    {"type": "polynomial",  "f": "(x-1)^2 + 2*(y+0.5)^4"},
    {"type": "implicit",    "g": "(x-0.2)^2 + (y-0.1)^2 - (z+0.05)^2"}
  ]
})";
    const Scene s = parse_scene(formats_example);
    REQUIRE(s.sites.size() == 10);
    CHECK(has_implicit_sites(s));
    CHECK(s.duplicates.empty());
    for (int i : {5, 6, 7, 9}) {
        INFO(i);
        CHECK(is_implicit(s.sites[std::size_t(i)].type));
        REQUIRE(s.sites[std::size_t(i)].implicit);
        CHECK(s.sites[std::size_t(i)].implicit->g.nvars() == 3);
    }
    CHECK(!is_implicit(s.sites[8].type));
    const Polynomial& circle = s.sites[5].implicit->g;
    // r is the double nearest 0.1, exactly: g at (0.5 + r, 0.5, 0) vanishes only for it.
    const Rational r = Rational::from_double(0.1);
    const Rational on[3] = {Rational(1, 2) + r + r, Rational(1, 2), r};
    CHECK(circle.evaluate(on).sign() == 0);
    const Rational off[3] = {Rational(1, 2) + Rational(1, 5), Rational(1, 2), Rational(1, 10)};
    CHECK(circle.evaluate(off).sign() != 0);
    // The double 0.1 of a JSON number, exactly, in the circle; "0.05" in g is exact.
    CHECK(s.sites[5].implicit->r == Rational::from_double(0.1));
    CHECK(s.sites[9].implicit->g == Polynomial::parse("(x-1/5)^2+(y-1/10)^2-(z+1/20)^2", 3));
    CHECK(s.sites[5].location == std::array<double, 2>{0.5, 0.5});
    CHECK(!s.sites[9].location);
    // The rotation is exact and within 1e-15 of the angle given.
    const ImplicitSite& e = *s.sites[6].implicit;
    CHECK(e.rc * e.rc + e.rs * e.rs == Rational(1));
    CHECK(std::abs(e.rc.to_double_down() - std::cos(0.5)) < 1e-15);
    CHECK(std::abs(e.rs.to_double_down() - std::sin(0.5)) < 1e-15);
    CHECK(e.g.degree(2) == 8);
    CHECK(s.sites[7].implicit->g.degree(2) == 4);
    // An angle is taken modulo pi: 0.5 + pi gives the same ellipse, hence the same g.
    const Scene t = parse_scene(with_site(
        R"({"type": "ellipse", "c": [-0.5, 0.2], "a": 0.3, "b": 0.1, "angle": 3.641592653589793})"));
    CHECK(t.sites[1].implicit->g == e.g);
    // Identical implicit sites are duplicates; a circle and an implicit site with its cone are
    // not (they take different roots).
    const Scene d = parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "circle", "c": ["1/5", "1/10"], "r": "1/20"},
        {"type": "implicit", "g": "(x-0.2)^2 + (y-0.1)^2 - (z+0.05)^2"},
        {"type": "circle", "c": ["1/5", "1/10"], "r": 0.05},
        {"type": "circle", "c": ["1/5", "1/10"], "r": "0.05"}]})");
    CHECK(d.duplicates == std::vector<std::pair<int, int>>{{3, 0}});
}

TEST_CASE("scene: bad implicit sites are refused with their place", "[scene][implicit][errors]") {
    check_all({
        {with_site(R"({"type": "circle", "c": [0, 0], "r": -0.1})"), "sites[1].r is negative"},
        {with_site(R"({"type": "circle", "c": [0, 0]})"), "sites[1]: missing member 'r'"},
        {with_site(R"({"type": "circle", "p": [0, 0], "r": 1})"), "sites[1]: unknown member 'p'"},
        {with_site(R"({"type": "circle", "c": [0], "r": 1})"),
         "sites[1].c: expected [x, y], two numbers"},
        {with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": 0.3})"),
         "sites[1].b exceeds a (a >= b > 0 is required)"},
        {with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": 0})"),
         "sites[1].b is not positive"},
        {with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": -0.05})"),
         "sites[1].b is not positive"},
        {with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1})"),
         "sites[1]: missing member 'b'"},
        {with_site(R"({"type": "ellipse", "c": [0, 0], "a": 0.1, "b": 0.05, "angle": "x"})"),
         std::string("sites[1].angle: \"x\"") +
             R"( is not a number (a string holds an exact rational such as "1/3" or "0.1"))"},
        // h = 1 + 0.4 cos 2t: h + h'' = 1 - 1.2 cos 2t < 0 at t = 0.
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, 0.4, 0]})"),
         "sites[1].fourier does not define a convex curve (h + h'' is not positive for every t)"},
        // h + h'' = 1 - 3 (1/3) cos 2t = 1 - cos 2t: zero at t = 0 and pi, positive elsewhere
        // (a sampled test could miss it; the exact one must not).
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, "1/3", 0]})"),
         "sites[1].fourier does not define a convex curve (h + h'' is not positive for every t)"},
        // 1 - 8 (1/8) sin 3t... = 1 - sin 3t: touches 0 at t = pi/6 only.
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, 0, 0, 0, "1/8"]})"),
         "sites[1].fourier does not define a convex curve (h + h'' is not positive for every t)"},
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": [-0.1]})"),
         "sites[1].fourier does not define a convex curve (h + h'' is not positive for every t)"},
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0]})"),
         "sites[1].fourier: expected an array of 1, 3, 5, ... or 17 numbers (f0, then a cosine "
         "and a sine coefficient for each harmonic)"},
        {with_site(R"({"type": "support", "c": [0, 0], "fourier": []})"),
         "sites[1].fourier: expected an array of 1, 3, 5, ... or 17 numbers (f0, then a cosine "
         "and a sine coefficient for each harmonic)"},
        {with_site(R"({"type": "implicit", "g": "x^2 + y^2 - (z+"})"),
         "sites[1].g: unexpected end of polynomial at column 16"},
        {with_site(R"({"type": "implicit", "g": "x^2 + w"})"),
         "sites[1].g: unexpected 'w' at column 7"},
        {with_site(R"({"type": "implicit", "g": 3})"),
         "sites[1].g: expected a string holding a polynomial in x, y, z, found a number"},
        {with_site(R"({"type": "implicit", "g": "x^2 + y^2 - 1"})"),
         "sites[1].g does not contain z (the distance is a root in z)"},
        {with_site(R"({"type": "implicit", "g": "x*z^2 - 1"})"),
         "sites[1].g has a coefficient of z^2 that depends on x, y (a nonzero constant is "
         "needed for a root bound)"},
        {with_site(R"({"type": "polynomial", "f": "x + z"})"),
         "sites[1].f: variable z is not allowed here at column 5"},
    });
    // Convex support functions pass: h = 1 + 0.3 cos 2t (h + h'' = 1 - 0.9 cos 2t > 0) and
    // one touching the bound from above (1 - (1/3 - 1/300) 3 cos 2t > 0).
    CHECK_NOTHROW(parse_scene(
        with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, 0.3, 0]})")));
    CHECK_NOTHROW(parse_scene(
        with_site(R"({"type": "support", "c": [0, 0], "fourier": [1, 0, 0, "99/300", 0]})")));
    // The parser fix reaches scenes: a sign after an operator.
    CHECK_NOTHROW(parse_scene(with_site(R"({"type": "implicit", "g": "x^2 + y^2*-1 + -z"})")));
}

TEST_CASE("scene: site value errors", "[scene][errors]") {
    const std::string rational_hint =
        R"( is not a number (a string holds an exact rational such as "1/3" or "0.1"))";
    check_all({
        // p
        {with_site(R"({"type": "point", "p": [1]})"), "sites[1].p: expected [x, y], two numbers"},
        {with_site(R"({"type": "point", "p": [1, 2, 3]})"),
         "sites[1].p: expected [x, y], two numbers"},
        {with_site(R"({"type": "point", "p": 5})"), "sites[1].p: expected [x, y], two numbers"},
        {with_site(R"({"type": "point", "p": {"x": 1, "y": 2}})"),
         "sites[1].p: expected [x, y], two numbers"},
        {with_site(R"({"type": "point", "p": [1, true]})"),
         "sites[1].p[1]: expected a number, found a boolean"},
        {with_site(R"({"type": "point", "p": [null, 1]})"),
         "sites[1].p[0]: expected a number, found null"},
        {with_site(R"({"type": "point", "p": [[1], 1]})"),
         "sites[1].p[0]: expected a number, found an array"},
        {with_site(R"({"type": "point", "p": ["x", 1]})"), "sites[1].p[0]: \"x\"" + rational_hint},
        {with_site(R"({"type": "point", "p": ["1/0", 1]})"),
         "sites[1].p[0]: \"1/0\"" + rational_hint},
        {with_site(R"({"type": "point", "p": [" 1", 1]})"),
         "sites[1].p[0]: \" 1\"" + rational_hint},
        {with_site(R"({"type": "point", "p": ["nan", 1]})"),
         "sites[1].p[0]: \"nan\"" + rational_hint},
        {with_site(R"({"type": "point", "p": [0, "-2e308"]})"),
         R"(sites[1].p[1]: "-2e308" is beyond the range of doubles)"},
        // lp exponent
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 3})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 0})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": -2})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 2.5})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": "9/2"})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 4.000000000000001})"),
         "sites[1].exponent is not an even integer >= 2"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 50})"),
         "sites[1].exponent exceeds 48, the largest degree"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": 1e300})"),
         "sites[1].exponent exceeds 48, the largest degree"},
        {with_site(R"({"type": "lp", "p": [0, 0], "exponent": "four"})"),
         "sites[1].exponent: \"four\"" + rational_hint},
        // anisotropic M and w
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[2, 0.3], [0.2, 1]]})"),
         "sites[1].M is not symmetric (M[0][1] != M[1][0])"},
        // "1/3" is not the double 0.333...: not symmetric, exactly.
        {with_site(
             R"({"type": "anisotropic", "p": [0, 0], "M": [[2, "1/3"], [0.3333333333333333, 1]]})"),
         "sites[1].M is not symmetric (M[0][1] != M[1][0])"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, 2], [2, 1]]})"),
         "sites[1].M is not positive definite"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[-1, 0], [0, -1]]})"),
         "sites[1].M is not positive definite"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, 1], [1, 1]]})"),
         "sites[1].M is not positive definite"}, // semidefinite: det = 0
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[0, 0], [0, 1]]})"),
         "sites[1].M is not positive definite"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, 0]]})"),
         "sites[1].M: expected [[a, b], [b, c]], a 2x2 array of numbers"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, 0], [0]]})"),
         "sites[1].M: expected [[a, b], [b, c]], a 2x2 array of numbers"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [1, 0, 0, 1]})"),
         "sites[1].M: expected [[a, b], [b, c]], a 2x2 array of numbers"},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, "q"], [0, 1]]})"),
         "sites[1].M[0][1]: \"q\"" + rational_hint},
        {with_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[1, 0], [0, 1]], "w": "w"})"),
         "sites[1].w: \"w\"" + rational_hint},
        // power, moebius
        {with_site(R"({"type": "power", "p": [0, 0], "w": {}})"),
         "sites[1].w: expected a number, found an object"},
        {with_site(R"({"type": "moebius", "p": [0, 0], "v": 0, "w": 1})"),
         "sites[1].v is not positive"},
        {with_site(R"({"type": "moebius", "p": [0, 0], "v": -1.5, "w": 1})"),
         "sites[1].v is not positive"},
        {with_site(R"({"type": "moebius", "p": [0, 0], "v": "-1/3", "w": 1})"),
         "sites[1].v is not positive"},
        // polynomial
        {with_site(R"({"type": "polynomial", "f": 3})"),
         "sites[1].f: expected a string holding a polynomial in x, y, found a number"},
    });
}

TEST_CASE("scene: polynomial text errors name the site and the column", "[scene][errors]") {
    for (const char* f :
         {"x^2 + q", "", "2x", "x + z", "(x + 1", "x^-2", "x^1000", "x^2.5", "1/0"}) {
        std::string expected;
        try {
            (void)Polynomial::parse(f, 2);
            FAIL("Polynomial::parse accepted " << f);
        } catch (const PolynomialError& e) {
            expected = std::string("sites[1].f: ") + e.what();
        }
        INFO(f);
        CHECK(error_of(with_site(std::string(R"({"type": "polynomial", "f": ")") + f + "\"}")) ==
              expected);
    }
    CHECK(error_of(with_site(R"({"type": "polynomial", "f": "x^2 + q"})")) ==
          "sites[1].f: unexpected 'q' at column 7");
}

TEST_CASE("scene: absurd nesting is refused without deep recursion", "[scene][errors]") {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    CHECK_THAT(error_of(with_site(R"({"type": "point", "p": )" + deep + "}")),
               StartsWith("sites[1].p[0][0]") && EndsWith(": nested deeper than 16 levels"));
    std::string place = "top level";
    for (int k = 0; k < 16; ++k)
        place += "[0]";
    CHECK(error_of(deep) == place + ": nested deeper than 16 levels");
}

// ---- good scenes: exact fields -----------------------------------------------------------------

TEST_CASE("scene: fields of the explicit site types are exact", "[scene][fields]") {
    SECTION("point") {
        const Site s = only_site(R"({"type": "point", "p": [0.5, -0.25]})");
        CHECK(s.type == SiteType::point);
        CHECK(s.field == poly("(x-0.5)^2 + (y+0.25)^2"));
        CHECK(coeff(s.field, 2, 0) == Rational(1));
        CHECK(coeff(s.field, 1, 0) == Rational(-1));
        CHECK(coeff(s.field, 0, 1) == q("1/2"));
        CHECK(coeff(s.field, 0, 0) == q("5/16"));
        CHECK(coeff(s.field, 1, 1) == Rational(0));
        CHECK(value_at(s.field, Rational(1), Rational(1)) == q("1/4") + q("25/16"));
        REQUIRE(s.location.has_value());
        CHECK((*s.location)[0] == 0.5);
        CHECK((*s.location)[1] == -0.25);
    }
    SECTION("lp") {
        const Site s = only_site(R"({"type": "lp", "p": [1, -0.5], "exponent": 4.0})");
        CHECK(s.type == SiteType::lp);
        CHECK(s.field == poly("(x-1)^4 + (y+0.5)^4"));
        CHECK(coeff(s.field, 3, 0) == Rational(-4));
        CHECK(coeff(s.field, 0, 3) == Rational(2));
        CHECK(coeff(s.field, 0, 0) == q("17/16"));
        CHECK(value_at(s.field, Rational(3), Rational(0)) == Rational(16) + q("1/16"));
        CHECK(only_site(R"({"type": "lp", "p": [0, 0], "exponent": "6"})").field ==
              poly("x^6 + y^6"));
        CHECK(only_site(R"({"type": "lp", "p": [0, 0], "exponent": 2})").field ==
              poly("x^2 + y^2"));
        CHECK(only_site(R"({"type": "lp", "p": [0, 0], "exponent": 48})").field.degree(0) == 48);
    }
    SECTION("anisotropic") {
        const Site s = only_site(
            R"({"type": "anisotropic", "p": [0, 1], "M": [[2, 0.5], [0.5, 1]], "w": 0.25})");
        CHECK(s.type == SiteType::anisotropic);
        CHECK(s.field == poly("2*x^2 + 2*0.5*x*(y-1) + (y-1)^2 - 0.25"));
        CHECK(coeff(s.field, 1, 1) == Rational(1));
        CHECK(coeff(s.field, 1, 0) == Rational(-1));
        // (1, 1) . M . (1, 1) - 1/4 at q = (1, 2)
        CHECK(value_at(s.field, Rational(1), Rational(2)) == q("15/4"));
        // w is optional (0).
        CHECK(only_site(R"({"type": "anisotropic", "p": [0, 0], "M": [[3, "1/3"], ["1/3", 1]]})")
                  .field == poly("3*x^2 + 2/3*x*y + y^2"));
    }
    SECTION("power") {
        const Site s = only_site(R"({"type": "power", "p": [1, 2], "w": 0.5})");
        CHECK(s.field == poly("(x-1)^2 + (y-2)^2 - 1/4"));
        CHECK(coeff(s.field, 0, 0) == q("19/4"));
        // The field depends on w^2 only.
        CHECK(only_site(R"({"type": "power", "p": [1, 2], "w": -0.5})").field == s.field);
    }
    SECTION("moebius") {
        const Site s = only_site(R"({"type": "moebius", "p": [-1, 0.5], "v": 1.5, "w": 0.2})");
        const Rational w = Rational::from_double(0.2); // the JSON number's double, exactly
        CHECK(s.field == poly("3/2*((x+1)^2 + (y-1/2)^2)") - Polynomial(2, w));
        CHECK(value_at(s.field, Rational(-1), q("1/2")) == Rational(0) - w);
        CHECK(value_at(s.field, Rational(0), q("1/2")) == q("3/2") - w);
    }
    SECTION("polynomial") {
        const Site s = only_site(R"({"type": "polynomial", "f": "(x-1)^2 + 2*(y+0.5)^4"})");
        CHECK(s.type == SiteType::polynomial);
        CHECK_FALSE(s.location.has_value());
        CHECK(s.field == poly("(x-1)^2 + 2*(y+1/2)^4"));
        CHECK(coeff(s.field, 0, 0) == q("9/8"));
        // Any polynomial, even one without a lower bound or a constant.
        CHECK(only_site(R"({"type": "polynomial", "f": "x*y - 3"})").field == poly("x*y - 3"));
        CHECK(only_site(R"({"type": "polynomial", "f": "0"})").field.is_zero());
    }
}

TEST_CASE("scene: built fields equal FORMATS.md's formulas", "[scene][fields]") {
    // The built-in types are expanded coefficient by coefficient; check against the formulas
    // written with polynomial arithmetic, for awkward binary and rational coordinates.
    const Polynomial X = Polynomial::variable(2, 0), Y = Polynomial::variable(2, 1);
    const char* xs[] = {"0.1", "-1.25e-3", "\"-7/3\"", "1e-300", "\"0.1\""};
    const char* ys[] = {"-0.3", "\"22/7\"", "0", "3.5", "-1e200"};
    auto num = [](const char* t) {
        std::string s = t;
        if (s.front() == '"') {
            Rational r;
            REQUIRE(Rational::parse(s.substr(1, s.size() - 2), r));
            return r;
        }
        return Rational::from_double(std::stod(s));
    };
    for (const char* xt : xs)
        for (const char* yt : ys) {
            const std::string p = std::string("[") + xt + ", " + yt + "]";
            INFO("p = " << p);
            const Polynomial dx = X - Polynomial(2, num(xt)), dy = Y - Polynomial(2, num(yt));
            CHECK(only_site(R"({"type": "point", "p": )" + p + "}").field == dx * dx + dy * dy);
            const Rational w = q("7/5");
            CHECK(only_site(R"({"type": "power", "w": "7/5", "p": )" + p + "}").field ==
                  dx * dx + dy * dy - Polynomial(2, w * w));
            CHECK(
                only_site(R"({"type": "moebius", "v": "2/3", "w": "7/5", "p": )" + p + "}").field ==
                Polynomial(2, q("2/3")) * (dx * dx + dy * dy) - Polynomial(2, w));
            const Polynomial a(2, Rational::from_double(0.75)), b(2, q("-1/9")),
                c(2, Rational::from_double(2.5));
            CHECK(
                only_site(
                    R"({"type": "anisotropic", "M": [[0.75, "-1/9"], ["-1/9", 2.5]], "w": "7/5", "p": )" +
                    p + "}")
                    .field ==
                a * dx * dx + b * dx * dy + b * dy * dx + c * dy * dy - Polynomial(2, w));
            CHECK(only_site(R"({"type": "lp", "exponent": 8, "p": )" + p + "}").field ==
                  dx.pow(8) + dy.pow(8));
            // Every number a double (dyadic): the integer route of the writer, for each type,
            // its result in FLINT's canonical form (equality and hashing assume it).
            for (const char* site :
                 {R"({"type": "point", "p": )", R"({"type": "power", "w": 0.3, "p": )",
                  R"({"type": "moebius", "v": 0.7, "w": 0.3, "p": )"}) {
                const Polynomial f = only_site(site + p + "}").field;
                CHECK(fmpq_mpoly_is_canonical(f.get(), f.ctx()));
            }
            const Rational wd = Rational::from_double(0.3), vd = Rational::from_double(0.7);
            const Polynomial bd(2, Rational::from_double(-0.1));
            CHECK(only_site(R"({"type": "power", "w": 0.3, "p": )" + p + "}").field ==
                  dx * dx + dy * dy - Polynomial(2, wd * wd));
            CHECK(only_site(R"({"type": "moebius", "v": 0.7, "w": 0.3, "p": )" + p + "}").field ==
                  Polynomial(2, vd) * (dx * dx + dy * dy) - Polynomial(2, wd));
            CHECK(
                only_site(
                    R"({"type": "anisotropic", "M": [[0.75, -0.1], [-0.1, 2.5]], "w": 0.3, "p": )" +
                    p + "}")
                    .field ==
                a * dx * dx + bd * dx * dy + bd * dy * dx + c * dy * dy - Polynomial(2, wd));
        }
}

TEST_CASE("scene: numbers are doubles taken exactly, or exact rational strings",
          "[scene][numbers]") {
    const Site third = only_site(R"({"type": "point", "p": ["1/3", "0.1"]})");
    CHECK(third.field == poly("(x - 1/3)^2 + (y - 1/10)^2"));
    CHECK(coeff(third.field, 1, 0) == q("-2/3"));
    CHECK_FALSE(coeff(third.field, 1, 0) == Rational(-2) * Rational::from_double(1.0 / 3));
    // The location is the nearest double.
    CHECK((*third.location)[0] == 1.0 / 3);
    CHECK((*third.location)[1] == 0.1);

    // A JSON number is its double: 0.1 is 3602879701896397 / 2^55.
    const Site binary = only_site(R"({"type": "point", "p": [0.1, 3]})");
    CHECK(coeff(binary.field, 1, 0) == Rational(-2) * q("3602879701896397/36028797018963968"));
    CHECK(coeff(binary.field, 0, 1) == Rational(-6));
    // Large integers become the nearest double, as for any JSON number.
    const Site big = only_site(R"({"type": "point", "p": [9007199254740993, -9007199254740993]})");
    CHECK((*big.location)[0] == 9007199254740992.0);
    CHECK(coeff(big.field, 1, 0) == Rational(-2) * Rational::from_double(9007199254740992.0));
    CHECK(coeff(big.field, 0, 1) == Rational(2) * Rational::from_double(9007199254740992.0));
    // Decimal strings with exponents, signs and fractions, exactly.
    CHECK(only_site(R"({"type": "point", "p": ["-2.5e-3", "+7/4"]})").field ==
          poly("(x + 1/400)^2 + (y - 7/4)^2"));
    // Rational strings in the domain and eps are rounded to the nearest double.
    const Scene s = parse_scene(
        R"({"domain": ["-1/3", "1/3", 0, "0.1"], "eps": "1/3000", "max_box": "0.01", "sites": [{"type": "point", "p": [0, 0]}]})");
    CHECK(s.domain == std::array<double, 4>{-1.0 / 3, 1.0 / 3, 0, 0.1});
    CHECK(s.eps == 1.0 / 3000);
    CHECK(s.max_box == 0.01);
}

TEST_CASE("scene: eps and max_box default to L/4000 and L/80", "[scene][defaults]") {
    const Scene a =
        parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [0, 0]}]})");
    CHECK(a.domain == square);
    CHECK(a.eps == 0.001); // the paper's values on [-2, 2]^2
    CHECK(a.max_box == 0.05);
    const Scene b =
        parse_scene(R"({"domain": [0, 1, -5, 5], "sites": [{"type": "point", "p": [0, 0]}]})");
    CHECK(b.eps == 10.0 / 4000);
    CHECK(b.max_box == 10.0 / 80);
    const Scene c = parse_scene(
        R"({"eps": 0.002, "max_box": 0.1, "domain": [0, 1, 0, 1], "sites": [{"type": "point", "p": [0, 0]}]})");
    CHECK(c.eps == 0.002);
    CHECK(c.max_box == 0.1);
    // Member order does not matter; sites before the domain.
    const Scene d = parse_scene(
        R"({"sites": [{"p": [0, 0], "type": "point"}], "max_box": 0.5, "domain": [0, 8, 0, 1]})");
    CHECK(d.eps == 8.0 / 4000);
    CHECK(d.max_box == 0.5);
    CHECK(d.duplicates.empty());
}

TEST_CASE("scene: identical fields are duplicates owned by the lower index",
          "[scene][duplicates]") {
    const Scene s = parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "point", "p": [0, 0]},
        {"type": "point", "p": [1, 0]},
        {"type": "point", "p": [0, 0]},
        {"type": "anisotropic", "p": [0, 0], "M": [[1, 0], [0, 1]]},
        {"type": "power", "p": [1, 0], "w": 0},
        {"type": "polynomial", "f": "x^2 + y^2"},
        {"type": "power", "p": [0.5, 0.5], "w": 0.5},
        {"type": "power", "p": ["1/2", "0.5"], "w": -0.5},
        {"type": "point", "p": [0.1, 0]},
        {"type": "point", "p": ["0.1", 0]},
        {"type": "lp", "p": [0, 0], "exponent": 2},
        {"type": "moebius", "p": [0, 0], "v": 1, "w": 0}
    ]})");
    REQUIRE(s.sites.size() == 12);
    const std::vector<std::pair<int, int>> expected = {{2, 0}, {3, 0},  {4, 1}, {5, 0},
                                                       {7, 6}, {10, 0}, {11, 0}};
    CHECK(s.duplicates == expected); // 0.1 (a double) and "0.1" (exact) differ: 8, 9 distinct
    const Scene none = parse_scene(random_scene_json("mixed", 1000, 5, square));
    CHECK(none.duplicates.empty());
}

TEST_CASE("scene: duplicates among many sites", "[scene][duplicates]") {
    // 20000 random points, then each of 300 of them again: every copy is found.
    std::string text = random_scene_json("point", 20000, 11, square);
    const nlohmann::json j = nlohmann::json::parse(text);
    text.resize(text.rfind(']')); // reopen the sites array
    for (int k = 0; k < 300; ++k) {
        const auto& site = j["sites"][std::size_t(k * 61)];
        char buf[128];
        std::snprintf(buf, sizeof buf, ",\n{\"type\": \"point\", \"p\": [%.17g, %.17g]}",
                      site["p"][0].get<double>(), site["p"][1].get<double>());
        text += buf;
    }
    text += "]}";
    const Scene s = parse_scene(text);
    REQUIRE(s.duplicates.size() == 300);
    for (int k = 0; k < 300; ++k)
        CHECK(s.duplicates[std::size_t(k)] == std::make_pair(20000 + k, k * 61));
}

// ---- files
// ---------------------------------------------------------------------------------------

TEST_CASE("scene: load_scene prefixes the file name", "[scene][files]") {
    const std::string dir = ".";
    const std::string good = dir + "/scene_test_good.json", bad = dir + "/scene_test_bad.json";
    {
        std::ofstream(good, std::ios::binary)
            << R"({"domain": [0, 1, 0, 1], "sites": [{"type": "point", "p": [0.5, 0.5]}]})";
        std::ofstream(bad, std::ios::binary)
            << "{\"domain\": [0, 1, 0, 1],\r\n \"sites\": [{\"type\": \"point\", \"p\": [0.5]}]}";
    }
    CHECK(load_scene(good).sites.size() == 1);
    CHECK(error_of_file(bad) == bad + ": sites[0].p: expected [x, y], two numbers");
    CHECK(error_of_file(dir + "/no such file.json") ==
          dir + "/no such file.json: cannot read file");
    CHECK(error_of_file(dir) == dir + ": cannot read file"); // a directory
    std::remove(good.c_str());
    std::remove(bad.c_str());
}

TEST_CASE("scene: files are read as bytes", "[scene][files]") {
    const std::string path = "./scene_test_bytes.json";
    {
        std::ofstream out(path, std::ios::binary);
        out << std::string("{\"domain\": [0, 1, 0, 1],\n \"sites\": [\0]}", 37);
    }
    CHECK(error_of_file(path) ==
          path + ": line 2, column 12: NUL byte (the file is not JSON text)");
    {
        std::ofstream out(path, std::ios::binary);
        out << "{\"domain\": [0, 1, 0, 1],\n \"sites\": [{\"type\": \"point\", \"p\": [0.5, 0.5]}";
    }
    CHECK(error_of_file(path) ==
          path + ": line 2, column 46: unexpected end of file (the scene is truncated)");
    { std::ofstream out(path, std::ios::binary); }
    CHECK(error_of_file(path) == path + ": line 1, column 1: empty file (no JSON value)");
    std::remove(path.c_str());
}

// ---- speed
// ---------------------------------------------------------------------------------------

TEST_CASE("scene: 10^5 point sites parse quickly", "[scene][speed]") {
    // Processor time, not wall time: the bound is about this code, not about a busy machine.
    const std::string text = random_scene_json("point", 100000, 3, square);
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    const Scene s = parse_scene(text);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    REQUIRE(s.sites.size() == 100000);
    WARN("parse_scene, 10^5 point sites (" << text.size() << " bytes): " << cpu
                                           << " s processor time, " << wall << " s wall");
#ifdef NDEBUG
    CHECK(cpu < 1.0);
#endif
}

// ---- random scenes
// -------------------------------------------------------------------------------

namespace {

double side(const std::array<double, 4>& d) {
    return std::max(d[1] - d[0], d[3] - d[2]);
}

double num(const nlohmann::json& v) {
    return v.get<double>();
}

} // namespace

TEST_CASE("random: deterministic, valid, and of the requested type", "[random]") {
    const std::array<double, 4> dom{-1, 3, 0, 2};
    for (const auto& type : random_scene_types()) {
        INFO(type);
        const std::string a = random_scene_json(type, 200, 42, dom);
        CHECK(a == random_scene_json(type, 200, 42, dom));
        CHECK(a != random_scene_json(type, 200, 43, dom));
        const Scene s = parse_scene(a);
        REQUIRE(s.sites.size() == 200);
        CHECK(s.domain == dom);
        CHECK(s.eps == side(dom) / 4000); // no eps / max_box in the text
        CHECK(s.max_box == side(dom) / 80);
        CHECK(s.duplicates.empty());
        const nlohmann::json j = nlohmann::json::parse(a);
        CHECK(j.size() == 2);
        for (std::size_t i = 0; i < 200; ++i) {
            const auto& site = j["sites"][i];
            const std::string t = site["type"];
            if (type == "mixed") {
                const char* cycle[] = {"anisotropic", "point", "lp", "lp"};
                CHECK(t == cycle[i % 4]);
                if (i % 4 == 2)
                    CHECK(site["exponent"] == 4);
                if (i % 4 == 3)
                    CHECK(site["exponent"] == 6);
            } else if (type == "lp4" || type == "lp8") {
                CHECK(t == "lp");
                CHECK(site["exponent"] == (type == "lp4" ? 4 : 8));
            } else {
                CHECK(t == type);
            }
        }
    }
    // A pinned text: any platform or library change to the drawing shows here.
    CHECK(random_scene_json("point", 2, 1, square) ==
          "{\"domain\": [-2, 2, -2, 2],\n \"sites\": [\n"
          "  {\"type\": \"point\", \"p\": [-1.4644934239498695, -1.4543718545352111]},\n"
          "  {\"type\": \"point\", \"p\": [-0.19514038462184757, -1.9159030863330919]}\n ]}\n");
    CHECK(random_scene_json("circle", 2, 1, square) ==
          "{\"domain\": [-2, 2, -2, 2],\n \"sites\": [\n"
          "  {\"type\": \"circle\", \"c\": [-1.4644934239498695, -1.4543718545352111], "
          "\"r\": 0.036097192307563052},\n"
          "  {\"type\": \"circle\", \"c\": [-1.9159030863330919, -0.59640754486832215], "
          "\"r\": 0.072908643832894152}\n ]}\n");
    CHECK(random_scene_json("mixed", 2, 7, square) ==
          "{\"domain\": [-2, 2, -2, 2],\n \"sites\": [\n"
          "  {\"type\": \"anisotropic\", \"p\": [1.0175412166114319, 1.7972048115705768], "
          "\"M\": [[2.6269462133716828, 0.87249860703701398], "
          "[0.87249860703701398, 0.70714314719814797]]},\n"
          "  {\"type\": \"point\", \"p\": [-1.7796273659842279, 1.3300919221257832]}\n ]}\n");
    CHECK(random_scene_json("moebius", 1, 7, {0, 1, 0, 3}) ==
          "{\"domain\": [0, 1, 0, 3],\n \"sites\": [\n"
          "  {\"type\": \"moebius\", \"p\": [0.75438530415285798, 2.8479036086779326], "
          "\"v\": 0.58838344583894508, \"w\": 0.70544371808245732}\n ]}\n");
}

TEST_CASE("random: the documented distributions", "[random]") {
    const std::array<double, 4> dom{-2, 6, 1, 3};
    const double L = side(dom);
    const long n = 4000;
    SECTION("points uniform in the domain") {
        const auto j = nlohmann::json::parse(random_scene_json("point", n, 9, dom));
        double sx = 0, sy = 0;
        for (const auto& site : j["sites"]) {
            const double x = num(site["p"][0]), y = num(site["p"][1]);
            CHECK((x >= dom[0] && x <= dom[1] && y >= dom[2] && y <= dom[3]));
            sx += x;
            sy += y;
        }
        // Means within 5 standard errors (fixed seed: not flaky, but a wrong mapping fails).
        CHECK(std::abs(sx / n - 2) < 5 * 8 / std::sqrt(12.0 * n));
        CHECK(std::abs(sy / n - 2) < 5 * 2 / std::sqrt(12.0 * n));
    }
    SECTION("anisotropic: M symmetric, eigenvalues in [0.25, 4], log-uniform") {
        const std::string text = random_scene_json("anisotropic", n, 9, dom);
        const auto j = nlohmann::json::parse(text);
        double mean_log = 0;
        int positive_offdiag = 0;
        for (const auto& site : j["sites"]) {
            const auto& m = site["M"];
            CHECK(m[0][1].dump() == m[1][0].dump());
            const double a = num(m[0][0]), b = num(m[0][1]), c = num(m[1][1]);
            const double mid = (a + c) / 2, rad = std::sqrt((a - c) * (a - c) / 4 + b * b);
            const double l1 = mid + rad, l2 = mid - rad;
            CHECK(l2 >= 0.25 * (1 - 1e-12));
            CHECK(l1 <= 4 * (1 + 1e-12));
            mean_log += (std::log2(l1) + std::log2(l2)) / 2;
            positive_offdiag += b > 0;
        }
        CHECK(std::abs(mean_log / n) < 0.1); // log2 l uniform in [-2, 2]: mean 0
        // theta uniform in [0, pi): the off-diagonal entry's sign is + or - equally often.
        CHECK(std::abs(positive_offdiag - n / 2) < 5 * std::sqrt(n / 4.0));
        CHECK(parse_scene(text).sites.size() == std::size_t(n)); // every M is SPD exactly
    }
    SECTION("circle: r uniform in [0, L/50]") {
        const auto j = nlohmann::json::parse(random_scene_json("circle", n, 9, dom));
        double sr = 0;
        for (const auto& site : j["sites"]) {
            const double r = num(site["r"]);
            CHECK((r >= 0 && r <= 0.02 * L));
            sr += r;
        }
        CHECK(std::abs(sr / n - 0.01 * L) < 0.001 * L);
    }
    SECTION("ellipse: a uniform in [L/200, 3L/100], b/a uniform in [0.2, 1], angle in [0, pi)") {
        const long m = 200; // each ellipse costs a resultant when parsed
        const std::string text = random_scene_json("ellipse", m, 9, dom);
        const auto j = nlohmann::json::parse(text);
        double sratio = 0, sangle = 0;
        for (const auto& site : j["sites"]) {
            const double a = num(site["a"]), b = num(site["b"]), t = num(site["angle"]);
            CHECK((a >= 0.005 * L && a <= 0.03 * L));
            CHECK((b > 0 && b <= a && b >= 0.2 * a * (1 - 1e-15)));
            CHECK((t >= 0 && t < M_PI));
            sratio += b / a;
            sangle += t;
        }
        CHECK(std::abs(sratio / m - 0.6) < 0.05);
        CHECK(std::abs(sangle / m - M_PI / 2) < 0.25);
        CHECK(parse_scene(text).sites.size() == std::size_t(m)); // valid: b <= a exactly
    }
    SECTION("power: w uniform in [0, L/10]") {
        const auto j = nlohmann::json::parse(random_scene_json("power", n, 9, dom));
        double sw = 0;
        for (const auto& site : j["sites"]) {
            const double w = num(site["w"]);
            CHECK((w >= 0 && w <= 0.1 * L));
            sw += w;
        }
        CHECK(std::abs(sw / n - 0.05 * L) < 0.005 * L);
    }
    SECTION("moebius: v log-uniform in [0.5, 2], w uniform in [-L^2/10, L^2/10]") {
        const auto j = nlohmann::json::parse(random_scene_json("moebius", n, 9, dom));
        double slog = 0, sw = 0;
        for (const auto& site : j["sites"]) {
            const double v = num(site["v"]), w = num(site["w"]);
            CHECK((v >= 0.5 && v <= 2));
            CHECK((w >= -0.1 * L * L && w <= 0.1 * L * L));
            slog += std::log2(v);
            sw += w;
        }
        CHECK(std::abs(slog / n) < 0.05);
        CHECK(std::abs(sw / n) < 0.01 * L * L);
    }
}

TEST_CASE("random: refused requests", "[random]") {
    CHECK_THROWS_AS(random_scene_json("lp6", 10, 1, square), std::invalid_argument);
    CHECK_THROWS_AS(random_scene_json("point", 0, 1, square), std::invalid_argument);
    CHECK_THROWS_AS(random_scene_json("point", 10, 1, {1, 0, 0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(random_scene_json("point", 10, 1, {0, INFINITY, 0, 1}), std::invalid_argument);
}
