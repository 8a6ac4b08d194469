#include "controller/path_family.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

double Angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
}

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(PathFamilyTest, TurnsHaveTheirLegsAndCornersInRange) {
  PathFamily f;
  f.legs = 7;
  for (int seed = 0; seed < 50; ++seed) {
    f.path_seed = seed;
    const auto p = PathFamilyWaypoints(f);
    ASSERT_EQ(p.size(), 8u);
    EXPECT_EQ(p[0], Eigen::Vector2d::Zero());
    EXPECT_NEAR(p[1].y(), 0.0, 1e-12);  // the first leg along +x
    for (std::size_t i = 1; i < p.size(); ++i) {
      const double leg = (p[i] - p[i - 1]).norm();
      EXPECT_GE(leg, 1.5);
      EXPECT_LE(leg, 3.0);
      if (i + 1 < p.size()) {
        const double turn = std::abs(Angle(p[i] - p[i - 1], p[i + 1] - p[i]));
        EXPECT_GE(turn, 60.0 * kDeg - 1e-9);
        EXPECT_LE(turn, 150.0 * kDeg + 1e-9);
      }
    }
  }
}

TEST(PathFamilyTest, TheSeedChoosesThePathAndGivesTheSameOneAgain) {
  PathFamily f;
  f.path_seed = 3;
  const auto a = PathFamilyWaypoints(f);
  const auto b = PathFamilyWaypoints(f);
  EXPECT_EQ(a, b);
  f.path_seed = 4;
  EXPECT_NE(a, PathFamilyWaypoints(f));
  // both sides come up: the corners are not all to the left
  int left = 0, right = 0;
  for (int seed = 0; seed < 20; ++seed) {
    f.path_seed = seed;
    const auto p = PathFamilyWaypoints(f);
    (Angle(p[1] - p[0], p[2] - p[1]) > 0 ? left : right)++;
  }
  EXPECT_GT(left, 3);
  EXPECT_GT(right, 3);
}

TEST(PathFamilyTest, LaneChangesAlternateBetweenTwoLanesAtTheirHeading) {
  PathFamily f;
  f.family = PathFamilyKind::kLaneChange;
  f.legs = 5;
  f.lane_m = 0.8;
  for (int seed = 0; seed < 20; ++seed) {
    f.path_seed = seed;
    const auto p = PathFamilyWaypoints(f);
    ASSERT_EQ(p.size(), 1u + 5u + 4u);  // the start, a leg end each, a change's end between
    const double other = p[2].y();
    EXPECT_NEAR(std::abs(other), 0.8, 1e-12);
    for (std::size_t i = 1; i < p.size(); ++i) {
      const Eigen::Vector2d d = p[i] - p[i - 1];
      EXPECT_GT(d.x(), 0.0);  // always forward
      if (std::abs(d.y()) > 0.0) {
        const double heading = std::atan2(std::abs(d.y()), d.x());
        EXPECT_GE(heading, 30.0 * kDeg - 1e-9);
        EXPECT_LE(heading, 60.0 * kDeg + 1e-9);
      }
      EXPECT_TRUE(std::abs(p[i].y()) < 1e-12 || std::abs(p[i].y() - other) < 1e-12);
    }
  }
}

TEST(PathFamilyTest, AFigureEightIsTwoLoopsThroughTheStart) {
  PathFamily f;
  f.family = PathFamilyKind::kFigureEight;
  f.legs = 2;
  f.radius_m = 1.5;
  const auto p = PathFamilyWaypoints(f);
  ASSERT_EQ(p.size(), 1u + 2u * 2u * 32u);
  // every loop ends at the start, and each loop's points lie on one circle of radius 1.2 .. 1.8
  for (int loop = 0; loop < 4; ++loop) {
    const std::size_t end = static_cast<std::size_t>(32 * (loop + 1));
    EXPECT_LT(p[end].norm(), 1e-9) << loop;
    const Eigen::Vector2d mid = p[end - 16];  // opposite the start: the centre is half way
    const Eigen::Vector2d centre = 0.5 * mid;
    const double r = centre.norm();
    EXPECT_GE(r, 1.5 * 0.8 - 1e-9);
    EXPECT_LE(r, 1.5 * 1.2 + 1e-9);
    for (std::size_t k = end - 31; k <= end; ++k) EXPECT_NEAR((p[k] - centre).norm(), r, 1e-9);
    // the two loops of a lap lie on opposite sides of the start, along y
    EXPECT_GT(loop % 2 == 0 ? centre.y() : -centre.y(), 0.0);
  }
  // it leaves the start along +x
  EXPECT_GT(p[1].x(), 0.0);
  EXPECT_LT(std::abs(p[1].y()), p[1].x());
}

}  // namespace
}  // namespace twistbench
