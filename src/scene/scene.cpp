// Scene parsing and validation (FORMATS.md, "Scene (input), JSON"). See scene.hpp.
//
// How: nlohmann's SAX parser reads the text; its events build small trees in reusable flat
// arenas (`Tree`). The top-level object is one tree, except that the elements of its member
// `sites` are built one at a time into a second tree, validated, turned into their exact
// field, and the arena is reused for the next one: memory stays that of the result, and a
// site costs no allocation beyond its polynomial. The built-in fields are written coefficient
// by coefficient (no polynomial products, no text). Cost: a few microseconds a point site.
#include "src/scene/scene.hpp"

#include "certify/exact/implicitize.hpp"

#include <nlohmann/json.hpp>

#include <flint/fmpq_mpoly.h>
#include <gmp.h>

#include <algorithm>
#include <charconv>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace algvor {

namespace {

using json = nlohmann::json;

/// Deepest nesting of JSON containers accepted (a scene needs 5: top, sites, site, M, row).
constexpr int max_nesting = 16;
/// Most members an object may have (a site has at most 5): keeps the duplicate check cheap.
constexpr int max_members = 32;

[[noreturn]] void fail(const std::string& place, const std::string& what) {
    throw SceneError(place + ": " + what);
}

// ---- positions in the text -------------------------------------------------------------------

/// "line L, column C" of the byte at `index` (0-based; index == text.size() is the end).
/// Columns count code points, so that they match what an editor shows for UTF-8 text.
std::string line_column(const std::string& text, std::size_t index) {
    index = std::min(index, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < index; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++line;
            column = 1;
        } else if ((c & 0xC0) != 0x80) { // not a UTF-8 continuation byte
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// nlohmann's parse_error text without its "[json.exception...] parse error at line L,
/// column C: syntax error while parsing value - " preamble (we compute the place ourselves).
std::string json_error_detail(const std::string& what) {
    std::string s = what;
    const auto col = s.find(", column ");
    if (col != std::string::npos) {
        const auto colon = s.find(": ", col);
        if (colon != std::string::npos)
            s = s.substr(colon + 2);
    }
    const auto dash = s.find(" - ");
    if (s.rfind("syntax error", 0) == 0 && dash != std::string::npos)
        s = s.substr(dash + 3);
    return s;
}

bool blank(const std::string& text) {
    return std::all_of(text.begin(), text.end(),
                       [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; });
}

// ---- JSON values in flat arenas ----------------------------------------------------------------

enum class Kind { null, boolean, number, string, array, object };

struct Node {
    Kind kind = Kind::null;
    double number = 0; ///< a JSON number: the double it parses to
    std::string text;  ///< a string's value
    std::string key;   ///< the member name, when the parent is an object
    int parent = -1, first = -1, last = -1, next = -1;
    int size = 0;  ///< elements or members
    int index = 0; ///< position in the parent
};

/// A tree of JSON values stored in a vector that is reused from one tree to the next.
class Tree {
  public:
    explicit Tree(std::string root_place) : root_place_(std::move(root_place)) {}

    void clear() { used_ = 0; }
    bool empty() const { return used_ == 0; }
    const Node& root() const { return nodes_[0]; }
    const Node& at(int i) const { return nodes_[std::size_t(i)]; }
    Node& at(int i) { return nodes_[std::size_t(i)]; }

    /// Appends a value under `parent` (-1: the root); returns its index.
    int add(int parent, Kind kind) {
        if (used_ == nodes_.size())
            nodes_.emplace_back();
        const int i = int(used_++);
        Node& n = nodes_[std::size_t(i)];
        n.kind = kind;
        n.number = 0;
        n.text.clear();
        n.key.clear();
        n.parent = parent;
        n.first = n.last = n.next = -1;
        n.size = 0;
        n.index = 0;
        if (parent >= 0) {
            Node& p = at(parent);
            n.index = p.size++;
            if (p.last >= 0)
                at(p.last).next = i;
            else
                p.first = i;
            p.last = i;
        }
        return i;
    }

    /// The member `key` of object node `obj`, or nullptr.
    const Node* member(const Node& obj, std::string_view key) const {
        for (int c = obj.first; c >= 0; c = at(c).next)
            if (at(c).key == key)
                return &at(c);
        return nullptr;
    }
    /// Element k of array node `arr` (k < size).
    const Node& element(const Node& arr, int k) const {
        int c = arr.first;
        while (k-- > 0)
            c = at(c).next;
        return at(c);
    }

    /// The place of node i in error messages: "sites[3].M[0][1]", "domain", "top level".
    std::string place(int i) const {
        const Node& n = at(i);
        if (n.parent < 0)
            return root_place_;
        const Node& p = at(n.parent);
        if (p.kind == Kind::array)
            return place(n.parent) + "[" + std::to_string(n.index) + "]";
        if (p.parent < 0 && root_place_ == "top level")
            return n.key; // "domain", not "top level.domain"
        return place(n.parent) + "." + n.key;
    }
    std::string place(const Node& n) const { return place(int(&n - nodes_.data())); }

    void set_root_place(std::string p) { root_place_ = std::move(p); }

  private:
    std::vector<Node> nodes_;
    std::size_t used_ = 0;
    std::string root_place_;
};

const char* kind_name(const Node& v) {
    switch (v.kind) {
    case Kind::null:
        return "null";
    case Kind::boolean:
        return "a boolean";
    case Kind::number:
        return "a number";
    case Kind::string:
        return "a string";
    case Kind::array:
        return "an array";
    case Kind::object:
        return "an object";
    }
    return "?";
}

// ---- numbers -------------------------------------------------------------------------------

const Rational& largest_double() {
    static const Rational m = Rational::from_double(DBL_MAX);
    return m;
}

/// The double nearest to r (ties to even), r within the range of doubles.
double nearest_double(const Rational& r) {
    const double lo = r.to_double_down(), hi = r.to_double_up();
    if (lo == hi)
        return lo;
    const Rational dlo = r - Rational::from_double(lo), dhi = Rational::from_double(hi) - r;
    if (dlo < dhi)
        return lo;
    if (dhi < dlo)
        return hi;
    // A tie: the one whose significand is even (its last bit is the last bit of the word).
    return (std::bit_cast<std::uint64_t>(lo) & 1) == 0 ? lo : hi;
}

struct Number {
    Rational exact;
    double nearest = 0; ///< the double nearest to `exact`
};

/// A scene number (FORMATS.md): a JSON number is its double, exactly; a string is an exact
/// rational. Either must lie within the range of doubles (the double computations enclose it).
Number read_number(const Tree& t, const Node& v) {
    if (v.kind == Kind::number) {
        // Never infinite: nlohmann refuses an overflowing literal while parsing. Integers
        // beyond 2^53 become the nearest double, as strtod gives for any other literal.
        return {Rational::from_double(v.number), v.number};
    }
    if (v.kind == Kind::string) {
        Number n;
        if (!Rational::parse(v.text, n.exact))
            fail(t.place(v), "\"" + v.text +
                                 "\" is not a number (a string holds an exact rational such as "
                                 "\"1/3\" or \"0.1\")");
        const Rational minus = Rational(0) - n.exact;
        if (largest_double() < n.exact || largest_double() < minus)
            fail(t.place(v), "\"" + v.text + "\" is beyond the range of doubles");
        n.nearest = nearest_double(n.exact);
        return n;
    }
    fail(t.place(v), std::string("expected a number, found ") + kind_name(v));
}

// ---- fields --------------------------------------------------------------------------------

/// Writes a dx^2 + 2 b dx dy + c dy^2 - w, dx = x - px, dy = y - py, into polynomials
/// directly: the six coefficients are put over a common denominator (2^E when every input
/// is dyadic, their lcm otherwise) and pushed as the integer terms of the fmpq_mpoly
/// (content * primitive integer polynomial, FLINT's documented representation), which
/// fmpq_mpoly_reduce then makes canonical: one polynomial, one representation, either way.
class QuadraticWriter {
  public:
    QuadraticWriter() {
        for (auto& c : c_)
            fmpq_init(c);
        for (auto& z : z6_)
            fmpz_init(z);
        fmpz_init(d_);
        fmpz_init(t_);
        fmpz_init(u_);
    }
    ~QuadraticWriter() {
        for (auto& c : c_)
            fmpq_clear(c);
        for (auto& z : z6_)
            fmpz_clear(z);
        fmpz_clear(d_);
        fmpz_clear(t_);
        fmpz_clear(u_);
    }
    QuadraticWriter(const QuadraticWriter&) = delete;
    QuadraticWriter& operator=(const QuadraticWriter&) = delete;

    Polynomial operator()(const Rational& px, const Rational& py, const Rational& a,
                          const Rational& b, const Rational& c, const Rational& w) {
        Polynomial f(2);
        if (!dyadic(f, px, py, a, b, c, w))
            rational(f, px, py, a, b, c, w);
        return f;
    }

  private:
    // Terms in the order of the lex monomial order with x > y, descending.
    static constexpr ulong exps[6][2] = {{2, 0}, {1, 1}, {1, 0}, {0, 2}, {0, 1}, {0, 0}};

    /// s where den(r) = 2^s, else -1.
    static slong dyadic_exponent(const Rational& r) {
        const fmpz* d = fmpq_denref(r.get());
        const slong v = slong(fmpz_val2(d));
        return slong(fmpz_bits(d)) == v + 1 ? v : -1;
    }

    // z = u v 2^shift (v null: u 2^shift), or z += that (`add`, by t_). The shift first:
    // z and t_ then stay large (multi-limb), so their storage is reused from site to site.
    void shifted(fmpz_t z, const fmpz* u, const fmpz* v, slong shift, bool add) {
        fmpz* r = add ? t_ : z;
        fmpz_mul_2exp(r, u, ulong(shift));
        if (v)
            fmpz_mul(r, r, v);
        if (add)
            fmpz_add(z, z, t_);
    }

    // The inputs all dyadic, N 2^-s (scenes of doubles; false otherwise): the coefficients
    // times 2^E, E the largest of their denominators' exponents, are integers of the
    // inputs' numerators, summed after shifts, without the gcds of fractions (the rational
    // route below cost about 11K instructions a point site, this one 5K).
    bool dyadic(Polynomial& f, const Rational& px, const Rational& py, const Rational& a,
                const Rational& b, const Rational& c, const Rational& w) {
        const slong spx = dyadic_exponent(px), spy = dyadic_exponent(py), sa = dyadic_exponent(a),
                    sb = dyadic_exponent(b), sc = dyadic_exponent(c), sw = dyadic_exponent(w);
        if (std::min({spx, spy, sa, sb, sc, sw}) < 0)
            return false;
        const fmpz *Px = fmpq_numref(px.get()), *Py = fmpq_numref(py.get()),
                   *A = fmpq_numref(a.get()), *B = fmpq_numref(b.get()), *C = fmpq_numref(c.get()),
                   *W = fmpq_numref(w.get());
        const bool b0 = fmpz_is_zero(B);
        // Every term's exponent is at most one of these (all s >= 0).
        const slong E = std::max({sa + 2 * spx, sb + spx + spy, sc + 2 * spy, sw});
        shifted(z6_[0], A, nullptr, E - sa, false);
        if (b0)
            fmpz_zero(z6_[1]);
        else
            shifted(z6_[1], B, nullptr, E - sb + 1, false);
        // x: -2 (a px + b py); y: -2 (c py + b px)
        shifted(z6_[2], A, Px, E - sa - spx + 1, false);
        shifted(z6_[3], C, nullptr, E - sc, false);
        shifted(z6_[4], C, Py, E - sc - spy + 1, false);
        if (!b0) {
            shifted(z6_[2], B, Py, E - sb - spy + 1, true);
            shifted(z6_[4], B, Px, E - sb - spx + 1, true);
        }
        fmpz_neg(z6_[2], z6_[2]);
        fmpz_neg(z6_[4], z6_[4]);
        // 1: a px^2 + 2 b px py + c py^2 - w
        fmpz_mul(u_, A, Px);
        shifted(z6_[5], u_, Px, E - sa - 2 * spx, false);
        fmpz_mul(u_, C, Py);
        shifted(z6_[5], u_, Py, E - sc - 2 * spy, true);
        if (!b0) {
            fmpz_mul(u_, B, Px);
            shifted(z6_[5], u_, Py, E - sb - spx - spy + 1, true);
        }
        if (!fmpz_is_zero(W)) {
            fmpz_neg(u_, W);
            shifted(z6_[5], u_, nullptr, E - sw, true);
        }
        // Canonical: when one coefficient is +-2^m (x^2's of point and power sites), the gcd
        // of all is 2^g, g their least 2-valuation: the primitive part with a positive
        // leading term and the content are had by shifts (else by fmpq_mpoly_reduce's gcds).
        slong g = -1;
        bool power_of_two = false;
        int lead = 0; // the sign of the leading term (the first in exps' order)
        for (const auto& z : z6_)
            if (!fmpz_is_zero(z)) {
                const slong v = slong(fmpz_val2(z));
                g = g < 0 ? v : std::min(g, v);
                power_of_two = power_of_two || slong(fmpz_bits(z)) == v + 1;
                lead = lead != 0 ? lead : fmpz_sgn(z);
            }
        if (!power_of_two) {
            fmpz_one(d_);
            fmpz_mul_2exp(d_, d_, ulong(E));
            set_terms(f, z6_, d_);
            return true;
        }
        fmpq_mpoly_struct* P = f.get();
        const fmpz_mpoly_ctx_struct* zctx = f.ctx()->zctx;
        fmpz_mpoly_fit_length(P->zpoly, 6, zctx);
        for (std::size_t i = 0; i < 6; ++i)
            if (!fmpz_is_zero(z6_[i])) {
                fmpz_fdiv_q_2exp(z6_[i], z6_[i], ulong(g)); // exact
                if (lead < 0)
                    fmpz_neg(z6_[i], z6_[i]);
                fmpz_mpoly_push_term_fmpz_ui(P->zpoly, z6_[i], exps[i], zctx);
            }
        // content lead 2^(g - E), in lowest terms
        fmpz_set_si(fmpq_numref(P->content), lead);
        fmpz_mul_2exp(fmpq_numref(P->content), fmpq_numref(P->content),
                      ulong(std::max(g - E, slong(0))));
        fmpz_one(fmpq_denref(P->content));
        fmpz_mul_2exp(fmpq_denref(P->content), fmpq_denref(P->content),
                      ulong(std::max(E - g, slong(0))));
        return true;
    }

    // f = (the integer coefficients z in the order of exps) / d, made canonical.
    static void set_terms(Polynomial& f, const fmpz_t* z, const fmpz_t d) {
        fmpq_mpoly_struct* A = f.get();
        const fmpz_mpoly_ctx_struct* zctx = f.ctx()->zctx;
        fmpz_mpoly_fit_length(A->zpoly, 6, zctx);
        for (std::size_t i = 0; i < 6; ++i)
            if (!fmpz_is_zero(z[i]))
                fmpz_mpoly_push_term_fmpz_ui(A->zpoly, z[i], exps[i], zctx);
        fmpz_one(fmpq_numref(A->content));
        fmpz_set(fmpq_denref(A->content), d);
        fmpq_mpoly_reduce(A, f.ctx());
    }

    void rational(Polynomial& f, const Rational& px, const Rational& py, const Rational& a,
                  const Rational& b, const Rational& c, const Rational& w) {
        // x^2, x y, x, y^2, y, 1. (Products by 0 and 1, the point-like cases, are skipped.)
        const bool b0 = b.sign() == 0;
        fmpq_set(c_[0], a.get());
        fmpq_mul_2exp(c_[1], b.get(), 1);
        fmpq_set(c_[3], c.get());
        // x: -2 (a px + b py); y: -2 (c py + b px)
        times(c_[2], a, px);
        if (!b0)
            fmpq_addmul(c_[2], b.get(), py.get());
        fmpq_mul_2exp(c_[2], c_[2], 1);
        fmpq_neg(c_[2], c_[2]);
        times(c_[4], c, py);
        if (!b0)
            fmpq_addmul(c_[4], b.get(), px.get());
        fmpq_mul_2exp(c_[4], c_[4], 1);
        fmpq_neg(c_[4], c_[4]);
        // 1: a px^2 + 2 b px py + c py^2 - w = -(px cx + py cy) / 2 - w, cx and cy the
        //    coefficients of x and y just computed.
        fmpq_mul(c_[5], px.get(), c_[2]);
        fmpq_addmul(c_[5], py.get(), c_[4]);
        fmpq_div_2exp(c_[5], c_[5], 1);
        fmpq_neg(c_[5], c_[5]);
        if (w.sign() != 0)
            fmpq_sub(c_[5], c_[5], w.get());

        fmpz_one(d_);
        for (const auto& ci : c_)
            if (!fmpq_is_zero(ci))
                fmpz_lcm(d_, d_, fmpq_denref(ci));
        for (std::size_t i = 0; i < 6; ++i) {
            fmpz_zero(z6_[i]);
            if (!fmpq_is_zero(c_[i])) {
                fmpz_divexact(z6_[i], d_, fmpq_denref(c_[i]));
                fmpz_mul(z6_[i], z6_[i], fmpq_numref(c_[i]));
            }
        }
        set_terms(f, z6_, d_);
    }

    static void times(fmpq* r, const Rational& u, const Rational& v) {
        if (fmpq_is_one(u.get()))
            fmpq_set(r, v.get());
        else
            fmpq_mul(r, u.get(), v.get());
    }

    fmpq_t c_[6];
    fmpz_t z6_[6]; ///< the integer coefficients, in the order of exps
    fmpz_t d_, t_, u_;
};

/// A hash of the exact polynomial. FLINT's fmpq_mpoly is canonical (content times a
/// primitive integer polynomial with positive leading coefficient, terms sorted), and so is
/// each fmpz (an mpz only for values beyond a word, its limbs normalised), so equal
/// polynomials hash equally. Integers enter by their words: the value, or the mpz's signed
/// size and limbs (their residues mod 2^61 - 1 cost 1.2K instructions a point site).
std::uint64_t field_hash(const Polynomial& f) {
    auto mix = [](std::uint64_t h, std::uint64_t v) {
        h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdULL;
        return h ^ (h >> 33);
    };
    auto mix_fmpz = [&](std::uint64_t h, const fmpz* z) {
        if (!COEFF_IS_MPZ(*z))
            return mix(h, std::uint64_t(*z));
        const mpz_srcptr m = COEFF_TO_PTR(*z);
        h = mix(h, std::uint64_t(m->_mp_size));
        for (std::size_t i = 0; i < mpz_size(m); ++i)
            h = mix(h, std::uint64_t(mpz_getlimbn(m, mp_size_t(i))));
        return h;
    };
    const fmpq_mpoly_struct* A = f.get();
    const fmpz_mpoly_ctx_struct* zctx = f.ctx()->zctx;
    const slong terms = A->zpoly->length;
    std::uint64_t h = mix(0, std::uint64_t(terms));
    h = mix_fmpz(h, fmpq_numref(A->content));
    h = mix_fmpz(h, fmpq_denref(A->content));
    ulong exps[max_vars] = {0, 0, 0};
    h = mix(h, std::uint64_t(f.nvars()));
    for (slong k = 0; k < terms; ++k) {
        fmpz_mpoly_get_term_exp_ui(exps, A->zpoly, k, zctx);
        for (int v = 0; v < f.nvars(); ++v)
            h = mix(h, exps[v]);
        h = mix_fmpz(h, A->zpoly->coeffs + k);
    }
    return h;
}

// ---- sites ---------------------------------------------------------------------------------

struct SiteRule {
    const char* name;
    SiteType type;
    std::vector<std::string_view> required; ///< besides "type"
    std::vector<std::string_view> optional;
};

const std::vector<SiteRule>& site_rules() {
    static const std::vector<SiteRule> rules = {
        {"point", SiteType::point, {"p"}, {}},
        {"lp", SiteType::lp, {"p", "exponent"}, {}},
        {"anisotropic", SiteType::anisotropic, {"p", "M"}, {"w"}},
        {"power", SiteType::power, {"p", "w"}, {}},
        {"moebius", SiteType::moebius, {"p", "v", "w"}, {}},
        {"polynomial", SiteType::polynomial, {"f"}, {}},
        {"circle", SiteType::circle, {"c", "r"}, {}},
        {"ellipse", SiteType::ellipse, {"c", "a", "b"}, {"angle"}},
        {"support", SiteType::support, {"c", "fourier"}, {}},
        {"implicit", SiteType::implicit, {"g"}, {}},
    };
    return rules;
}

/// Most Fourier coefficients of a support function: 8 harmonics, an implicit equation of
/// degree 18 in x, y and 16 in z (the resultant then takes well under a second).
constexpr std::size_t max_fourier = 17;

/// The exact rotation by `angle` (mod pi): cosine (1 - t^2) / (1 + t^2), sine 2t / (1 + t^2),
/// t the double nearest to tan(angle' / 2), angle' = angle reduced to [-pi/2, pi/2] (an
/// ellipse is symmetric under a half turn), so |t| <= 1 and the rotation is within a few
/// units of 1e-16 radians of the angle given.
void rational_rotation(double angle, Rational& rc, Rational& rs) {
    const double reduced = std::remainder(angle, 3.14159265358979323846);
    const Rational t = Rational::from_double(std::tan(reduced / 2));
    const Rational one(1), t2 = t * t;
    rc = (one - t2) / (one + t2);
    rs = (Rational(2) * t) / (one + t2);
}

/// Validates one element of `sites` and builds its field.
class SiteBuilder {
  public:
    Site build(const Tree& t) {
        const Node& s = t.root();
        const std::string place = t.place(0);
        if (s.kind != Kind::object)
            fail(place, std::string("expected an object, found ") + kind_name(s));
        const Node* type = t.member(s, "type");
        if (!type)
            fail(place, "missing member 'type'");
        if (type->kind != Kind::string)
            fail(place + ".type", std::string("expected a string, found ") + kind_name(*type));
        const std::string& name = type->text;
        const SiteRule* rule = nullptr;
        for (const auto& r : site_rules())
            if (name == r.name)
                rule = &r;
        if (!rule)
            fail(place + ".type", "unknown type '" + name +
                                      "' (one of point, lp, anisotropic, power, moebius, "
                                      "polynomial; circle, ellipse, support, implicit)");
        const auto listed = [](const std::vector<std::string_view>& names, const std::string& k) {
            return std::find(names.begin(), names.end(), k) != names.end();
        };
        for (int c = s.first; c >= 0; c = t.at(c).next) {
            const std::string& key = t.at(c).key;
            if (key != "type" && !listed(rule->required, key) && !listed(rule->optional, key))
                fail(place, "unknown member '" + key + "'");
        }
        for (const auto member : rule->required)
            if (!t.member(s, member))
                fail(place, "missing member '" + std::string(member) + "'");

        Site site;
        site.type = rule->type;
        if (rule->type == SiteType::polynomial) {
            const Node& f = *t.member(s, "f");
            if (f.kind != Kind::string)
                fail(t.place(f), std::string("expected a string holding a polynomial in x, y, "
                                             "found ") +
                                     kind_name(f));
            try {
                site.field = Polynomial::parse(f.text, 2);
            } catch (const PolynomialError& e) {
                fail(t.place(f), e.what());
            }
            return site;
        }
        if (is_implicit(rule->type))
            return build_implicit(t, s, rule->type);

        const Node& pj = *t.member(s, "p");
        if (pj.kind != Kind::array || pj.size != 2)
            fail(t.place(pj), "expected [x, y], two numbers");
        const Number px = read_number(t, t.element(pj, 0));
        const Number py = read_number(t, t.element(pj, 1));
        site.location = std::array<double, 2>{px.nearest, py.nearest};

        switch (rule->type) {
        case SiteType::point:
            site.field = quadratic_(px.exact, py.exact, one_, zero_, one_, zero_);
            break;
        case SiteType::lp: {
            const Node& ej = *t.member(s, "exponent");
            const Rational e = read_number(t, ej).exact;
            const bool integer = fmpz_is_one(fmpq_denref(e.get()));
            if (!integer || e < Rational(2) || !fmpz_is_even(fmpq_numref(e.get())))
                throw SceneError(t.place(ej) + " is not an even integer >= 2");
            if (Rational(max_degree) < e)
                throw SceneError(t.place(ej) + " exceeds " + std::to_string(max_degree) +
                                 ", the largest degree");
            const auto k = static_cast<unsigned>(fmpz_get_si(fmpq_numref(e.get())));
            site.field =
                (x_ - Polynomial(2, px.exact)).pow(k) + (y_ - Polynomial(2, py.exact)).pow(k);
            break;
        }
        case SiteType::anisotropic: {
            const Node& mj = *t.member(s, "M");
            const auto pair = [](const Node& n) { return n.kind == Kind::array && n.size == 2; };
            if (!pair(mj) || !pair(t.element(mj, 0)) || !pair(t.element(mj, 1)))
                fail(t.place(mj), "expected [[a, b], [b, c]], a 2x2 array of numbers");
            std::array<Rational, 4> m;
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j)
                    m[std::size_t(2 * i + j)] =
                        read_number(t, t.element(t.element(mj, i), j)).exact;
            if (!(m[1] == m[2]))
                throw SceneError(t.place(mj) + " is not symmetric (M[0][1] != M[1][0])");
            if (m[0].sign() <= 0 || (m[0] * m[3] - m[1] * m[2]).sign() <= 0)
                throw SceneError(t.place(mj) + " is not positive definite");
            const Node* wj = t.member(s, "w");
            const Rational w = wj ? read_number(t, *wj).exact : zero_;
            site.field = quadratic_(px.exact, py.exact, m[0], m[1], m[3], w);
            break;
        }
        case SiteType::power: {
            const Rational w = read_number(t, *t.member(s, "w")).exact;
            site.field = quadratic_(px.exact, py.exact, one_, zero_, one_, w * w);
            break;
        }
        case SiteType::moebius: {
            const Node& vj = *t.member(s, "v");
            const Rational v = read_number(t, vj).exact;
            const Rational w = read_number(t, *t.member(s, "w")).exact;
            if (v.sign() <= 0)
                throw SceneError(t.place(vj) + " is not positive");
            site.field = quadratic_(px.exact, py.exact, v, zero_, v, w);
            break;
        }
        case SiteType::polynomial:
        case SiteType::circle:
        case SiteType::ellipse:
        case SiteType::support:
        case SiteType::implicit:
            break; // handled above
        }
        return site;
    }

  private:
    Site build_implicit(const Tree& t, const Node& s, SiteType type) {
        Site site;
        site.type = type;
        auto im = std::make_shared<ImplicitSite>();
        if (type == SiteType::implicit) {
            const Node& gj = *t.member(s, "g");
            if (gj.kind != Kind::string)
                fail(t.place(gj),
                     std::string("expected a string holding a polynomial in x, y, z, found ") +
                         kind_name(gj));
            try {
                im->g = Polynomial::parse(gj.text, 3);
            } catch (const PolynomialError& e) {
                fail(t.place(gj), e.what());
            }
            const int d = im->g.degree(2);
            if (d < 1)
                throw SceneError(t.place(gj) + " does not contain z (the distance is a root in z)");
            // The coefficient of z^d: a polynomial in x, y that must be a nonzero constant.
            const Grid<Rational> dense = im->g.dense();
            for (int j = 0; j <= dense.deg[1]; ++j)
                for (int i = 0; i <= dense.deg[0]; ++i)
                    if ((i > 0 || j > 0) && dense.at(i, j, d).sign() != 0)
                        throw SceneError(t.place(gj) + " has a coefficient of z^" +
                                         std::to_string(d) +
                                         " that depends on x, y (a nonzero constant is needed "
                                         "for a root bound)");
            site.implicit = std::move(im);
            return site;
        }
        const Node& cj = *t.member(s, "c");
        if (cj.kind != Kind::array || cj.size != 2)
            fail(t.place(cj), "expected [x, y], two numbers");
        const Number cx = read_number(t, t.element(cj, 0));
        const Number cy = read_number(t, t.element(cj, 1));
        site.location = std::array<double, 2>{cx.nearest, cy.nearest};
        im->cx = cx.exact;
        im->cy = cy.exact;
        switch (type) {
        case SiteType::circle: {
            const Node& rj = *t.member(s, "r");
            im->r = read_number(t, rj).exact;
            if (im->r.sign() < 0)
                throw SceneError(t.place(rj) + " is negative");
            im->g = circle_offset(im->cx, im->cy, im->r);
            break;
        }
        case SiteType::ellipse: {
            const Node& aj = *t.member(s, "a");
            const Node& bj = *t.member(s, "b");
            im->a = read_number(t, aj).exact;
            im->b = read_number(t, bj).exact;
            if (im->b.sign() <= 0)
                throw SceneError(t.place(bj) + " is not positive");
            if (im->a < im->b)
                throw SceneError(t.place(bj) + " exceeds a (a >= b > 0 is required)");
            const Node* anglej = t.member(s, "angle");
            const double angle = anglej ? read_number(t, *anglej).nearest : 0.0;
            rational_rotation(angle, im->rc, im->rs);
            im->g = ellipse_offset(im->cx, im->cy, im->a, im->b, im->rc, im->rs);
            break;
        }
        case SiteType::support: {
            const Node& fj = *t.member(s, "fourier");
            if (fj.kind != Kind::array || fj.size % 2 == 0 || std::size_t(fj.size) > max_fourier)
                fail(t.place(fj), "expected an array of 1, 3, 5, ... or " +
                                      std::to_string(max_fourier) +
                                      " numbers (f0, then a cosine and a sine coefficient for "
                                      "each harmonic)");
            for (int k = 0; k < fj.size; ++k)
                im->fourier.push_back(read_number(t, t.element(fj, k)).exact);
            // h + h'' = f0 + sum_k (1 - k^2) (f(2k-1) cos kt + f(2k) sin kt).
            std::vector<Rational> curvature = im->fourier;
            for (std::size_t i = 1; i < curvature.size(); ++i) {
                const long k = long((i + 1) / 2);
                curvature[i] = curvature[i] * Rational(1 - k * k);
            }
            if (!trig_positive(curvature))
                throw SceneError(t.place(fj) +
                                 " does not define a convex curve (h + h'' is not positive "
                                 "for every t)");
            im->g = support_offset(im->cx, im->cy, im->fourier);
            break;
        }
        default:
            break;
        }
        site.implicit = std::move(im);
        return site;
    }

    QuadraticWriter quadratic_;
    const Rational zero_{0}, one_{1};
    const Polynomial x_ = Polynomial::variable(2, 0);
    const Polynomial y_ = Polynomial::variable(2, 1);
};

// ---- the SAX layer -------------------------------------------------------------------------

/// Builds the top-level value into `top`, except that the elements of the top-level member
/// `sites`, when it is an array, are built into a second tree one by one and turned into
/// Sites as each completes. The member `sites` itself stays in `top` as an empty array.
class SceneSax : public nlohmann::json_sax<json> {
  public:
    SceneSax(const std::string& text, std::vector<Site>& sites) : text_(text), sites_(sites) {}

    Tree top{"top level"};
    bool sites_streamed = false; ///< `sites` was an array (its elements went to sites_)

    bool null() override { return scalar(Kind::null); }
    bool boolean(bool) override { return scalar(Kind::boolean); }
    bool number_integer(number_integer_t v) override { return number(double(v)); }
    bool number_unsigned(number_unsigned_t v) override { return number(double(v)); }
    bool number_float(number_float_t v, const string_t&) override { return number(v); }
    bool string(string_t& s) override {
        Node& n = add(Kind::string);
        n.text = std::move(s);
        return finish_scalar();
    }
    bool binary(binary_t&) override { return scalar(Kind::null); } // not produced by JSON text

    bool start_object(std::size_t) override { return open(Kind::object); }
    bool start_array(std::size_t) override {
        if (!streaming_ && stack_.size() == 1 && top.at(stack_[0]).parent < 0 &&
            top.at(stack_[0]).kind == Kind::object && pending_key_ == "sites") {
            // The top-level `sites`: its placeholder in `top`, then stream the elements.
            add(Kind::array);
            sites_streamed = true;
            streaming_ = true;
            sites_depth_ = stack_.size();
            return true;
        }
        return open(Kind::array);
    }
    bool end_object() override { return close(); }
    bool end_array() override {
        if (streaming_ && stack_.size() == sites_depth_) { // the end of `sites`
            streaming_ = false;
            return true;
        }
        return close();
    }

    bool key(string_t& k) override {
        const Tree& t = tree();
        const Node& obj = t.at(stack_.back());
        if (t.member(obj, k))
            fail(t.place(obj), "duplicate member '" + k + "'");
        if (obj.size >= max_members)
            fail(t.place(obj), "more than " + std::to_string(max_members) + " members");
        pending_key_ = std::move(k);
        return true;
    }

    bool parse_error(std::size_t position, const std::string&,
                     const nlohmann::json::exception& ex) override {
        // `position` counts the bytes read, the faulty one included: it is at position - 1,
        // or past the end when the text stops early.
        const std::size_t at = position == 0 ? 0 : position - 1;
        if (blank(text_))
            throw SceneError(line_column(text_, 0) + ": empty file (no JSON value)");
        if (at >= text_.size())
            throw SceneError(line_column(text_, text_.size()) +
                             ": unexpected end of file (the scene is truncated)");
        if (ex.id == 406) // out_of_range.406: a number literal beyond the range of doubles
            throw SceneError(line_column(text_, at) + ": number beyond the range of doubles");
        throw SceneError(line_column(text_, at) + ": " + json_error_detail(ex.what()));
    }

  private:
    /// The tree receiving values now, and its open containers.
    Tree& tree() { return streaming_ ? site_ : top; }

    /// Adds a value where the next value goes: an element of the innermost open container
    /// (or a member, named by the pending key), or a new root.
    Node& add(Kind kind) {
        Tree& t = tree();
        const bool new_site = streaming_ && stack_.size() == sites_depth_;
        if (new_site) {
            t.clear();
            t.set_root_place("sites[" + std::to_string(sites_.size()) + "]");
        }
        const int parent = new_site || stack_.empty() ? -1 : stack_.back();
        const int i = t.add(parent, kind);
        Node& n = t.at(i);
        if (parent >= 0 && t.at(parent).kind == Kind::object)
            n.key = pending_key_;
        last_ = i;
        return n;
    }

    bool scalar(Kind kind) {
        add(kind);
        return finish_scalar();
    }
    bool number(double v) {
        add(Kind::number).number = v;
        return finish_scalar();
    }
    bool finish_scalar() {
        if (streaming_ && stack_.size() == sites_depth_)
            site_done();
        return true;
    }

    bool open(Kind kind) {
        if (int(stack_.size()) >= max_nesting) {
            // Name the place the container would have had.
            Node& n = add(kind);
            static_cast<void>(n);
            fail(tree().place(last_),
                 "nested deeper than " + std::to_string(max_nesting) + " levels");
        }
        add(kind);
        stack_.push_back(last_);
        return true;
    }

    bool close() {
        stack_.pop_back();
        if (streaming_ && stack_.size() == sites_depth_)
            site_done();
        return true;
    }

    void site_done() {
        if (sites_.size() >= std::size_t(INT32_MAX))
            fail("sites", "more than 2^31 - 1 sites");
        sites_.push_back(builder_.build(site_));
    }

    const std::string& text_;
    std::vector<Site>& sites_;
    Tree site_{"sites[0]"};
    /// Open containers (node indices), of `top` and then, while streaming, of `site_`; the
    /// streamed array itself has no entry: while streaming, stack_.size() >= sites_depth_.
    std::vector<int> stack_;
    std::string pending_key_;
    int last_ = -1;
    bool streaming_ = false;
    std::size_t sites_depth_ = 0;
    SiteBuilder builder_;
};

/// The polynomial that determines a site's field: f, or g for implicit sites.
const Polynomial& identity(const Site& s) {
    return s.implicit ? s.implicit->g : s.field;
}

/// Equal fields: the same polynomial, and for implicit sites the same type too (a circle and
/// an `implicit` site with the same cone take different roots).
bool same_field(const Site& a, const Site& b) {
    if (is_implicit(a.type) != is_implicit(b.type))
        return false;
    if (!is_implicit(a.type))
        return a.field == b.field;
    return a.type == b.type && a.implicit->g == b.implicit->g;
}

void find_duplicates(Scene& scene) {
    const std::size_t n = scene.sites.size();
    std::vector<std::pair<std::uint64_t, int>> keys(n);
    for (std::size_t i = 0; i < n; ++i)
        keys[i] = {field_hash(identity(scene.sites[i])), int(i)};
    std::sort(keys.begin(), keys.end());
    std::vector<int> owners; // the distinct fields among one run of equal hashes
    for (std::size_t a = 0; a < n;) {
        std::size_t b = a + 1;
        while (b < n && keys[b].first == keys[a].first)
            ++b;
        if (b - a > 1) {
            owners.clear();
            for (std::size_t k = a; k < b; ++k) { // ascending index within the run
                const int i = keys[k].second;
                const Site& si = scene.sites[std::size_t(i)];
                const auto o = std::find_if(owners.begin(), owners.end(), [&](int j) {
                    const Site& sj = scene.sites[std::size_t(j)];
                    return same_field(si, sj);
                });
                if (o == owners.end())
                    owners.push_back(i);
                else
                    scene.duplicates.emplace_back(i, *o);
            }
        }
        a = b;
    }
    std::sort(scene.duplicates.begin(), scene.duplicates.end());
}

/// The double computations on a field (Bernstein patches, interval bounds) must neither
/// overflow nor lose its variation on the domain to underflow. Past these, four points gave
/// an internal error on [-5e153, 5e153]^2 and wrong cells on [-1e-160, 1e-160]^2 (verify 612
/// of 20000 wrong), four l_8 sites ran without end on [-1e-40, 1e-40]^2. Both limits keep a
/// margin of 2^20 or more from the failures measured.
constexpr double max_log2_field = 1004;  ///< sum |c| B^k, B the largest |coordinate|
constexpr double min_log2_field = -1004; ///< max |c| L^d over the terms of top degree d

/// Refuses a field whose size on the domain the double computations cannot carry (the limits
/// above). Explicit fields f(x, y), or an implicit g(x, y, z) (z bounded like x and y).
void check_field_range(const Polynomial& f, const std::array<double, 4>& dom,
                       const std::string& place) {
    const int nvars = f.nvars();
    const double longer = std::max(dom[1] - dom[0], dom[3] - dom[2]);
    const double big = std::max({std::fabs(dom[0]), std::fabs(dom[1]), std::fabs(dom[2]),
                                 std::fabs(dom[3]), longer});
    const double log2_big = std::log2(big), log2_longer = std::log2(longer);
    const slong n = fmpq_mpoly_length(f.get(), f.ctx());
    if (n == 0)
        return;
    TermReader terms(f); // no canonical fraction per term: a point site 9.7K -> 1.2K instr.
    double hi = -HUGE_VAL, top = -HUGE_VAL;
    long top_degree = -1;
    for (slong i = 0; i < n; ++i) {
        ulong e[3] = {0, 0, 0};
        terms.exponents(i, e);
        long d = 0;
        for (int v = 0; v < nvars; ++v)
            d += long(e[v]);
        const double l = double(terms.log2_bits(i)); // log2 |c| within 1
        hi = std::max(hi, l + double(d) * log2_big);
        if (d > top_degree) {
            top_degree = d;
            top = -HUGE_VAL;
        }
        if (d == top_degree)
            top = std::max(top, l + double(d) * log2_longer);
    }
    hi += std::log2(double(n));
    char buf[200];
    if (hi > max_log2_field) {
        std::snprintf(buf, sizeof buf,
                      " is too large for double computations on the domain (its values reach "
                      "about 2^%.0f; at most 2^%.0f)",
                      hi, max_log2_field);
        throw SceneError(place + buf);
    }
    if (top_degree > 0 && top < min_log2_field) {
        std::snprintf(buf, sizeof buf,
                      " is too small for double computations on the domain (it varies by about "
                      "2^%.0f across it; at least 2^%.0f)",
                      top, min_log2_field);
        throw SceneError(place + buf);
    }
}

} // namespace

void check_eps(const std::array<double, 4>& domain, double eps, const std::string& what) {
    const double big = std::max({std::fabs(domain[0]), std::fabs(domain[1]),
                                 std::fabs(domain[2]), std::fabs(domain[3])});
    // Boxes are split at midpoints in doubles: below about 2^-52 |x| a split makes no
    // progress, and eps 1e-18 on [-2, 2]^2 ran without end. 2^-48 keeps a margin of 16.
    const double least = std::ldexp(big, -48);
    if (!(eps > 0) || !(eps >= least)) {
        char shortest[32];
        const auto end = std::to_chars(shortest, shortest + sizeof shortest, eps).ptr;
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      " is below the resolution of doubles on the domain (at least %.3g, 2^-48 "
                      "of its largest |coordinate|)",
                      least);
        throw SceneError(what + " " + std::string(shortest, end) + buf);
    }
}

