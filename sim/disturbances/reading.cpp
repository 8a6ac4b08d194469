#include "sim/disturbances/reading.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace twistbench::yaml_read {
namespace {

using Kind = TreeNode::Kind;

constexpr double kMinPolygonArea_m2 = 1e-6;

// twice the signed area of triangle (a, b, c)
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// true when segments pq and rs share a point (touching included)
bool SegmentsMeet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                  const Eigen::Vector2d& s) {
  const auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
  const int d1 = sign(Cross(p, q, r));
  const int d2 = sign(Cross(p, q, s));
  const int d3 = sign(Cross(r, s, p));
  const int d4 = sign(Cross(r, s, q));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  // a collinear end point on the other segment
  const auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  return (d1 == 0 && on(p, q, r)) || (d2 == 0 && on(p, q, s)) || (d3 == 0 && on(r, s, p)) ||
         (d4 == 0 && on(r, s, q));
}

}  // namespace

void AtKey(const MapReader& map, std::string_view key, const std::string& message) {
  const TreeNode& node = map.node();
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    if (node.keys[i] != key) continue;
    map.errors().Add(node.key_sources[i], map.Path(key), message);
    return;
  }
}

void ReadDegrees(const MapReader& map, std::string_view key, double& out_rad) {
  double deg = 0.0;
  if (map.Get(key) != nullptr && ReadNumber(map, key, deg)) out_rad = DegToRad(deg);
}

void ReadWindow(const MapReader& map, const DisturbanceContext& context, bool with_duration,
                DisturbanceSpec& spec) {
  if (const TreeNode* node = map.Get("start_s")) {
    if (const auto start =
            AsNumber(map.errors(), *node, map.Path("start_s"), Bound::kNonNegative)) {
      spec.start_s = *start;
      if (context.duration_s && *start >= *context.duration_s) {
        map.errors().Add(node->source, map.Path("start_s"),
                         fmt::format("starts after the run ends at {} s (got {})",
                                     *context.duration_s, Describe(*node)));
      }
    }
  }
  if (with_duration) ReadNumber(map, "duration_s", spec.duration_s, Bound::kPositive);
}

void ReadPolygon(ErrorList& errors, const TreeNode& node, const std::string& path,
                 std::vector<Eigen::Vector2d>& out) {
  if (node.kind != Kind::kList) {
    errors.Add(node.source, path,
               fmt::format("expected a list of [x_m, y_m] points (got {})", Describe(node)));
    return;
  }
  const std::size_t n = node.children.size();
  if (n < 3) {
    errors.Add(node.source, path, fmt::format("expected at least 3 points (got {})", Items(n)));
    return;
  }
  bool points_ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const auto values = AsNumberList(errors, node.children[i], IndexPath(path, i), 2, Bound::kAny);
    if (!values) {
      points_ok = false;
      continue;
    }
    out.emplace_back((*values)[0], (*values)[1]);
  }
  if (!points_ok) return;

  // consecutive points distinct, the last and the first included
  bool distinct = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n;
    if (out[i] != out[next]) continue;
    const TreeNode& item = node.children[next];
    errors.Add(item.source, IndexPath(path, next),
               fmt::format("consecutive points must be distinct (got [{}, {}] twice)",
                           item.children[0].text, item.children[1].text));
    distinct = false;
  }
  if (!distinct) return;

  // edges that are not neighbours must not meet
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (!SegmentsMeet(out[i], out[i + 1], out[j], out[(j + 1) % n])) continue;
      errors.Add(node.source, path,
                 fmt::format("must not intersect itself (got edge {}-{} meeting edge {}-{})", i,
                             i + 1, j, (j + 1) % n));
      return;
    }
  }

  // shoelace area
  double twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = out[i];
    const Eigen::Vector2d& b = out[(i + 1) % n];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  const double area = std::abs(twice_area) / 2.0;
  if (area < kMinPolygonArea_m2) {
    errors.Add(node.source, path,
               fmt::format("region is degenerate: its area is below 1e-6 m^2 (got {} m^2)", area));
  }
}

}  // namespace twistbench::yaml_read
