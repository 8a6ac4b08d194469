#include "controller/path_family.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

namespace twistbench {

namespace {

// a stream per (family, path): mt19937_64's sequence is the standard's, and the draws are
// computed here, not by std:: distributions (whose algorithms differ between libraries)
class Draws {
 public:
  Draws(PathFamilyKind family, int path_seed)
      : rng_(0x70617468ULL * (static_cast<std::uint64_t>(family) + 1) +
             static_cast<std::uint64_t>(path_seed)) {}
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  }
  double Side() { return (rng_() >> 63) != 0 ? 1.0 : -1.0; }

 private:
  std::mt19937_64 rng_;
};

Eigen::Vector2d Heading(double theta) { return {std::cos(theta), std::sin(theta)}; }

double Rad(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

std::vector<Eigen::Vector2d> PathFamilyWaypoints(const PathFamily& f) {
  Draws draw(f.family, f.path_seed);
  std::vector<Eigen::Vector2d> points = {Eigen::Vector2d::Zero()};
  switch (f.family) {
    case PathFamilyKind::kTurns: {
      // a leg, then a corner to a random side, until the last leg
      double heading = 0.0;
      for (int i = 0; i < f.legs; ++i) {
        points.push_back(points.back() + draw.Uniform(f.leg_m[0], f.leg_m[1]) * Heading(heading));
        if (i + 1 < f.legs)
          heading += draw.Side() * Rad(draw.Uniform(f.turn_deg[0], f.turn_deg[1]));
      }
      break;
    }
    case PathFamilyKind::kLaneChange: {
      // legs along +x, alternating between lane 0 and the other lane, which is on a random side
      const double other = draw.Side() * f.lane_m;
      double y = 0.0;
      for (int i = 0; i < f.legs; ++i) {
        points.push_back(points.back() +
                         Eigen::Vector2d(draw.Uniform(f.leg_m[0], f.leg_m[1]), 0.0));
        if (i + 1 == f.legs) break;
        // the change: a diagonal at the drawn heading
        const double angle = Rad(draw.Uniform(f.change_deg[0], f.change_deg[1]));
        const double next = y == 0.0 ? other : 0.0;
        points.push_back(points.back() + Eigen::Vector2d(f.lane_m / std::tan(angle), next - y));
        y = next;
      }
      break;
    }
    case PathFamilyKind::kFigureEight: {
      // two loops tangent at the origin, each of its own radius, 32 points a loop: the first
      // counter-clockwise about (r1, 0), the second clockwise about (-r2, 0); both leave the
      // origin along -y, so the whole is turned by +90 deg to start along +x
      constexpr int kPerLoop = 32;
      const Eigen::Rotation2Dd turn(std::numbers::pi / 2.0);
      for (int lap = 0; lap < f.legs; ++lap) {
        for (const double side : {1.0, -1.0}) {
          const double r = f.radius_m * draw.Uniform(0.8, 1.2);
          const Eigen::Vector2d centre(side * r, 0.0);
          const double start = side > 0.0 ? std::numbers::pi : 0.0;
          for (int k = 1; k <= kPerLoop; ++k) {
            const double a = start + side * 2.0 * std::numbers::pi * k / kPerLoop;
            points.push_back(turn * (centre + r * Heading(a)));
          }
        }
      }
      // each loop ends at the origin, where the next begins: keep consecutive points distinct,
      // as the planner needs, should rounding ever make two equal
      std::vector<Eigen::Vector2d> distinct = {points.front()};
      for (std::size_t i = 1; i < points.size(); ++i) {
        if ((points[i] - distinct.back()).norm() > 1e-9) distinct.push_back(points[i]);
      }
      points = std::move(distinct);
      break;
    }
  }
  return points;
}

}  // namespace twistbench
