// Random scenes (FORMATS.md, "algvor random"), for tests, examples and the experiments.
//
// Contract
// - `random_scene_json(type, n, seed, domain)` returns the JSON text of a scene of n sites of
//   the given type in `domain` ([xmin, xmax, ymin, ymax]), without eps or max_box (the
//   defaults apply). The distributions are documented in src/scene/RANDOM.md.
// - Deterministic: the same arguments give the same text, byte for byte, on every platform
//   with IEEE doubles. Randomness is std::mt19937_64 (whose sequence the standard fixes)
//   mapped to numbers by this file's own code: no std::uniform_real_distribution and no
//   libm transcendental (their results differ between standard libraries).
// - Every number is printed with %.17g, so that the scene's doubles are exactly the ones drawn.
// - The text is a valid scene (parse_scene accepts it); one site per line.
// - Types: point, lp4, lp8, anisotropic, power, moebius, circle, ellipse, mixed; any other
//   type, n < 1 or an empty or non-finite domain throw std::invalid_argument.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace algvor {

std::string random_scene_json(const std::string& type, long n, std::uint64_t seed,
                              std::array<double, 4> domain);

/// The types random_scene_json accepts (point, lp4, lp8, anisotropic, power, moebius, circle,
/// ellipse, mixed).
const std::vector<std::string>& random_scene_types();

} // namespace algvor
