#pragma once
/// The paper's tracking-error model, eqs. (3)-(10).

#include <Eigen/Core>

#include "controller/types.hpp"

namespace twistbench {

/// Desired formation of the controlled point relative to the virtual robot.
struct FormationConfig {
  double Lh_d_m = 0.3;                  ///< Lh_d, desired distance
  double phi_d_rad = DegToRad(-135.0);  ///< phi_d, desired bearing

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Written;
    a.Visit(F(Lh_d_m, {.key = "Lh_d_m",
                       .unit = "m",
                       .rule = Rule::kNonNegative,
                       .doc = "Lh_d, the desired distance from the virtual robot"}));
    a.Visit(F(phi_d_rad, {.key = "phi_d_deg",
                          .unit = "deg",
                          .doc = "phi_d, the desired bearing",
                          .written = Written::kDegrees}));
  }
};

/// The error and geometry at one instant.
struct TrackingError {
  double Lx_m = 0.0;                            ///< eq. (3), world frame
  double Ly_m = 0.0;                            ///< eq. (3), world frame
  double theta_e_rad = 0.0;                     ///< theta_d - theta_r, wrapped to (-pi, pi]
  double Lh_m = 0.0;                            ///< eq. (4), distance
  double phi_rad = 0.0;                         ///< eq. (4), bearing (held when Lh is ~0), wrapped
  double gamma_rad = 0.0;                       ///< theta_d - theta_r + phi
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  ///< [Lh_e, phi_e], phi_e wrapped to (-pi, pi]
  Eigen::Vector2d A = Eigen::Vector2d::Zero();  ///< eq. (9); A(1) is +-inf-free only if Lh > 0
  Eigen::Vector2d Lh_A = Eigen::Vector2d::Zero();  ///< [A0, Lh * A1]: finite at any Lh
};

/// Evaluates eqs. (3)-(10). Holds the last bearing so that phi stays defined at Lh -> 0.
class ErrorModel {
 public:
  /// Below this distance the bearing is undefined and the last one is held, m.
  static constexpr double kMinLh_m = 1e-9;

  ErrorModel(const FormationConfig& formation, double d_m);

  /// Errors of `robot` against `reference`. Non-const: it remembers the bearing.
  TrackingError Evaluate(const Pose2& robot, const ReferenceSample& reference);

  /// B(e, t) of eq. (9); singular-free since det B = d / Lh (eq. 10). Needs Lh > 0.
  static Eigen::Matrix2d B(const TrackingError& error, double d_m);

  /// u_c = B^-1 (r) with r = u1 - ke e - A, multiplied out so that nothing divides by Lh:
  /// B^-1 = [[cos g, -Lh sin g], [sin g / d, Lh cos g / d]], fed with [r0, Lh r1].
  /// `Lh_r1` is Lh * r1, computed by the caller without a division.
  static Twist2 SolveCommand(const TrackingError& error, double d_m, double r0, double Lh_r1);

  void Reset();
  const FormationConfig& formation() const { return formation_; }
  double d_m() const { return d_m_; }

 private:
  FormationConfig formation_;
  double d_m_;
  bool has_phi_ = false;
  double last_phi_rad_ = 0.0;
};

}  // namespace twistbench
