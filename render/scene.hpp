#pragma once
/// Plain scene data for the off-screen renderer: what to draw, in the world frame W (x east,
/// y north, z up, metres, the ground is z = 0). No simulator types: the caller copies poses,
/// paths, regions and mesh paths in.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/camera.hpp"
#include "render/types.hpp"

namespace twistbench::render {

/// A path drawn on the ground (desired path, true trail, odometry trail, ...).
struct Polyline {
  std::vector<Eigen::Vector2d> points_m;  ///< vertices in W's xy, in order
  Rgba colour{0.0f, 0.0f, 0.0f, 1.0f};
  float width_px = 2.0f;  ///< line width in output pixels
  bool dashed = false;    ///< draw dashes (e.g. the odometry trail)
};

/// A robot drawn from a mesh file (OBJ, glTF, ... anything assimp reads) in its robot frame
/// R: x forward, y left, z up, origin at the axle centre on the floor, metres.
struct RobotInstance {
  PlanarPose pose;
  std::string mesh_path;        ///< e.g. models/pioneer3dx.obj; loaded once per path (cached)
  bool ghost = false;           ///< draw translucent (the virtual robot q_d)
  float ghost_opacity = 0.35f;  ///< opacity of a ghost, in (0, 1]
  Rgba ghost_tint{0.3f, 0.55f, 1.0f, 1.0f};  ///< colour a ghost's materials are mixed with
  float ghost_tint_weight = 0.6f;            ///< 0: the materials' own colours, 1: the tint only
};

/// A flat polygon on the ground (a friction patch, a slope's footprint, ...). Any simple
/// polygon, either winding; drawn under the paths.
struct Region {
  std::vector<Eigen::Vector2d> polygon_m;  ///< vertices in W's xy
  Rgba colour{0.9f, 0.75f, 0.3f, 0.6f};    ///< alpha < 1 lets the grid show through
};

/// A box standing on the ground.
struct Obstacle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< centre of the footprint in W
  Eigen::Vector3d size_m{0.5, 0.5, 0.5};               ///< extent along its own x, y and z
  double yaw_rad = 0.0;                                ///< rotation of its x from W's x
  Rgba colour{0.55f, 0.55f, 0.6f, 1.0f};
};

/// An arrow, e.g. a push on the robot: it starts at `origin_m` and points along `direction`.
struct Arrow {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();    ///< tail, in W
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< any length > 0; normalised
  double length_m = 0.5;                                 ///< tail to tip
  double shaft_radius_m = 0.015;
  Rgba colour{1.0f, 0.5f, 0.0f, 1.0f};
};

/// The ground plane with its metric grid and scale bar.
struct Ground {
  bool visible = true;
  Rgba colour{0.93f, 0.93f, 0.91f, 1.0f};
  /// half the side of the square of ground drawn around the scene's content; 0: automatic
  /// (the content's bounds, the camera target and eye, plus 10 m)
  double half_extent_m = 0.0;
  double grid_spacing_m = 1.0;  ///< minor grid lines every this many metres (0: no grid)
  int major_every = 5;          ///< every N-th line is a major line
  Rgba grid_colour{0.72f, 0.72f, 0.70f, 1.0f};
  Rgba major_grid_colour{0.55f, 0.55f, 0.53f, 1.0f};
  bool scale_bar = true;            ///< draw a scale bar with its length written beside it
  double scale_bar_length_m = 0.0;  ///< 0: a round length of about a sixth of the view
  Rgba scale_bar_colour{0.1f, 0.1f, 0.1f, 1.0f};
};

/// A directional light, a headlight at the camera and ambient light; they act on the meshes,
/// obstacles and arrows. The ground and what lies on it (regions, grid, paths, scale bar) are
/// drawn unlit, in their own colours. Ambient 1 with the rest 0 draws every material in its
/// own diffuse colour.
struct Lighting {
  Eigen::Vector3d towards_light{-0.4, -0.3, 1.0};  ///< direction from the scene to the light, W
  float ambient = 0.42f;                           ///< ambient intensity
  float diffuse = 0.55f;                           ///< directional light intensity
  float headlight = 0.3f;  ///< intensity of a light shining along the view direction
  float specular = 0.2f;   ///< specular intensity of the directional light (0: matte)
};

/// How edges are smoothed.
struct Antialiasing {
  enum class Mode {
    kAuto,         ///< multisampling if the GL offers `samples`, else supersampling
    kMultisample,  ///< multisampled framebuffer (fails if the GL cannot)
    kSupersample,  ///< render ceil(sqrt(samples)) times larger and average down
    kNone,
  };
  Mode mode = Mode::kAuto;
  int samples = 4;  ///< samples per pixel, >= 1
};

/// Everything one image shows.
struct Scene {
  int width_px = 1280;
  int height_px = 720;
  Camera camera;
  Lighting lighting;
  Antialiasing antialiasing;
  Rgba background{0.80f, 0.86f, 0.92f, 1.0f};  ///< behind the ground (the sky)
  Ground ground;
  std::vector<Region> regions;      ///< drawn on the ground, in order
  std::vector<Polyline> polylines;  ///< drawn over the regions, in order (later on top)
  std::vector<Obstacle> obstacles;
  std::vector<RobotInstance> robots;  ///< opaque ones first, then the ghosts
  std::vector<Arrow> arrows;
};

/// Axis-aligned bounds in W's xy of the scene's content (polylines, regions, obstacles, robots,
/// arrows); empty if there is none.
Eigen::AlignedBox2d ContentBounds(const Scene& scene);

/// The top-down orthographic camera that frames the scene's content with `margin_m` around it
/// (a 10 m square at the origin when the scene is empty), for the scene's image size.
Camera TopDownCameraForScene(const Scene& scene, double margin_m = 0.5);

}  // namespace twistbench::render