const char* to_string(SiteType t) {
    switch (t) {
    case SiteType::point:
        return "point";
    case SiteType::lp:
        return "lp";
    case SiteType::anisotropic:
        return "anisotropic";
    case SiteType::power:
        return "power";
    case SiteType::moebius:
        return "moebius";
    case SiteType::polynomial:
        return "polynomial";
    case SiteType::circle:
        return "circle";
    case SiteType::ellipse:
        return "ellipse";
    case SiteType::support:
        return "support";
    case SiteType::implicit:
        return "implicit";
    }
    return "?";
}

bool is_implicit(SiteType t) {
    return t == SiteType::circle || t == SiteType::ellipse || t == SiteType::support ||
           t == SiteType::implicit;
}

bool has_implicit_sites(const Scene& scene) {
    return std::any_of(scene.sites.begin(), scene.sites.end(),
                       [](const Site& s) { return is_implicit(s.type); });
}

void check_domain_offset(const std::array<double, 4>& domain) {
    // The fields' values on the domain are about M^2 (M its largest |coordinate|: point sites'
    // |q - p|^2, whose |q|^2 is what make_fields subtracts, leave -2 p . q + |p|^2), rounded
    // to about M^2 2^-52, while their differences vary by about L^2 across it (L a side):
    // (L / M)^2 2^52 rounding units. Measured (50 random sites of each type on
    // [1, 1 + 2^-k]^2, and the review's 5 points scaled there; default eps): k = 20 (2^12
    // units) ran out of memory or did not end in 15 s for point and anisotropic sites and the
    // 5 points; k = 19 and 18 ended (point 0.2 s, anisotropic 7-11 s: 0.06 s on [-2, 2]^2);
    // lp4 and circle ended at all three. eps does not matter ([1, 1.00001]^2: eps 1e-9 to
    // 1e-12 in 0.1 s). Refused below 2^-18 of the largest |coordinate| (which refuses
    // [1, 1 + 2^-18] itself, just): a margin of 4 below the first failure. A side is checked
    // on its own axis (only square domains were measured).
    for (int axis = 0; axis < 2; ++axis) {
        const double lo = domain[std::size_t(2 * axis)], hi = domain[std::size_t(2 * axis + 1)];
        const double big = std::max(std::fabs(lo), std::fabs(hi));
        if (!(hi - lo < std::ldexp(big, -18)))
            continue;
        auto shortest = [](double v) {
            char b[32];
            const auto end = std::to_chars(b, b + sizeof b, v).ptr;
            return std::string(b, end);
        };
        const char* name = axis == 0 ? "x" : "y";
        throw SceneError("domain: its " + std::string(name) + " range [" + shortest(lo) + ", " +
                         shortest(hi) + "] is too narrow for its distance from 0 (width " +
                         shortest(hi - lo) + ", below 2^-18 of its largest |" + name + "|, " +
                         shortest(std::ldexp(big, -18)) +
                         "): doubles cannot resolve the fields' differences across it; "
                         "translate the scene towards the origin");
    }
}

