// Random scenes; the distributions are described in src/scene/RANDOM.md. See random.hpp.
#include "src/scene/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace algvor {

namespace {

// ---- deterministic numbers -----------------------------------------------------------------
// Only IEEE-exact operations (+ - * /, floor, ldexp) on fixed orders of evaluation: the same
// bits on every conforming platform. (GCC contracts a*b+c into an FMA in C++ where the
// target has one, even under -std=c++20: the project is compiled with -ffp-contract=off, the
// top-level CMakeLists.txt.)

/// Uniform in [0, 1): the top 53 bits of one draw.
double uniform01(std::mt19937_64& rng) {
    return double(rng() >> 11) * 0x1p-53;
}

double uniform(std::mt19937_64& rng, double a, double b) {
    return a + (b - a) * uniform01(rng);
}

/// 2^t, by 2^floor(t) times the Taylor series of exp((t - floor t) ln 2) (argument in
/// [0, ln 2), 22 terms: truncation below 2^-60, so within a unit or two in the last place).
double pow2(double t) {
    const double k = std::floor(t);
    const double a = (t - k) * 0.69314718055994530942;
    double s = 1;
    for (int j = 22; j >= 1; --j)
        s = 1 + s * a / j;
    return std::ldexp(s, int(k));
}

/// Log-uniform in [lo, hi], lo = 2^a, hi = 2^b.
double log_uniform_pow2(std::mt19937_64& rng, double a, double b) {
    return pow2(a + (b - a) * uniform01(rng));
}

/// cos and sin of theta in [0, pi): Taylor series of phi = theta - pi/2 in [-pi/2, pi/2)
/// (to phi^28: error below 1e-20), cos theta = -sin phi, sin theta = cos phi.
void cos_sin(double theta, double& c, double& s) {
    const double phi = theta - 1.57079632679489661923;
    const double p2 = phi * phi;
    double sn = 1, cs = 1; // sin phi / phi and cos phi, by Horner in phi^2
    for (int j = 27; j >= 3; j -= 2)
        sn = 1 - sn * p2 / (double(j) * double(j - 1));
    for (int j = 28; j >= 2; j -= 2)
        cs = 1 - cs * p2 / (double(j) * double(j - 1));
    c = -(phi * sn);
    s = cs;
}

// ---- output --------------------------------------------------------------------------------

void put_number(std::string& out, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
}

void put_point(std::string& out, double x, double y) {
    out += "\"p\": [";
    put_number(out, x);
    out += ", ";
    put_number(out, y);
    out += "]";
}

void put_centre(std::string& out, double x, double y) {
    out += "\"c\": [";
    put_number(out, x);
    out += ", ";
    put_number(out, y);
    out += "]";
}

enum class Kind { point, lp4, lp6, lp8, anisotropic, power, moebius, circle, ellipse };

struct Drawer {
    std::array<double, 4> domain;
    double longer; ///< the longer side L
    std::mt19937_64 rng;

