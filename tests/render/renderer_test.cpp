#include "render/renderer.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/render/test_paths.hpp"

namespace twistbench::render {
namespace {

using testing::PioneerMesh;
using testing::ScratchDir;

// one renderer for the suite: a context and its compiled shaders are made once
Renderer& SharedRenderer() {
  static Renderer renderer;
  return renderer;
}

const Rgba kGround{0.9f, 0.9f, 0.9f, 1.0f};

// a scene drawn without shading: ambient light only, at full strength, so every material and
// every flat layer shows its own colour; no grid and no scale bar unless a test asks
Scene FlatScene(int w, int h) {
  Scene s;
  s.width_px = w;
  s.height_px = h;
  s.lighting.ambient = 1.0f;
  s.lighting.diffuse = 0.0f;
  s.lighting.headlight = 0.0f;
  s.lighting.specular = 0.0f;
  s.ground.colour = kGround;
  s.ground.grid_spacing_m = 0.0;
  s.ground.scale_bar = false;
  return s;
}

std::array<int, 3> Bytes(const Rgba& c) {
  auto b = [](float v) {
    return static_cast<int>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)));
  };
  return {b(c.r), b(c.g), b(c.b)};
}

// pixel colours may differ from the exact value by the 8-bit rounding of GL's colour
// arithmetic: 2 levels
constexpr int kLevels = 2;

::testing::AssertionResult PixelIs(const Image& image, const Eigen::Vector2d& px,
                                   const std::array<int, 3>& want, int tol = kLevels) {
  const int x = static_cast<int>(std::floor(px.x()));
  const int y = static_cast<int>(std::floor(px.y()));
  if (x < 0 || y < 0 || x >= image.width_px || y >= image.height_px) {
    return ::testing::AssertionFailure() << "pixel (" << x << ", " << y << ") outside the image";
  }
  const auto got = image.At(x, y);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(got[c] - want[c]) > tol) {
      return ::testing::AssertionFailure()
             << "pixel (" << x << ", " << y << ") is (" << int{got[0]} << ", " << int{got[1]}
             << ", " << int{got[2]} << "), want (" << want[0] << ", " << want[1] << ", " << want[2]
             << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

// the W point of robot-frame point (x, y, z) for a robot at `pose`
Eigen::Vector3d InWorld(const PlanarPose& pose, double x, double y, double z = 0.0) {
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  return {pose.x_m + c * x - s * y, pose.y_m + s * x + c * y, z};
}

Rgba MaterialColour(const std::string& material) {
  const MeshLoadResult m = SharedRenderer().mesh_cache().Get(PioneerMesh());
  EXPECT_TRUE(m.ok()) << m.error;
  if (!m.ok()) return {};
  for (const MeshPart& p : m.mesh->parts) {
    if (p.material == material) return p.diffuse;
  }
  ADD_FAILURE() << "no material " << material;
  return {};
}

// saves the image when TWISTBENCH_RENDER_TEST_DUMP names a folder, to look at
void Dump(const Image& image, const std::string& name) {
  if (const char* dir = std::getenv("TWISTBENCH_RENDER_TEST_DUMP")) {
    WritePng(image, std::filesystem::path(dir) / (name + ".png"));
  }
}

// whether libOSMesa is mapped into this process
bool OsmesaLoaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find("libOSMesa") != std::string::npos) return true;
  }
  return false;
}

// The GL half is a module that the first Render loads: making a renderer, and a scene it
// refuses, load nothing (ctest runs each test in a process of its own)
TEST(RendererTest, OsmesaIsLoadedOnTheFirstRenderOnly) {
  ASSERT_FALSE(OsmesaLoaded()) << "linked into the test: the renderer would load it at start-up";
  Renderer renderer;
  EXPECT_FALSE(renderer.Render(FlatScene(0, 10)).ok());
  EXPECT_FALSE(OsmesaLoaded());
  EXPECT_EQ(renderer.gl_description(), "");
  const RenderResult r = renderer.Render(FlatScene(16, 8));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(OsmesaLoaded());
  EXPECT_NE(renderer.gl_description().find("OpenGL"), std::string::npos);
}

