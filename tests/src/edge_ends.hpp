// For tests: whether an edge's end q lies on the domain's boundary (within tol) or is a
// vertex of the diagram holding both of the edge's sites (exactly the same point). Every
// open edge of a diagram must end so.
#pragma once

#include "src/diagram/diagram.hpp"

#include <algorithm>
#include <cmath>

namespace algvor::test {

inline bool edge_end_ok(const Diagram& d, const Edge& e, const Point2& q, double tol = 0) {
    const auto& D = d.domain;
    if (std::fabs(q[0] - D[0]) <= tol || std::fabs(q[0] - D[1]) <= tol ||
        std::fabs(q[1] - D[2]) <= tol || std::fabs(q[1] - D[3]) <= tol)
        return true;
    return std::any_of(d.vertices.begin(), d.vertices.end(), [&](const Vertex& v) {
        return v.p == q && std::count(v.sites.begin(), v.sites.end(), e.sites[0]) == 1 &&
               std::count(v.sites.begin(), v.sites.end(), e.sites[1]) == 1;
    });
}

} // namespace algvor::test
