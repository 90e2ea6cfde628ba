// Scenes (FORMATS.md, "Scene (input), JSON"): parsing and validation.
//
// Contract
// - `parse_scene` reads the JSON text of a scene, checks every rule of FORMATS.md, and
//   returns the validated scene with each site's distance field as an exact polynomial.
//   Numbers are JSON numbers (taken as the double they parse to, exactly) or strings holding
//   exact rationals ("1/3", "0.1"); every number must lie within the range of doubles.
//   `domain`, `eps`, `max_box` and `location` are doubles: a rational string there is
//   rounded to the nearest double (and the domain checked after rounding). Nothing is
//   computed before the whole scene is valid.
// - Strict: unknown members (of a site or of the top level), a member given twice, and
//   containers nested deeper than 16 levels are refused, as is a NUL byte anywhere.
// - Errors throw `SceneError` whose what() starts with the place, then says what is wrong:
//   "PLACE: what" ("line 3, column 14: ..." for malformed JSON, columns counting UTF-8 code
//   points; "sites[2]: unknown member 'q'"; "sites[3].f: unexpected 'q' at column 7") or, for
//   a value that breaks a rule, "PLACE is ..." as in FORMATS.md ("sites[3].M is not positive
//   definite", "domain is empty (...)"). The command line prefixes "algvor: error: FILE: ".
//   An empty file is "line 1, column 1: empty file (no JSON value)"; a file that stops early
//   is "line L, column C: unexpected end of file (the scene is truncated)".
// - Explicit fields (point, lp, anisotropic, power, moebius, polynomial) get their exact
//   polynomial in `field`. Implicit fields (circle, ellipse, support, implicit) get, in
//   `implicit`, their exact g(x, y, z) (certify/exact/implicitize.hpp derives it for circles,
//   ellipses and support curves) and their defining numbers; their `field` stays zero.
//   Validation: circle r >= 0; ellipse a >= b > 0; support: an odd number (1 to 17) of
//   Fourier coefficients whose h + h'' > 0 is proved exactly (Sturm's theorem on its rational
//   form, certify/exact/implicitize.hpp `trig_positive`), not sampled; implicit: g parses in
//   x, y, z, has positive degree in z, and its coefficient of the highest power of z is a
//   nonzero constant (so that a root bound holds over the whole plane).
// - An ellipse's `angle` (default 0) is taken modulo pi and realised as an exact rational
//   rotation: cosine (1 - t^2) / (1 + t^2), sine 2t / (1 + t^2), t the double nearest to
//   tan(angle / 2). It differs from the angle given by about 1e-16 radians; every later
//   computation (implicit equation, values) uses that same rotation.
// - Overlapping implicit sites (intersecting or nested circles and ellipses) are accepted:
//   the signed distances are defined everywhere, and a site inside another site's curve has
//   the smaller distance only where its own curve is nearer (a nested circle may have an
//   empty cell).
// - Identical sites (equal exact field polynomials): the lower index owns the cell; the
//   other's index is listed in `duplicates` with its owner, for a warning on standard error.
//   Found by hashing the canonical polynomials: O(n log n). Sites whose fields differ at
//   all, however little (0.1 beside "0.1"), are two sites with two cells: the subdivision
//   separates them (src/subdivision/subdivision.hpp, nearly coincident sites).
// - Cost: a few microseconds a point site (10^5 sites in well under a second).
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace algvor {

struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class SiteType {
    point,
    lp,
    anisotropic,
    power,
    moebius,
    polynomial,
    circle,
    ellipse,
    support,
    implicit
};
const char* to_string(SiteType t);
/// circle, ellipse, support and implicit: a distance given implicitly by g(x, y, z) = 0.
bool is_implicit(SiteType t);

/// What an implicit site is made of (the numbers exactly as the scene gives them).
struct ImplicitSite {
    Polynomial g{3};               ///< g(x, y, z): the distance at q is one of its roots in z
    Rational cx, cy;               ///< centre (circle, ellipse, support)
    Rational r;                    ///< circle: radius
    Rational a, b;                 ///< ellipse: semi-axes, a >= b > 0
    Rational rc{1}, rs{0};         ///< ellipse: the exact rational rotation (rc^2 + rs^2 = 1)
    std::vector<Rational> fourier; ///< support: f0, f1, f2, ... (odd count)
};

struct Site {
    SiteType type = SiteType::point;
    /// The site's location for drawing (p of point-like sites, c of circles, ellipses and
    /// support curves); none for `polynomial` and `implicit`.
    std::optional<std::array<double, 2>> location;
    /// The distance field f(x, y), exact (2 variables); zero for implicit sites.
    Polynomial field{2};
    /// The implicit description, for implicit sites only (shared: sites are copied).
    std::shared_ptr<const ImplicitSite> implicit;
};

struct Scene {
    std::array<double, 4> domain{0, 0, 0, 0}; ///< xmin, xmax, ymin, ymax (exact doubles)
    double eps = 0;                           ///< given or L/4000
    bool eps_given = false;                   ///< eps was in the scene
    double max_box = 0;                       ///< given or L/80
    std::vector<Site> sites;
    /// (duplicate index, owner index) for sites whose field equals an earlier site's.
    std::vector<std::pair<int, int>> duplicates;
};

/// Whether any site of the scene is implicit.
bool has_implicit_sites(const Scene& scene);

/// Refuses (SceneError "WHAT E is below the resolution ...") an eps below what midpoint
/// splits in doubles can reach on the domain: 2^-48 of its largest |coordinate|.
void check_eps(const std::array<double, 4>& domain, double eps, const std::string& what);

/// Refuses (SceneError "domain: its x range [lo, hi] is too narrow ...") a domain with a side
/// narrower than 2^-18 of its largest |coordinate| on that axis: the fields' differences
/// across it drown in the rounding of their values (5 points on [1, 1.000001]^2 ran out of
/// memory; see scene.cpp for the measurements behind 2^-18). `algvor diagram` computes such a
/// domain relative to its nearer end (domain_origin, translated_scene), where it never
/// refuses: it stays for callers of compute_diagram in absolute coordinates.
void check_domain_offset(const std::array<double, 4>& domain);

/// Refuses (SceneError "PLACE: what") a scene whose diagram the double computations cannot
/// carry: a field too large on the domain (overflow: internal errors) or varying too little
/// across it (underflow: wrong cells, or no end), a domain far narrower than its distance
/// from 0 (check_domain_offset), or eps below the resolution (check_eps;
/// `eps_flag`, the command line's --eps, replaces the scene's).
/// `algvor diagram` calls it after parse_scene, which accepts such scenes (their exact
/// fields are well defined, and `verify` works in Arb), on the scene moved by domain_origin
/// (then with check_eps on the scene's own domain too: the output's coordinates are its).
void check_double_range(const Scene& scene, std::optional<double> eps_flag = std::nullopt);

/// The origin that `algvor diagram` computes in (FORMATS.md's coordinates are unchanged: the
/// output is moved back): per axis, the domain's end nearer to 0 where the domain's range on
/// that axis lies at least its own width away from 0 (0 < lo, hi <= 2 lo: o = lo; hi < 0,
/// lo >= 2 hi: o = hi), else 0. Then lo - o and hi - o are exact doubles (Sterbenz's lemma),
/// so the translated domain is the same set of points, and its largest |coordinate| is its
/// width: the fields' values there are rounded to about (L + their sites' spread)^2 2^-52
/// instead of M^2 2^-52 (M the largest |coordinate|), which is what made sites 1e-6 apart
/// near y = 1e6 unresolvable (off2.json: no end) though each side of the domain passed
/// check_domain_offset. {0, 0} for a domain that holds 0 or lies near it (the usual case:
/// nothing moves).
std::array<double, 2> domain_origin(const std::array<double, 4>& domain);

/// The scene in coordinates relative to `origin` (q' = q - origin), exactly: every site's
/// exact polynomial (f, or an implicit site's g) composed with x -> x + ox, y -> y + oy over
/// Q; circle, ellipse and support centres moved exactly (c - o, rational); the domain moved
/// (exact for domain_origin's choice: checked, std::invalid_argument otherwise); `location`
/// (drawing and ordering only) rounded to the nearest double. eps, max_box, duplicates kept
/// (a translation changes no difference of fields).
Scene translated_scene(const Scene& scene, const std::array<double, 2>& origin);

/// Parses and validates; throws SceneError.
Scene parse_scene(const std::string& json_text);
/// Reads the file (as bytes) and parses it; SceneError messages then start with the file
/// name: "FILE: PLACE: what". A file that cannot be opened or read is "FILE: cannot read file".
Scene load_scene(const std::string& path);

} // namespace algvor