// a module that is not there is an error that says where the renderer looked, not a crash
TEST(RendererTest, AMissingModuleIsAnErrorNamingWhereItLooked) {
  ASSERT_EQ(setenv("TWISTBENCH_RENDER_MODULE", "/nonexistent/libtwistbench_render_osmesa.so", 1),
            0);
  Renderer renderer;
  const RenderResult r = renderer.Render(FlatScene(16, 8));
  unsetenv("TWISTBENCH_RENDER_MODULE");
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("render: cannot load the OSMesa renderer"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("/nonexistent/libtwistbench_render_osmesa.so"), std::string::npos)
      << r.error;
  EXPECT_TRUE(r.image.rgba.empty());
}

TEST(RendererTest, ImageHasTheRequestedSizeAndIsNotBlank) {
  Scene s;  // the defaults: shaded, grid, scale bar
  s.width_px = 200;
  s.height_px = 120;
  s.robots.push_back({PlanarPose{0.0, 0.0, 0.3}, PioneerMesh()});
  s.polylines.push_back({{{-2, 0}, {2, 0}}, {0.0f, 0.0f, 1.0f, 1.0f}, 2.0f, false});
  s.camera = ChaseCamera(s.robots[0].pose);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "default_chase");
  EXPECT_EQ(r.image.width_px, 200);
  EXPECT_EQ(r.image.height_px, 120);
  EXPECT_EQ(r.image.rgba.size(), 4u * 200 * 120);
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < r.image.rgba.size(); i += 4) {
    colours.insert(std::uint32_t{r.image.rgba[i]} << 16 | std::uint32_t{r.image.rgba[i + 1]} << 8 |
                   r.image.rgba[i + 2]);
  }
  EXPECT_GT(colours.size(), 50u);
  EXPECT_EQ(r.antialiasing, "msaa 4x");  // llvmpipe offers 4 samples
}

// a top-down picture of a robot at (2, 1): its top plate covers the projected pose, the
// ground shows just beyond its footprint (0.210 m ahead, 0.301 m behind, 0.1905 m to each side)
void CheckRobotFromAbove(double theta_rad) {
  const PlanarPose pose{2.0, 1.0, theta_rad};
  Scene s = FlatScene(320, 240);
  s.robots.push_back({pose, PioneerMesh()});
  s.camera = TopDownCamera(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 2)), 0.5,
                           320.0 / 240.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "robot_from_above_" + std::to_string(static_cast<int>(theta_rad * 100)));
  auto px = [&](const Eigen::Vector3d& p) { return ProjectToPixel(s.camera, 320, 240, p); };
  const auto plate = Bytes(MaterialColour("top_plate"));
  const auto ground = Bytes(kGround);
  // at 64 px/m, 0.06 m from an edge is about 4 px: clear of its anti-aliased pixels
  const Eigen::Vector2d centre = px({pose.x_m, pose.y_m, 0});
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      EXPECT_TRUE(PixelIs(r.image, centre + Eigen::Vector2d(dx, dy), plate));
    }
  }
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, -0.24, 0.0)), plate));
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, -0.15, 0.13)), plate));
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, 0.27, 0.0)), ground));     // ahead
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, -0.36, 0.0)), ground));    // behind
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, -0.05, 0.25)), ground));   // left
  EXPECT_TRUE(PixelIs(r.image, px(InWorld(pose, -0.05, -0.25)), ground));  // right
  EXPECT_TRUE(PixelIs(r.image, px({0.2, 0.2, 0}), ground));
  EXPECT_TRUE(PixelIs(r.image, px({3.8, 1.8, 0}), ground));
}

TEST(RendererTest, RobotAppearsWhereItsPoseProjects) { CheckRobotFromAbove(0.0); }

