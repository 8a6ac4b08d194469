#pragma once
/// A family of paths with sharp turns, drawn from a seed: the waypoints a `waypoints` reference
/// plans, so that a study's verdict can be over paths as well as plants. Each member of a
/// family is its `path_seed`; the same seed gives the same waypoints wherever std::sin and
/// std::cos round alike.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "controller/schema_field.hpp"

namespace twistbench {

enum class PathFamilyKind {
  kTurns,        ///< straight legs joined by corners of random side and angle
  kLaneChange,   ///< straight legs in two lanes, each change a short diagonal at `change_deg`
  kFigureEight,  ///< laps of two loops of random radius, crossing at the start
};

constexpr std::array<schema::Named<PathFamilyKind>, 3> YamlNames(PathFamilyKind) {
  return {{{"turns", PathFamilyKind::kTurns},
           {"lane_change", PathFamilyKind::kLaneChange},
           {"figure_eight", PathFamilyKind::kFigureEight}}};
}

/// `reference.path_family:` which path of which family. Every path starts at the origin heading
/// along +x (a figure-eight's loops are turned so).
struct PathFamily {
  PathFamilyKind family = PathFamilyKind::kTurns;  ///< the kind of path
  int path_seed = 0;                               ///< which path of the family
  int legs = 6;  ///< turns: legs; lane_change: legs (lane changes between them); figure_eight: laps
  std::array<double, 2> leg_m = {1.5, 3.0};  ///< a leg's length: [min, max], m, uniform
  /// turns: a corner's angle, [min, max], degrees as written (the generator turns them into
  /// radians)
  std::array<double, 2> turn_deg = {60.0, 150.0};
  std::array<double, 2> change_deg = {30.0, 60.0};  ///< lane_change: a change's heading, degrees
  double lane_m = 1.0;    ///< lane_change: the offset between the lanes, m
  double radius_m = 1.5;  ///< figure_eight: a loop's radius before its random scale (0.8 .. 1.2)

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(family, {.key = "family", .doc = "the kind of path"}));
    a.Visit(F(path_seed, {.key = "path_seed",
                          .lo = 0,
                          .hi = 1000000000,
                          .doc = "which path of the family: sweep it in a study for many paths"}));
    a.Visit(
        F(legs, {.key = "legs",
                 .lo = 1,
                 .hi = 100,
                 .doc = "`turns`, `lane_change`: the straight legs; `figure_eight`: the laps"}));
    a.Visit(
        F(leg_m, {.key = "leg_m",
                  .unit = "m",
                  .rule = Rule::kPositive,
                  .doc = "a leg's length, drawn uniformly from [min, max]; min <= max <= 1000"}));
    a.Visit(F(turn_deg,
              {.key = "turn_deg",
               .unit = "deg",
               .rule = Rule::kPositive,
               .doc = "`turns`: a corner's angle, drawn uniformly from [min, max]; max <= 179"}));
    a.Visit(
        F(change_deg, {.key = "change_deg",
                       .unit = "deg",
                       .rule = Rule::kPositive,
                       .doc = "`lane_change`: a change's heading from the lanes' direction, drawn "
                              "uniformly from [min, max]; max <= 89"}));
    a.Visit(F(lane_m, {.key = "lane_m",
                       .unit = "m",
                       .rule = Rule::kIn,
                       .lo = 0.05,
                       .hi = 100.0,
                       .doc = "`lane_change`: the offset between the two lanes"}));
    a.Visit(F(radius_m, {.key = "radius_m",
                         .unit = "m",
                         .rule = Rule::kIn,
                         .lo = 0.1,
                         .hi = 100.0,
                         .doc = "`figure_eight`: a loop's radius before its scale, drawn from "
                                "0.8 .. 1.2"}));
  }
};

/// The waypoints of the family's path `path_seed`: the corners of `turns` and `lane_change`,
/// 32 points a loop of `figure_eight`. Preconditions (the loader's): each range in order
/// (min <= max), turn_deg under 180, change_deg under 90.
std::vector<Eigen::Vector2d> PathFamilyWaypoints(const PathFamily& family);

}  // namespace twistbench
