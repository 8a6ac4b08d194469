#include "render/camera.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace twistbench::render {
namespace {

// projections are a few double operations: 1e-9 px is far above their rounding error
constexpr double kPxTol = 1e-9;

TEST(CameraTest, TopDownFramesThePolylinesWithTheMargin) {
  const std::vector<std::vector<Eigen::Vector2d>> paths = {{{0, 0}, {10, 0}}, {{10, 0}, {10, 6}}};
  const int w = 1600, h = 900;
  const Camera c = TopDownCamera(paths, 1.0, static_cast<double>(w) / h);
  EXPECT_EQ(c.projection, Camera::Projection::kOrthographic);
  // 12 m x 8 m with the margin: at 16:9 the height (8 m) decides
  EXPECT_DOUBLE_EQ(c.ortho_height_m, 8.0);
  // the centre projects to the image centre, the bottom margin's edge to the bottom row
  const Eigen::Vector2d centre = ProjectToPixel(c, w, h, {5, 3, 0});
  EXPECT_NEAR(centre.x(), 800.0, kPxTol);
  EXPECT_NEAR(centre.y(), 450.0, kPxTol);
  EXPECT_NEAR(ProjectToPixel(c, w, h, {5, -1, 0}).y(), 900.0, 1e-6);
  EXPECT_NEAR(ProjectToPixel(c, w, h, {5, 7, 0}).y(), 0.0, 1e-6);
  // x to the right, y up in the world is up in the image
  EXPECT_GT(ProjectToPixel(c, w, h, {6, 3, 0}).x(), centre.x());
  EXPECT_LT(ProjectToPixel(c, w, h, {5, 4, 0}).y(), centre.y());
  // every framed point is inside the image
  for (const auto& line : paths) {
    for (const auto& p : line) {
      const Eigen::Vector2d px = ProjectToPixel(c, w, h, {p.x(), p.y(), 0});
      EXPECT_GE(px.x(), 0.0);
      EXPECT_LE(px.x(), w);
      EXPECT_GE(px.y(), 0.0);
      EXPECT_LE(px.y(), h);
    }
  }
}

TEST(CameraTest, TopDownOfNothingFramesTenMetresAtTheOrigin) {
  const Camera c = TopDownCamera(std::vector<std::vector<Eigen::Vector2d>>{}, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(c.ortho_height_m, 10.0);
  EXPECT_TRUE(c.target_m.isApprox(Eigen::Vector3d(0, 0, 0)));
}

TEST(CameraTest, ChaseCameraSitsBehindAndAboveTheRobot) {
  const PlanarPose pose{1.0, 2.0, std::numbers::pi / 2};
  ChaseOptions o;
  const Camera c = ChaseCamera(pose, o);
  EXPECT_NEAR(c.eye_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.eye_m.y(), 2.0 - o.distance_m, 1e-12);
  EXPECT_NEAR(c.eye_m.z(), o.height_m, 1e-12);
  EXPECT_NEAR(c.target_m.y(), 2.0 + o.look_ahead_m, 1e-12);
  // the robot is on the image's vertical centre line, below its middle
  const Eigen::Vector2d px = ProjectToPixel(c, 640, 480, {1.0, 2.0, 0.0});
  EXPECT_NEAR(px.x(), 320.0, 1e-6);
  EXPECT_GT(px.y(), 240.0);
  EXPECT_LT(px.y(), 480.0);
}

TEST(CameraTest, PixelToGroundInvertsProjectToPixel) {
  const Camera c = FreeCamera({-2.0, -3.0, 2.5}, {1.0, 0.5, 0.0});
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(-1, 3, 0)}) {
    const Eigen::Vector2d px = ProjectToPixel(c, 320, 200, p);
    const auto back = PixelToGround(c, 320, 200, px);
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - p).norm(), 1e-9);
  }
  // the top row of a camera looking at the horizon sees sky
  const Camera level = FreeCamera({0, 0, 1}, {10, 0, 1});
  EXPECT_FALSE(PixelToGround(level, 320, 200, {160, 0}).has_value());
}

TEST(CameraTest, ViewMatrixPutsTheEyeAtTheOriginLookingDownMinusZ) {
  const Camera c = FreeCamera({1, 2, 3}, {4, 6, 3});
  const Eigen::Matrix4d V = ViewMatrix(c);
  EXPECT_LT((V * Eigen::Vector4d(1, 2, 3, 1) - Eigen::Vector4d(0, 0, 0, 1)).norm(), 1e-12);
  EXPECT_LT((V * Eigen::Vector4d(4, 6, 3, 1) - Eigen::Vector4d(0, 0, -5, 1)).norm(), 1e-12);
}

TEST(CameraTest, ProblemsAreNamed) {
  EXPECT_EQ(CameraProblem(FreeCamera({0, 0, 1}, {1, 0, 0})), "");
  EXPECT_EQ(CameraProblem(FreeCamera({0, 0, 1}, {0, 0, 1})), "camera: eye and target coincide");
  EXPECT_EQ(CameraProblem(FreeCamera({0, 0, 5}, {0, 0, 0})),
            "camera: up is zero or parallel to the view direction");
  Camera c = FreeCamera({0, 0, 1}, {1, 0, 0});
  c.fov_y_deg = 180.0;
  EXPECT_EQ(CameraProblem(c), "camera: fov_y_deg must be in (0, 180)");
  c = FreeCamera({0, 0, 1}, {1, 0, 0});
  c.near_m = 0.0;
  EXPECT_EQ(CameraProblem(c), "camera: need 0 < near_m < far_m");
}

}  // namespace
}  // namespace twistbench::render