TEST(RendererTest, RobotTurnsWithItsHeading) {
  CheckRobotFromAbove(std::numbers::pi / 2);
  CheckRobotFromAbove(-2.5);
}

TEST(RendererTest, PolylineColoursThePixelsAlongItsProjection) {
  Scene s = FlatScene(320, 240);
  s.polylines.push_back({{{0, 0}, {5, 0}}, {1.0f, 0.0f, 0.0f, 1.0f}, 3.0f, false});
  s.camera = TopDownCamera({s.polylines[0].points_m}, 0.5, 320.0 / 240.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "polyline");
  auto px = [&](double x, double y) { return ProjectToPixel(s.camera, 320, 240, {x, y, 0}); };
  for (double x = 0.1; x < 5.0; x += 0.2) {
    EXPECT_TRUE(PixelIs(r.image, px(x, 0.0), {255, 0, 0})) << "x = " << x;
    EXPECT_TRUE(PixelIs(r.image, px(x, 0.2), Bytes(kGround))) << "x = " << x;
    EXPECT_TRUE(PixelIs(r.image, px(x, -0.2), Bytes(kGround))) << "x = " << x;
  }
  EXPECT_TRUE(PixelIs(r.image, px(-0.3, 0.0), Bytes(kGround)));
  EXPECT_TRUE(PixelIs(r.image, px(5.3, 0.0), Bytes(kGround)));
}

TEST(RendererTest, RegionsObstaclesAndArrowsAppearInTheirColours) {
  Scene s = FlatScene(320, 240);
  s.regions.push_back({{{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}, {0.2f, 0.8f, 0.2f, 1.0f}});
  s.obstacles.push_back({{3.0, 1.0}, {0.4, 0.4, 0.4}, 0.3, {0.1f, 0.2f, 0.9f, 1.0f}});
  s.arrows.push_back({{0.5, 1.8, 0.1}, {1.0, 0.0, 0.0}, 0.8, 0.03, {1.0f, 0.5f, 0.0f, 1.0f}});
  s.camera = TopDownCamera(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 2)), 0.5,
                           320.0 / 240.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "regions_obstacles_arrows");
  auto px = [&](double x, double y, double z = 0.0) {
    return ProjectToPixel(s.camera, 320, 240, {x, y, z});
  };
  EXPECT_TRUE(PixelIs(r.image, px(1.0, 1.0), {51, 204, 51}));
  EXPECT_TRUE(PixelIs(r.image, px(3.0, 1.0, 0.4), {26, 51, 230}));
  EXPECT_TRUE(PixelIs(r.image, px(0.8, 1.8, 0.13), {255, 128, 0}));
  EXPECT_TRUE(PixelIs(r.image, px(2.2, 0.3), Bytes(kGround)));
}

TEST(RendererTest, GhostBlendsItsTintedColoursOverTheGround) {
  const PlanarPose pose{1.0, 1.0, 0.0};
  Scene s = FlatScene(160, 120);
  RobotInstance ghost{pose, PioneerMesh()};
  ghost.ghost = true;
  s.robots.push_back(ghost);
  s.camera = TopDownCamera(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 2)), 0.2,
                           160.0 / 120.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  // only the front surface blends: opacity * tinted plate + (1 - opacity) * ground
  const Rgba plate = MaterialColour("top_plate");
  const float w = ghost.ghost_tint_weight, a = ghost.ghost_opacity;
  auto blend = [&](float p, float t, float g) { return a * ((1 - w) * p + w * t) + (1 - a) * g; };
  const Rgba want{blend(plate.r, ghost.ghost_tint.r, kGround.r),
                  blend(plate.g, ghost.ghost_tint.g, kGround.g),
                  blend(plate.b, ghost.ghost_tint.b, kGround.b), 1.0f};
  EXPECT_TRUE(PixelIs(r.image, ProjectToPixel(s.camera, 160, 120, InWorld(pose, -0.2, 0.0)),
                      Bytes(want), 3));
}

