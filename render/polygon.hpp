#pragma once
/// Triangulation of simple polygons (the ground regions), by ear clipping.

#include <array>
#include <vector>

#include <Eigen/Core>

namespace twistbench::render {

/// Signed area of the polygon, m^2: positive when counter-clockwise.
double SignedArea(const std::vector<Eigen::Vector2d>& polygon);

/// Triangles covering the simple polygon `polygon` (either winding, no repeated closing
/// vertex), as index triples into it, each counter-clockwise. A polygon that is not simple
/// (self-intersecting) gets a best effort: the ears found, then a fan over what is left.
/// Fewer than 3 vertices give no triangles.
std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace twistbench::render
