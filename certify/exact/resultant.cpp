#include "certify/exact/resultant.hpp"

#include <string>

namespace algvor {

namespace {

void check_same_vars(const Polynomial& f, const Polynomial& g, const char* what) {
    if (f.nvars() != g.nvars())
        throw std::invalid_argument(std::string(what) + ": polynomials in " +
                                    std::to_string(f.nvars()) + " and " +
                                    std::to_string(g.nvars()) + " variables");
}

void check_var(const Polynomial& f, int var, const char* what) {
    if (var < 0 || var >= f.nvars())
        throw std::invalid_argument(std::string(what) + ": variable " + std::to_string(var) +
                                    " outside 0.." + std::to_string(f.nvars() - 1));
}

} // namespace

Polynomial resultant(const Polynomial& f, const Polynomial& g, int var) {
    check_same_vars(f, g, "resultant");
    check_var(f, var, "resultant");
    Polynomial r(f.nvars());
    if (!fmpq_mpoly_resultant(r.get(), f.get(), g.get(), slong(var), f.ctx()))
        throw EliminationError("resultant: FLINT could not compute the resultant");
    return r;
}

Polynomial discriminant(const Polynomial& f, int var) {
    check_var(f, var, "discriminant");
    Polynomial r(f.nvars());
    if (!fmpq_mpoly_discriminant(r.get(), f.get(), slong(var), f.ctx()))
        throw EliminationError("discriminant: FLINT could not compute the discriminant");
    return r;
}

Polynomial gcd(const Polynomial& f, const Polynomial& g) {
    check_same_vars(f, g, "gcd");
    Polynomial r(f.nvars());
    if (!fmpq_mpoly_gcd(r.get(), f.get(), g.get(), f.ctx()))
        throw EliminationError("gcd: FLINT could not compute the gcd");
    return r;
}

} // namespace algvor