TEST(RendererTest, ChaseCameraShowsTheRobotBelowTheImageCentre) {
  const PlanarPose pose{1.0, -1.0, 0.4};
  Scene s = FlatScene(160, 120);
  s.robots.push_back({pose, PioneerMesh()});
  s.camera = ChaseCamera(pose);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "chase");
  // the rear of the top plate (z = com_height + body_height / 2 = 0.2685 m)
  const Eigen::Vector2d top = ProjectToPixel(s.camera, 160, 120, InWorld(pose, -0.2, 0.0, 0.2685));
  EXPECT_NEAR(top.x(), 80.0, 1.0);
  EXPECT_GT(top.y(), 60.0);
  EXPECT_TRUE(PixelIs(r.image, top, Bytes(MaterialColour("top_plate"))));
  EXPECT_TRUE(PixelIs(r.image, {5.0, 115.0}, Bytes(kGround)));
}

TEST(RendererTest, GridLinesLieOnWholeMetres) {
  Scene s = FlatScene(320, 240);
  s.ground.grid_spacing_m = 1.0;
  s.ground.major_every = 5;
  s.ground.grid_colour = {0.0f, 0.0f, 0.0f, 1.0f};
  s.ground.major_grid_colour = {0.0f, 0.0f, 0.0f, 1.0f};
  s.antialiasing.mode = Antialiasing::Mode::kNone;  // a 1 px line, unsmoothed
  s.camera = TopDownCamera(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 2)), 0.5,
                           320.0 / 240.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.antialiasing, "none");
  auto px = [&](double x, double y) { return ProjectToPixel(s.camera, 320, 240, {x, y, 0}); };
  // somewhere within a pixel of x = 2 m the line is black; half-way between lines, ground
  const Eigen::Vector2d at = px(2.0, 0.5);
  bool black = false;
  for (int dx = -1; dx <= 1; ++dx) {
    black = black || PixelIs(r.image, at + Eigen::Vector2d(dx, 0), {0, 0, 0}, 0);
  }
  EXPECT_TRUE(black);
  EXPECT_TRUE(PixelIs(r.image, px(2.5, 0.5), Bytes(kGround)));
}

TEST(RendererTest, ScaleBarSitsAtTheLowerLeft) {
  Scene s = FlatScene(320, 240);
  s.ground.scale_bar = true;
  s.ground.scale_bar_colour = {0.0f, 0.0f, 0.0f, 1.0f};
  s.camera = TopDownCamera(Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 2)), 0.5,
                           320.0 / 240.0);
  const RenderResult r = SharedRenderer().Render(s);
  ASSERT_TRUE(r.ok()) << r.error;
  Dump(r.image, "scale_bar");
  // its first (dark) segment starts at 4 % of the width, 5 % above the bottom, 5 px thick
  EXPECT_TRUE(PixelIs(r.image, {0.04 * 320 + 3, 0.95 * 240 - 2.5}, {0, 0, 0}));
  // the label above it has dark strokes
  int dark = 0;
  for (int y = 170; y < 226; ++y) {
    for (int x = 0; x < 120; ++x) dark += r.image.At(x, y)[0] < 100 ? 1 : 0;
  }
  EXPECT_GT(dark, 10);
}

TEST(RendererTest, SupersamplingLooksLikeMultisampling) {
  Scene s = FlatScene(160, 120);
  s.polylines.push_back({{{0, 0}, {3, 2}, {4, 0}}, {0.0f, 0.0f, 1.0f, 1.0f}, 2.0f, false});
  s.robots.push_back({PlanarPose{2.0, 1.0, 0.5}, PioneerMesh()});
  s.camera = TopDownCameraForScene(s, 0.3);
  const RenderResult ms = SharedRenderer().Render(s);
  s.antialiasing.mode = Antialiasing::Mode::kSupersample;
  const RenderResult ss = SharedRenderer().Render(s);
  ASSERT_TRUE(ms.ok()) << ms.error;
  ASSERT_TRUE(ss.ok()) << ss.error;
  EXPECT_EQ(ms.antialiasing, "msaa 4x");
  EXPECT_EQ(ss.antialiasing, "supersample 2x");
  ASSERT_EQ(ms.image.rgba.size(), ss.image.rgba.size());
  // the two sample patterns differ at edges only: on average under 2 levels per channel
  double diff = 0.0;
  for (std::size_t i = 0; i < ms.image.rgba.size(); ++i) {
    diff += std::abs(int{ms.image.rgba[i]} - int{ss.image.rgba[i]});
  }
  EXPECT_LT(diff / static_cast<double>(ms.image.rgba.size()), 2.0);
}

