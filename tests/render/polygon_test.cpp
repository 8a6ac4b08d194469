#include "render/polygon.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace twistbench::render {
namespace {

double TriangleArea(const std::vector<Eigen::Vector2d>& p, const std::array<int, 3>& t) {
  const Eigen::Vector2d a = p[static_cast<std::size_t>(t[0])];
  const Eigen::Vector2d b = p[static_cast<std::size_t>(t[1])];
  const Eigen::Vector2d c = p[static_cast<std::size_t>(t[2])];
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

// an L shape: concave, 6 vertices, area 3
const std::vector<Eigen::Vector2d> kL = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

TEST(PolygonTest, TriangulatesAConcavePolygonExactly) {
  EXPECT_DOUBLE_EQ(SignedArea(kL), 3.0);
  const auto tris = TriangulatePolygon(kL);
  ASSERT_EQ(tris.size(), kL.size() - 2);
  double area = 0.0;
  for (const auto& t : tris) {
    const double a = TriangleArea(kL, t);
    EXPECT_GT(a, 0.0);  // counter-clockwise
    area += a;
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(PolygonTest, ClockwiseInputGivesCounterClockwiseTriangles) {
  const std::vector<Eigen::Vector2d> cw(kL.rbegin(), kL.rend());
  EXPECT_DOUBLE_EQ(SignedArea(cw), -3.0);
  double area = 0.0;
  for (const auto& t : TriangulatePolygon(cw)) {
    EXPECT_GT(TriangleArea(cw, t), 0.0);
    area += TriangleArea(cw, t);
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(PolygonTest, FewerThanThreeVerticesGiveNothing) {
  EXPECT_TRUE(TriangulatePolygon({}).empty());
  EXPECT_TRUE(TriangulatePolygon({{0, 0}, {1, 0}}).empty());
}

}  // namespace
}  // namespace twistbench::render
