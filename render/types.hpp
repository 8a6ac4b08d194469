#pragma once
/// Small value types shared by the renderer's headers.

namespace twistbench::render {

/// RGBA colour as written to the image (sRGB, no gamma applied), each channel in [0, 1].
struct Rgba {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;  ///< opacity (1: opaque)
};

/// Pose of a robot on the ground: the robot frame R's origin (axle centre on the floor) and
/// heading in W.
struct PlanarPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;  ///< heading, counter-clockwise from W's x
};

}  // namespace twistbench::render