TEST(RendererTest, MissingMeshGivesAClearError) {
  Scene s = FlatScene(64, 48);
  const std::string path = (ScratchDir() / "no_robot.obj").string();
  s.robots.push_back({PlanarPose{}, path});
  const RenderResult r = SharedRenderer().Render(s);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, "render: mesh " + path + ": no such file");
  EXPECT_TRUE(r.image.empty());
}

TEST(RendererTest, CorruptMeshGivesAClearError) {
  Scene s = FlatScene(64, 48);
  const std::string path = (ScratchDir() / "corrupt.obj").string();
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nf 1 2 99\n";
  s.robots.push_back({PlanarPose{}, path});
  const RenderResult r = SharedRenderer().Render(s);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("render: mesh " + path + ": assimp cannot read it: ", 0), 0u) << r.error;
}

TEST(RendererTest, BadInputIsReported) {
  Scene s = FlatScene(0, 48);
  EXPECT_EQ(SharedRenderer().Render(s).error, "render: image size 0x48 outside [1, 8192]");
  s = FlatScene(64, 48);
  s.camera = FreeCamera({1, 1, 1}, {1, 1, 1});
  EXPECT_EQ(SharedRenderer().Render(s).error, "render: camera: eye and target coincide");
  s = FlatScene(64, 48);
  s.robots.push_back({});
  EXPECT_EQ(SharedRenderer().Render(s).error, "render: robot 0 has no mesh file");
}

TEST(RendererTest, PngFileRoundTrips) {
  Scene s = FlatScene(96, 64);
  s.robots.push_back({PlanarPose{0.0, 0.0, 1.0}, PioneerMesh()});
  s.camera = TopDownCameraForScene(s, 0.2);
  const auto path = ScratchDir() / "snapshot.png";
  const RenderResult r = SharedRenderer().RenderToPng(s, path);
  ASSERT_TRUE(r.ok()) << r.error;
  const PngReadResult back = ReadPng(path);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.image.width_px, 96);
  EXPECT_EQ(back.image.height_px, 64);
  for (std::size_t i = 0; i < r.image.rgba.size(); i += 4) {
    ASSERT_EQ(back.image.rgba[i], r.image.rgba[i]);
    ASSERT_EQ(back.image.rgba[i + 1], r.image.rgba[i + 1]);
    ASSERT_EQ(back.image.rgba[i + 2], r.image.rgba[i + 2]);
  }
  // a folder that does not exist: the error names the file
  const RenderResult bad = SharedRenderer().RenderToPng(s, path.parent_path() / "no" / "x.png");
  EXPECT_EQ(bad.error.rfind("png " + (path.parent_path() / "no" / "x.png").string(), 0), 0u)
      << bad.error;
}

TEST(RendererTest, MeshesAreLoadedOnce) {
  Renderer renderer;
  Scene s = FlatScene(32, 24);
  s.robots.push_back({PlanarPose{}, PioneerMesh()});
  s.robots.push_back({PlanarPose{1.0, 0.0, 0.0}, PioneerMesh()});
  ASSERT_TRUE(renderer.Render(s).ok());
  ASSERT_TRUE(renderer.Render(s).ok());
  EXPECT_EQ(renderer.mesh_cache().size(), 1u);
  EXPECT_NE(renderer.gl_description().find("OpenGL"), std::string::npos);
}

}  // namespace
}  // namespace twistbench::render
