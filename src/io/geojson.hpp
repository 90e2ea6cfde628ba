// The diagram as GeoJSON (FORMATS.md, "Diagram (output), GeoJSON"), and back.
//
// Contract
// - `to_geojson` writes one FeatureCollection: first the cells in the order of
//   Diagram::cells (site order), as MultiPolygons (an empty cell has `"coordinates": []`),
//   properties kind "cell", site, area; then the edges (LineString, kind "edge", sites); then
//   the vertices (Point, kind "vertex", sites, certificate); and last the foreign member
//   "algvor" with version, domain, eps, max_box and stats (FORMATS.md's members, plus
//   bisector_boxes after graph_boxes: an extension, optional for the reader). Rings are
//   written as they are held (closed, outer counter-clockwise, holes clockwise: the
//   Diagram's contract, not re-checked).
// - Numbers are written in the shortest form that reads back to the same double
//   (std::to_chars), -0 as 0, so the text is deterministic and exact: the same Diagram gives
//   byte-identical text, except for the three values of stats.time_s, which are the last
//   numbers of the text. A non-finite number cannot be written in JSON: std::invalid_argument
//   naming the place.
// - `from_geojson` reads such a text back into a Diagram (leaves stay empty, since GeoJSON
//   does not hold them): to_geojson(from_geojson(to_geojson(d))) == to_geojson(d). Text that
//   is not JSON, or not of this shape, throws GeoJsonError "PLACE: what is wrong", PLACE
//   being "line L, column C" or a path such as "features[12].geometry.coordinates".
#pragma once

#include "src/diagram/diagram.hpp"

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace algvor {

struct GeoJsonError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string to_geojson(const Diagram& d);

/// The same text, handed to `sink` in pieces of at most about 1 MiB as it is made: for
/// diagrams too large to hold their text in memory (10^6 cells). An exception from `sink`
/// propagates; nothing is buffered after write_geojson returns.
using GeoJsonSink = std::function<void(const char* data, std::size_t size)>;
void write_geojson(const Diagram& d, const GeoJsonSink& sink);
Diagram from_geojson(const std::string& text);

} // namespace algvor