std::array<double, 2> domain_origin(const std::array<double, 4>& domain) {
    std::array<double, 2> o{0, 0};
    for (std::size_t axis = 0; axis < 2; ++axis) {
        const double lo = domain[2 * axis], hi = domain[2 * axis + 1];
        if (lo > 0 && hi <= 2 * lo)
            o[axis] = lo;
        else if (hi < 0 && lo >= 2 * hi)
            o[axis] = hi;
    }
    return o;
}

namespace {

// p(x + ox, y + oy[, z]) over Q.
Polynomial shifted(const Polynomial& p, const Rational& ox, const Rational& oy) {
    const int n = p.nvars();
    std::vector<Polynomial> img;
    for (int v = 0; v < n; ++v)
        img.push_back(Polynomial::variable(n, v));
    if (n >= 1)
        img[0] = img[0] + Polynomial(n, ox);
    if (n >= 2)
        img[1] = img[1] + Polynomial(n, oy);
    return p.compose(img);
}

} // namespace

Scene translated_scene(const Scene& scene, const std::array<double, 2>& origin) {
    Scene out = scene;
    for (std::size_t axis = 0; axis < 2; ++axis) {
        for (std::size_t end = 0; end < 2; ++end) {
            const double v = scene.domain[2 * axis + end], t = v - origin[axis];
            // Exact (domain_origin's choice): the moved end plus the origin gives it back.
            if (!(t + origin[axis] == v) || !(v - t == origin[axis]))
                throw std::invalid_argument("translated_scene: the domain does not move exactly");
            out.domain[2 * axis + end] = t;
        }
    }
    if (origin[0] == 0 && origin[1] == 0)
        return out;
    const Rational ox = Rational::from_double(origin[0]), oy = Rational::from_double(origin[1]);
    for (Site& site : out.sites) {
        if (site.location)
            site.location = std::array<double, 2>{(*site.location)[0] - origin[0],
                                                  (*site.location)[1] - origin[1]};
        if (site.implicit) {
            auto im = std::make_shared<ImplicitSite>(*site.implicit);
            im->g = shifted(im->g, ox, oy);
            if (site.type != SiteType::implicit) { // circle, ellipse, support: their centre
                im->cx = im->cx - ox;
                im->cy = im->cy - oy;
            }
            site.implicit = std::move(im);
        } else {
            site.field = shifted(site.field, ox, oy);
        }
    }
    return out;
}

