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
// - Explicit fields (point, lp, anisotropic, power, moebius, polynomial) are supported; the
//   implicit types (circle, ellipse, support, implicit) are recognised and refused with a
//   clear message until the implicit fields land.
// - Identical sites (equal exact field polynomials): the lower index owns the cell; the
//   other's index is listed in `duplicates` with its owner, for a warning on standard error.
//   Found by hashing the canonical polynomials: O(n log n).
// - Cost: a few microseconds a point site (10^5 sites in well under a second).
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace algvor {

struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

enum class SiteType { point, lp, anisotropic, power, moebius, polynomial };
const char* to_string(SiteType t);

struct Site {
    SiteType type = SiteType::point;
    /// The site's location for drawing (p of point-like sites); none for `polynomial`.
    std::optional<std::array<double, 2>> location;
    /// The distance field f(x, y), exact (2 variables).
    Polynomial field{2};
};

struct Scene {
    std::array<double, 4> domain{0, 0, 0, 0}; ///< xmin, xmax, ymin, ymax (exact doubles)
    double eps = 0;                           ///< given or L/4000
    double max_box = 0;                       ///< given or L/80
    std::vector<Site> sites;
    /// (duplicate index, owner index) for sites whose field equals an earlier site's.
    std::vector<std::pair<int, int>> duplicates;
};

/// Parses and validates; throws SceneError.
Scene parse_scene(const std::string& json_text);
/// Reads the file (as bytes) and parses it; SceneError messages then start with the file
/// name: "FILE: PLACE: what". A file that cannot be opened or read is "FILE: cannot read file".
Scene load_scene(const std::string& path);

} // namespace algvor
