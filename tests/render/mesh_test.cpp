#include "render/mesh.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/render/test_paths.hpp"

namespace twistbench::render {
namespace {

using testing::PioneerMesh;
using testing::ScratchDir;
using testing::SourcePath;

// the flat `key: number` pairs of models/pioneer3dx.yaml (comments dropped)
std::map<std::string, double> ReadModel() {
  std::ifstream in(SourcePath("models/pioneer3dx.yaml"));
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    const auto colon = line.find(':');
    if (colon == std::string::npos || line.empty() || line[0] == ' ') continue;
    std::istringstream value(line.substr(colon + 1));
    double v = 0.0;
    if (value >> v) values[line.substr(0, colon)] = v;
  }
  return values;
}

// the generator writes 6 decimals: 1e-5 m covers that rounding and the float storage
constexpr double kTol = 1e-5;

void ExpectBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& min,
               const Eigen::Vector3d& max, const char* what) {
  ASSERT_FALSE(box.isEmpty()) << what;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(box.min()[i], min[i], kTol) << what << " min along axis " << i;
    EXPECT_NEAR(box.max()[i], max[i], kTol) << what << " max along axis " << i;
  }
}

// the mesh agrees with the model and with the Bullet collision shapes of bullet_robot.cpp:
// the chassis box (0.210 m ahead of the axle, com_height_m its centre), the drive wheels at
// +-track/2 with the wheel radius and the tyre width, the caster touching the floor at
// swivel + trail behind the axle
TEST(MeshTest, PioneerMeshHasTheModelsDimensions) {
  const auto m = ReadModel();
  ASSERT_EQ(m.count("body_length_m"), 1u);
  const MeshLoadResult r = LoadMesh(PioneerMesh());
  ASSERT_TRUE(r.ok()) << r.error;
  const Mesh& mesh = *r.mesh;
  EXPECT_EQ(mesh.NodeNames(),
            (std::vector<std::string>{"chassis", "wheel_right", "wheel_left", "caster"}));

  const double front = 0.210;
  const double rear = m.at("body_length_m") - front;
  const double half_width = 0.5 * m.at("body_width_m");
  const double z0 = m.at("com_height_m") - 0.5 * m.at("body_height_m");
  const double z1 = m.at("com_height_m") + 0.5 * m.at("body_height_m");
  ExpectBox(mesh.NodeBounds("chassis"), {-rear, -half_width, z0}, {front, half_width, z1},
            "chassis");

  const double r_w = m.at("wheel_radius_m");
  const double half_track = 0.5 * m.at("track_m");
  const double half_tyre = 0.5 * m.at("wheel_width_m");
  ExpectBox(mesh.NodeBounds("wheel_right"), {-r_w, -half_track - half_tyre, 0.0},
            {r_w, -half_track + half_tyre, 2 * r_w}, "wheel_right");
  ExpectBox(mesh.NodeBounds("wheel_left"), {-r_w, half_track - half_tyre, 0.0},
            {r_w, half_track + half_tyre, 2 * r_w}, "wheel_left");

  // the caster's wheel is the only part of it that reaches the floor and its ends in x
  const double rc = m.at("caster_wheel_radius_m");
  const double x_contact = -(m.at("caster_swivel_behind_axle_m") + m.at("caster_trail_m"));
  const Eigen::AlignedBox3d caster = mesh.NodeBounds("caster");
  ASSERT_FALSE(caster.isEmpty());
  EXPECT_NEAR(caster.min().z(), 0.0, kTol);
  EXPECT_NEAR(caster.min().x(), x_contact - rc, kTol);
  EXPECT_LE(caster.max().z(), z1);

  // the whole robot: the chassis's footprint and height, standing on the floor
  ExpectBox(mesh.bounds, {-rear, -half_width, 0.0}, {front, half_width, z1}, "robot");

  // every part has a named material with a colour, and unit normals
  for (const MeshPart& p : mesh.parts) {
    EXPECT_FALSE(p.material.empty()) << p.node;
    EXPECT_EQ(p.positions.size(), p.normals.size());
    EXPECT_EQ(p.positions.size() % 9, 0u);
    for (std::size_t i = 0; i < p.normals.size(); i += 3) {
      const double n = Eigen::Vector3d(p.normals[i], p.normals[i + 1], p.normals[i + 2]).norm();
      ASSERT_NEAR(n, 1.0, 1e-5) << p.node << " " << p.material;
    }
  }
  EXPECT_GT(mesh.triangle_count(), 1000u);
}

TEST(MeshTest, MissingFileGivesAClearError) {
  const std::string path = (ScratchDir() / "no_such_robot.obj").string();
  const MeshLoadResult r = LoadMesh(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error, "mesh " + path + ": no such file");
}

TEST(MeshTest, MalformedFileGivesAssimpsMessage) {
  // a face that points at vertices the file does not have
  const std::string path = (ScratchDir() / "broken.obj").string();
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nf 1 2 99\n";
  const MeshLoadResult r = LoadMesh(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("mesh " + path + ": assimp cannot read it: ", 0), 0u) << r.error;
  EXPECT_GT(r.error.size(), ("mesh " + path + ": assimp cannot read it: ").size()) << r.error;
}

TEST(MeshTest, GarbageFileGivesAClearError) {
  // bytes no importer recognises, under an extension assimp does not know either
  const std::string path = (ScratchDir() / "robot.mesh3").string();
  std::ofstream(path, std::ios::binary) << std::string("\x01\x02\x03 not a mesh \xff\xfe", 17);
  const MeshLoadResult r = LoadMesh(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("mesh " + path + ": ", 0), 0u) << r.error;
}

TEST(MeshTest, EmptyFileGivesAClearError) {
  const std::string path = (ScratchDir() / "empty.obj").string();
  std::ofstream(path) << "# nothing here\n";
  const MeshLoadResult r = LoadMesh(path);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("mesh " + path + ": ", 0), 0u) << r.error;
}

TEST(MeshCacheTest, LoadsEachFileOnce) {
  MeshCache cache;
  const MeshLoadResult a = cache.Get(PioneerMesh());
  const MeshLoadResult b = cache.Get(PioneerMesh());
  ASSERT_TRUE(a.ok()) << a.error;
  EXPECT_EQ(a.mesh.get(), b.mesh.get());
  EXPECT_EQ(cache.size(), 1u);
  // failures are not kept
  EXPECT_FALSE(cache.Get("/nonexistent/robot.obj").ok());
  EXPECT_EQ(cache.size(), 1u);
  cache.Clear();
  EXPECT_EQ(cache.size(), 0u);
}

}  // namespace
}  // namespace twistbench::render