void check_double_range(const Scene& scene, std::optional<double> eps_flag) {
    check_domain_offset(scene.domain);
    for (std::size_t i = 0; i < scene.sites.size(); ++i) {
        const Site& site = scene.sites[i];
        const std::string place = "sites[" + std::to_string(i) + "]";
        if (site.implicit)
            check_field_range(site.implicit->g, scene.domain, place + ": its implicit equation");
        else
            check_field_range(site.field, scene.domain, place + ": its distance field");
    }
    if (eps_flag)
        check_eps(scene.domain, *eps_flag, "--eps");
    else
        check_eps(scene.domain, scene.eps,
                  scene.eps_given ? "eps" : "eps (by default L/4000, L the domain's longer side)");
}

Scene parse_scene(const std::string& json_text) {
    // nlohmann's lexer takes a NUL byte for the end of the text: refuse one first, or a file
    // with trailing binary garbage would pass.
    if (const auto nul = json_text.find('\0'); nul != std::string::npos)
        throw SceneError(line_column(json_text, nul) + ": NUL byte (the file is not JSON text)");

    Scene scene;
    SceneSax sax(json_text, scene.sites);
    json::sax_parse(json_text, &sax);
    const Tree& t = sax.top;
    const Node& top = t.root();

    if (top.kind != Kind::object)
        fail("top level", std::string("expected an object, found ") + kind_name(top));
    for (int c = top.first; c >= 0; c = t.at(c).next) {
        const std::string& key = t.at(c).key;
        if (key != "domain" && key != "eps" && key != "max_box" && key != "sites")
            fail("top level", "unknown member '" + key + "'");
    }
    const Node* d = t.member(top, "domain");
    const Node* sites = t.member(top, "sites");
    if (!d)
        fail("top level", "missing member 'domain'");
    if (!sites)
        fail("top level", "missing member 'sites'");

    if (d->kind != Kind::array || d->size != 4)
        fail("domain", "expected [xmin, xmax, ymin, ymax], four numbers");
    for (int i = 0; i < 4; ++i)
        scene.domain[std::size_t(i)] = read_number(t, t.element(*d, i)).nearest;
    if (!(scene.domain[0] < scene.domain[1]) || !(scene.domain[2] < scene.domain[3]))
        throw SceneError("domain is empty (xmin < xmax and ymin < ymax are required)");
    const double longer =
        std::max(scene.domain[1] - scene.domain[0], scene.domain[3] - scene.domain[2]);
    if (!std::isfinite(longer))
        throw SceneError("domain is too large (its sides overflow)");

    scene.eps = longer / 4000;
    scene.max_box = longer / 80;
    if (const Node* e = t.member(top, "eps")) {
        scene.eps = read_number(t, *e).nearest;
        scene.eps_given = true;
        if (!(scene.eps > 0))
            throw SceneError("eps is not positive");
    }
    if (const Node* m = t.member(top, "max_box")) {
        scene.max_box = read_number(t, *m).nearest;
        if (!(scene.max_box > 0))
            throw SceneError("max_box is not positive");
    }

    if (!sax.sites_streamed)
        fail("sites", std::string("expected an array of sites, found ") + kind_name(*sites));
    if (scene.sites.empty())
        fail("sites", "no sites (a scene needs at least one)");

    find_duplicates(scene);
    return scene;
}

Scene load_scene(const std::string& path) {
    std::string text;
    {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"),
                                                          &std::fclose);
        if (!f)
            throw SceneError(path + ": cannot read file");
        char buf[1 << 16];
        std::size_t got = 0;
        while ((got = std::fread(buf, 1, sizeof buf, f.get())) > 0)
            text.append(buf, got);
        if (std::ferror(f.get()))
            throw SceneError(path + ": cannot read file");
    }
    try {
        return parse_scene(text);
    } catch (const SceneError& e) {
        throw SceneError(path + ": " + e.what());
    }
}

} // namespace algvor