    void site(std::string& out, Kind kind) {
        const double x = uniform(rng, domain[0], domain[1]);
        const double y = uniform(rng, domain[2], domain[3]);
        out += "  {\"type\": ";
        switch (kind) {
        case Kind::point:
            out += "\"point\", ";
            put_point(out, x, y);
            break;
        case Kind::lp4:
        case Kind::lp6:
        case Kind::lp8:
            out += "\"lp\", ";
            put_point(out, x, y);
            out += kind == Kind::lp4   ? ", \"exponent\": 4"
                   : kind == Kind::lp6 ? ", \"exponent\": 6"
                                       : ", \"exponent\": 8";
            break;
        case Kind::anisotropic: {
            // M = R(theta) diag(l1, l2) R(theta)^T; the off-diagonal entry is computed once
            // and used twice, so M is exactly symmetric, and positive definite with a wide
            // margin (det M / (M00 M11) >= 0.22 before rounding).
            const double theta = 3.14159265358979323846 * uniform01(rng);
            const double l1 = log_uniform_pow2(rng, -2, 2);
            const double l2 = log_uniform_pow2(rng, -2, 2);
            double c = 0, s = 0;
            cos_sin(theta, c, s);
            const double m00 = l1 * c * c + l2 * s * s;
            const double m11 = l1 * s * s + l2 * c * c;
            const double m01 = (l1 - l2) * c * s;
            out += "\"anisotropic\", ";
            put_point(out, x, y);
            out += ", \"M\": [[";
            put_number(out, m00);
            out += ", ";
            put_number(out, m01);
            out += "], [";
            put_number(out, m01);
            out += ", ";
            put_number(out, m11);
            out += "]]";
            break;
        }
        case Kind::power: {
            const double w = uniform(rng, 0, 0.1 * longer);
            out += "\"power\", ";
            put_point(out, x, y);
            out += ", \"w\": ";
            put_number(out, w);
            break;
        }
        case Kind::moebius: {
            const double v = log_uniform_pow2(rng, -1, 1);
            const double w = uniform(rng, -0.1 * longer * longer, 0.1 * longer * longer);
            out += "\"moebius\", ";
            put_point(out, x, y);
            out += ", \"v\": ";
            put_number(out, v);
            out += ", \"w\": ";
            put_number(out, w);
            break;
        }
        case Kind::circle: {
            const double r = uniform(rng, 0, 0.02 * longer);
            out += "\"circle\", ";
            put_centre(out, x, y);
            out += ", \"r\": ";
            put_number(out, r);
            break;
        }
        case Kind::ellipse: {
            // a in [0.005 L, 0.03 L], b = a times a ratio in [0.2, 1], angle in [0, pi).
            const double a = uniform(rng, 0.005 * longer, 0.03 * longer);
            const double b = a * uniform(rng, 0.2, 1.0);
            const double angle = 3.14159265358979323846 * uniform01(rng);
            out += "\"ellipse\", ";
            put_centre(out, x, y);
            out += ", \"a\": ";
            put_number(out, a);
            out += ", \"b\": ";
            put_number(out, b);
            out += ", \"angle\": ";
            put_number(out, angle);
            break;
        }
        }
        out += "}";
    }
};

} // namespace

const std::vector<std::string>& random_scene_types() {
    static const std::vector<std::string> types = {
        "point", "lp4", "lp8", "anisotropic", "power", "moebius", "circle", "ellipse", "mixed"};
    return types;
}

std::string random_scene_json(const std::string& type, long n, std::uint64_t seed,
                              std::array<double, 4> domain) {
    Kind kind = Kind::point;
    bool mixed = false;
    if (type == "point")
        kind = Kind::point;
    else if (type == "lp4")
        kind = Kind::lp4;
    else if (type == "lp8")
        kind = Kind::lp8;
    else if (type == "anisotropic")
        kind = Kind::anisotropic;
    else if (type == "power")
        kind = Kind::power;
    else if (type == "moebius")
        kind = Kind::moebius;
    else if (type == "circle")
        kind = Kind::circle;
    else if (type == "ellipse")
        kind = Kind::ellipse;
    else if (type == "mixed")
        mixed = true;
    else
        throw std::invalid_argument("unknown random scene type '" + type +
                                    "' (one of point, lp4, lp8, anisotropic, power, moebius, "
                                    "circle, ellipse, mixed)");
    if (n < 1)
        throw std::invalid_argument("a random scene needs n >= 1 sites");
    for (double d : domain)
        if (!std::isfinite(d))
            throw std::invalid_argument("the domain is not finite");
    if (!(domain[0] < domain[1]) || !(domain[2] < domain[3]))
        throw std::invalid_argument("the domain is empty (xmin < xmax, ymin < ymax needed)");
    const double longer = std::max(domain[1] - domain[0], domain[3] - domain[2]);
    if (!std::isfinite(longer) || !std::isfinite(0.1 * longer * longer))
        throw std::invalid_argument("the domain is too large");

    Drawer draw{domain, longer, std::mt19937_64(seed)};
    std::string out;
    out.reserve(std::size_t(n) * (mixed || kind == Kind::anisotropic ? 140 : 70) + 64);
    out += "{\"domain\": [";
    for (std::size_t i = 0; i < 4; ++i) {
        if (i)
            out += ", ";
        put_number(out, domain[i]);
    }
    out += "],\n \"sites\": [\n";
    static constexpr Kind cycle[4] = {Kind::anisotropic, Kind::point, Kind::lp4, Kind::lp6};
    for (long i = 0; i < n; ++i) {
        if (i)
            out += ",\n";
        draw.site(out, mixed ? cycle[i % 4] : kind);
    }
    out += "\n ]}\n";
    return out;
}

} // namespace algvor
