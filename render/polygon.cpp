#include "render/polygon.hpp"

#include <cmath>

namespace twistbench::render {

namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// p inside or on the counter-clockwise triangle abc
bool InTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const Eigen::Vector2d& c) {
  return Cross(a, b, p) >= 0.0 && Cross(b, c, p) >= 0.0 && Cross(c, a, p) >= 0.0;
}

}  // namespace

double SignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  double twice = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<std::array<int, 3>> out;
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return out;
  // work on a counter-clockwise list of the remaining vertices
  std::vector<int> left(static_cast<std::size_t>(n));
  const bool ccw = SignedArea(polygon) >= 0.0;
  for (int i = 0; i < n; ++i) left[static_cast<std::size_t>(i)] = ccw ? i : n - 1 - i;
  auto P = [&](int k) -> const Eigen::Vector2d& {
    return polygon[static_cast<std::size_t>(left[static_cast<std::size_t>(k)])];
  };
  // clip one ear per pass; a pass without an ear means the polygon is not simple
  while (left.size() > 3) {
    const int m = static_cast<int>(left.size());
    bool clipped = false;
    for (int k = 0; k < m && !clipped; ++k) {
      const int ia = (k + m - 1) % m;
      const int ic = (k + 1) % m;
      const Eigen::Vector2d& a = P(ia);
      const Eigen::Vector2d& b = P(k);
      const Eigen::Vector2d& c = P(ic);
      if (Cross(a, b, c) <= 0.0) continue;  // reflex or degenerate corner
      bool empty = true;
      for (int j = 0; j < m && empty; ++j) {
        if (j == ia || j == k || j == ic) continue;
        const Eigen::Vector2d& p = P(j);
        // vertices shared with the ear (repeated points) do not block it
        if (p == a || p == b || p == c) continue;
        if (InTriangle(p, a, b, c)) empty = false;
      }
      if (!empty) continue;
      out.push_back({left[static_cast<std::size_t>(ia)], left[static_cast<std::size_t>(k)],
                     left[static_cast<std::size_t>(ic)]});
      left.erase(left.begin() + k);
      clipped = true;
    }
    if (!clipped) break;
  }
  // the last triangle, or a fan over what no ear could take
  for (std::size_t k = 1; k + 1 < left.size(); ++k) {
    const Eigen::Vector2d& a = polygon[static_cast<std::size_t>(left[0])];
    const Eigen::Vector2d& b = polygon[static_cast<std::size_t>(left[k])];
    const Eigen::Vector2d& c = polygon[static_cast<std::size_t>(left[k + 1])];
    const double turn = Cross(a, b, c);
    if (turn > 0.0) out.push_back({left[0], left[k], left[k + 1]});
    if (turn < 0.0) out.push_back({left[0], left[k + 1], left[k]});
  }
  return out;
}

}  // namespace twistbench::render
