#include "algebra/poly/polynomial.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <vector>

namespace algvor {

namespace {

struct Contexts {
    std::array<fmpq_mpoly_ctx_t, max_vars> c;
    Contexts() {
        for (int n = 1; n <= max_vars; ++n)
            fmpq_mpoly_ctx_init(c[std::size_t(n - 1)], n, ORD_LEX);
    }
    ~Contexts() {
        for (auto& x : c)
            fmpq_mpoly_ctx_clear(x);
    }
};

const char* const var_names[max_vars] = {"x", "y", "z"};

void check_nvars(int n) {
    if (n < 1 || n > max_vars)
        throw std::invalid_argument("Polynomial: 1 to 3 variables");
}

} // namespace

const fmpq_mpoly_ctx_struct* Polynomial::context(int nvars) {
    check_nvars(nvars);
    static const Contexts all; // immutable once built; FLINT only reads it
    return all.c[std::size_t(nvars - 1)];
}

Polynomial::Polynomial(int nvars) : nvars_(nvars) {
    check_nvars(nvars);
    fmpq_mpoly_init(p_, ctx());
}

Polynomial::Polynomial(int nvars, const Rational& constant) : Polynomial(nvars) {
    fmpq_mpoly_set_fmpq(p_, constant.get(), ctx());
}

Polynomial Polynomial::variable(int nvars, int var) {
    Polynomial p(nvars);
    if (var < 0 || var >= nvars)
        throw std::invalid_argument("Polynomial::variable: no such variable");
    fmpq_mpoly_gen(p.p_, slong(var), p.ctx());
    return p;
}

Polynomial::Polynomial(const Polynomial& o) : Polynomial(o.nvars_) {
    fmpq_mpoly_set(p_, o.p_, ctx());
}
Polynomial::Polynomial(Polynomial&& o) noexcept : nvars_(o.nvars_) {
    fmpq_mpoly_init(p_, ctx());
    fmpq_mpoly_swap(p_, o.p_, ctx());
}
Polynomial& Polynomial::operator=(const Polynomial& o) {
    if (this != &o) {
        Polynomial t(o);
        *this = std::move(t);
    }
    return *this;
}
Polynomial& Polynomial::operator=(Polynomial&& o) noexcept {
    // Contexts differ between variable counts: swap the owners, the destructor of o clears ours.
    std::swap(nvars_, o.nvars_);
    fmpq_mpoly_swap(p_, o.p_, ctx()); // swap is a plain struct swap in FLINT, context-agnostic
    return *this;
}
Polynomial::~Polynomial() {
    fmpq_mpoly_clear(p_, ctx());
}

int Polynomial::degree(int var) const {
    if (fmpq_mpoly_is_zero(p_, ctx()))
        return 0;
    return int(fmpq_mpoly_degree_si(p_, slong(var), ctx()));
}

bool Polynomial::is_zero() const {
    return fmpq_mpoly_is_zero(p_, ctx());
}

Grid<Rational> Polynomial::dense(std::array<int, max_vars> min_deg) const {
    std::array<int, max_vars> d{0, 0, 0};
    for (int a = 0; a < nvars_; ++a)
        d[std::size_t(a)] = std::max(degree(a), min_deg[std::size_t(a)]);
    Grid<Rational> g(nvars_, d);
    const slong terms = fmpq_mpoly_length(p_, ctx());
    std::vector<ulong> exp(static_cast<std::size_t>(nvars_));
    for (slong k = 0; k < terms; ++k) {
        fmpq_mpoly_get_term_exp_ui(exp.data(), p_, k, ctx());
        const int i0 = int(exp[0]), i1 = nvars_ > 1 ? int(exp[1]) : 0,
                  i2 = nvars_ > 2 ? int(exp[2]) : 0;
        fmpq_mpoly_get_term_coeff_fmpq(g.at(i0, i1, i2).get(), p_, k, ctx());
    }
    return g;
}

Rational Polynomial::evaluate(const Rational* point) const {
    Rational r;
    std::vector<fmpq*> vals(static_cast<std::size_t>(nvars_));
    std::vector<Rational> copy(point, point + nvars_);
    for (int a = 0; a < nvars_; ++a)
        vals[std::size_t(a)] = copy[std::size_t(a)].get();
    fmpq_mpoly_evaluate_all_fmpq(r.get(), p_, vals.data(), ctx());
    return r;
}

std::string Polynomial::str() const {
    char* s = fmpq_mpoly_get_str_pretty(p_, const_cast<const char**>(var_names), ctx());
    std::string out(s);
    flint_free(s);
    return out;
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
    if (a.nvars_ != b.nvars_)
        throw std::invalid_argument("Polynomial: variable counts differ");
    Polynomial r(a.nvars_);
    fmpq_mpoly_add(r.p_, a.p_, b.p_, r.ctx());
    return r;
}
Polynomial operator-(const Polynomial& a, const Polynomial& b) {
    if (a.nvars_ != b.nvars_)
        throw std::invalid_argument("Polynomial: variable counts differ");
    Polynomial r(a.nvars_);
    fmpq_mpoly_sub(r.p_, a.p_, b.p_, r.ctx());
    return r;
}
Polynomial operator*(const Polynomial& a, const Polynomial& b) {
    if (a.nvars_ != b.nvars_)
        throw std::invalid_argument("Polynomial: variable counts differ");
    Polynomial r(a.nvars_);
    fmpq_mpoly_mul(r.p_, a.p_, b.p_, r.ctx());
    return r;
}
Polynomial Polynomial::pow(unsigned e) const {
    Polynomial r(nvars_);
    fmpq_mpoly_pow_ui(r.p_, p_, e, ctx());
    return r;
}
Polynomial Polynomial::compose(std::vector<Polynomial>& images) const {
    if (images.size() != std::size_t(nvars_) || images.empty())
        throw std::invalid_argument("Polynomial::compose: one image per variable is needed");
    std::vector<fmpq_mpoly_struct*> ptr;
    for (Polynomial& q : images) {
        if (q.nvars_ != images[0].nvars_)
            throw std::invalid_argument("Polynomial::compose: images in different variables");
        ptr.push_back(q.get());
    }
    Polynomial r(images[0].nvars_);
    fmpq_mpoly_compose_fmpq_mpoly(r.p_, p_, ptr.data(), ctx(), r.ctx());
    return r;
}
bool operator==(const Polynomial& a, const Polynomial& b) {
    return a.nvars_ == b.nvars_ && fmpq_mpoly_equal(a.p_, b.p_, a.ctx());
}

TermReader::TermReader(const Polynomial& f) : A_(f.get()), zctx_(f.ctx()->zctx) {
    fmpz_init(n_);
    const fmpz* d = fmpq_denref(A_->content);
    const slong v = slong(fmpz_val2(d));
    k_ = slong(fmpz_bits(d)) == v + 1 ? v : -1;
}

TermReader::~TermReader() {
    fmpz_clear(n_);
}

void TermReader::exponents(slong i, ulong* e) const {
    fmpz_mpoly_get_term_exp_ui(e, A_->zpoly, i, zctx_);
}

const fmpz* TermReader::numerator(slong i) {
    const fmpz* z = A_->zpoly->coeffs + i;
    if (fmpz_is_one(fmpq_numref(A_->content)))
        return z;
    fmpz_mul(n_, fmpq_numref(A_->content), z);
    return n_;
}

Rational TermReader::coefficient(slong i) const {
    Rational r;
    const fmpz* z = A_->zpoly->coeffs + i;
    if (k_ < 0) {
        fmpq_mul_fmpz(r.get(), A_->content, z);
        return r;
    }
    // N / 2^k in lowest terms: the powers of two that N shares with 2^k out (no gcd).
    fmpz* p = fmpq_numref(r.get());
    fmpz* q = fmpq_denref(r.get());
    const fmpz* n = z;
    if (!fmpz_is_one(fmpq_numref(A_->content))) {
        fmpz_mul(p, fmpq_numref(A_->content), z);
        n = p;
    }
    const slong v = std::min(slong(fmpz_val2(n)), k_);
    fmpz_fdiv_q_2exp(p, n, ulong(v));
    fmpz_one(q);
    fmpz_mul_2exp(q, q, ulong(k_ - v));
    return r;
}

slong TermReader::log2_bits(slong i) {
    if (k_ >= 0) {
        // N / 2^k in lowest terms is (N / 2^v) / 2^(k - v), v = min(val2 N, k): of bits
        // bits(N) - v and k - v + 1, whatever v is.
        return slong(fmpz_bits(numerator(i))) - k_ - 1;
    }
    const Rational c = coefficient(i);
    return slong(fmpz_bits(fmpq_numref(c.get()))) - slong(fmpz_bits(fmpq_denref(c.get())));
}

// ---- parsing -------------------------------------------------------------------------------

namespace {

// Recursive-descent check of the grammar, which also rewrites numbers for FLINT:
//   expr := ['+'|'-'] term (('+'|'-') term)*     term := factor ('*' factor)*
//   factor := ('+'|'-') factor | primary ('^' integer)?
//   primary := number | var | '(' expr ')'
// A sign after an operator ("x*-2", "x - -y", "2^2*-x^3") binds to the factor after it, the
// power included: -x^2 is -(x^2), as after the leading sign of expr.
// A '/' is only allowed inside a number (p/q). FLINT's parser then builds the polynomial.
class Checker {
  public:
    Checker(const std::string& s, int nvars) : s_(s), nvars_(nvars) {}

    std::string run() {
        skip();
        if (pos_ == s_.size())
            fail("empty polynomial");
        (void)expr();
        if (pos_ != s_.size())
            fail(std::string("unexpected '") + s_[pos_] + "'");
        return out_;
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw PolynomialError(what + " at column " + std::to_string(pos_ + 1));
    }
    void skip() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])))
            ++pos_;
    }
    bool peek(char c) {
        skip();
        return pos_ < s_.size() && s_[pos_] == c;
    }
    // Each rule returns upper bounds of its degree in each variable, so that a text such as
    // ((x+y)^40)^40 or x^30*x^30 is refused, with its column, before FLINT expands it.
    using Deg = std::array<long, max_vars>;
    Deg expr() {
        if (peek('+') || peek('-')) {
            out_ += s_[pos_++];
        }
        Deg d = term();
        while (peek('+') || peek('-')) {
            out_ += s_[pos_++];
            const Deg e = term();
            for (int v = 0; v < max_vars; ++v)
                d[std::size_t(v)] = std::max(d[std::size_t(v)], e[std::size_t(v)]);
        }
        return d;
    }
    Deg term() {
        Deg d = factor();
        while (peek('*')) {
            out_ += s_[pos_++];
            const Deg e = factor();
            for (int v = 0; v < max_vars; ++v)
                d[std::size_t(v)] += e[std::size_t(v)];
            check_degree(d);
        }
        return d;
    }
    void check_degree(const Deg& d) const {
        for (int v = 0; v < max_vars; ++v)
            if (d[std::size_t(v)] > max_degree)
                fail("degree in " + std::string(1, char('x' + v)) + " larger than " +
                     std::to_string(max_degree));
    }
    Deg factor() {
        if (peek('+') || peek('-')) {
            // FLINT's parser takes no sign after an operator: write it as a product by -1.
            const bool minus = s_[pos_++] == '-';
            out_ += minus ? "(-1)*(" : "(";
            const Nest nest(*this);
            const Deg d = factor();
            out_ += ')';
            return d;
        }
        Deg d = primary();
        if (peek('^')) {
            ++pos_;
            skip();
            const std::size_t start = pos_;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])))
                ++pos_;
            std::string digits = s_.substr(start, pos_ - start);
            // "4.0" is an integer-valued number, accepted where an integer is due.
            if (pos_ < s_.size() && s_[pos_] == '.') {
                ++pos_;
                while (pos_ < s_.size() && s_[pos_] == '0')
                    ++pos_;
                if (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])))
                    fail("exponent must be a non-negative integer");
            }
            if (digits.empty())
                fail("exponent must be a non-negative integer");
            if (digits.size() > 3 || std::stoi(digits) > max_degree)
                fail("exponent larger than " + std::to_string(max_degree));
            out_ += "^" + std::to_string(std::stoi(digits));
            for (int v = 0; v < max_vars; ++v)
                d[std::size_t(v)] *= std::stoi(digits);
            check_degree(d);
        }
        return d;
    }
    Deg primary() {
        skip();
        if (pos_ == s_.size())
            fail("unexpected end of polynomial");
        const char c = s_[pos_];
        if (c == '(') {
            ++pos_;
            out_ += '(';
            const Nest nest(*this);
            const Deg d = expr();
            if (!peek(')'))
                fail("missing ')'");
            ++pos_;
            out_ += ')';
            return d;
        } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
            number();
            return Deg{0, 0, 0};
        } else if (c == 'x' || c == 'y' || c == 'z') {
            const int v = c - 'x';
            if (v >= nvars_)
                fail(std::string("variable ") + c + " is not allowed here");
            ++pos_;
            if (pos_ < s_.size() && std::isalnum(static_cast<unsigned char>(s_[pos_])))
                fail("unknown name");
            out_ += c;
            Deg d{0, 0, 0};
            d[std::size_t(v)] = 1;
            return d;
        }
        fail(std::string("unexpected '") + c + "'");
    }
    void number() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() &&
               (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.'))
            ++pos_;
        if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
            ++pos_;
            if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-'))
                ++pos_;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])))
                ++pos_;
        } else if (pos_ < s_.size() && s_[pos_] == '/') {
            ++pos_;
            while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])))
                ++pos_;
        }
        Rational q;
        const std::string text = s_.substr(start, pos_ - start);
        const std::size_t save = pos_;
        pos_ = start;
        if (!Rational::parse(text, q))
            fail("malformed number '" + text + "'");
        pos_ = save;
        if (pos_ < s_.size() &&
            (std::isalpha(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '('))
            fail("implicit multiplication is not allowed; write '*'");
        out_ += "(" + q.str() + ")";
    }

    // Parentheses and signs nest by recursion (here and in FLINT's parser): a text nested
    // deeper than max_nesting is refused, as a stack overflow would end the process.
    static constexpr int max_nesting = 256;
    struct Nest {
        explicit Nest(Checker& c) : c_(c) {
            if (++c_.depth_ > max_nesting)
                c_.fail("nested deeper than " + std::to_string(max_nesting) + " levels");
        }
        ~Nest() { --c_.depth_; }
        Nest(const Nest&) = delete;
        Nest& operator=(const Nest&) = delete;
        Checker& c_;
    };

    const std::string& s_;
    int nvars_;
    std::size_t pos_ = 0;
    int depth_ = 0;
    std::string out_;
};

} // namespace

Polynomial Polynomial::parse(const std::string& text, int nvars) {
    const std::string flint_text = Checker(text, nvars).run();
    Polynomial p(nvars);
    if (fmpq_mpoly_set_str_pretty(p.p_, flint_text.c_str(), const_cast<const char**>(var_names),
                                  p.ctx()) != 0)
        throw PolynomialError("FLINT could not parse the polynomial");
    for (int a = 0; a < nvars; ++a)
        if (p.degree(a) > max_degree)
            throw PolynomialError("degree in " + std::string(var_names[a]) + " exceeds " +
                                  std::to_string(max_degree));
    return p;
}

} // namespace algvor
