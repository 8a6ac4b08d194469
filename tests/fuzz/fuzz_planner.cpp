// Fuzz target: the waypoint planner on whatever CheckPlannerInput() accepts, so no input the
// loader lets through reaches the planner's assertions, and every plan it makes is finite.
// The input is binary: a byte for the number of points (2 to 33), then each coordinate and the
// seven limits (v_max, a_max, w_max, a_lat_max, alpha_max, ds, leg_spacing), each a tag byte
// and its value: tag % 4 == 0 the next 8 bytes as a double (NaN, infinities, denormals), 1 a
// signed byte times 1e-4 m (points that nearly coincide), 2 infinity, else a signed 16-bit
// value over 100. Missing bytes read as zero.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "controller/reference.hpp"
#include "controller/waypoint_planner.hpp"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t Byte() { return at_ < size_ ? data_[at_++] : 0; }
  double Number() {
    const std::uint8_t tag = Byte();
    switch (tag % 4) {
      case 0: {
        std::uint8_t raw[8];
        for (std::uint8_t& b : raw) b = Byte();
        double x = 0.0;
        std::memcpy(&x, raw, sizeof x);
        return x;
      }
      case 1:
        return static_cast<std::int8_t>(Byte()) * 1e-4;
      case 2:
        return std::numeric_limits<double>::infinity();
      default: {
        const auto hi = static_cast<unsigned>(Byte());
        const auto lo = static_cast<unsigned>(Byte());
        return static_cast<std::int16_t>(static_cast<std::uint16_t>((hi << 8U) | lo)) / 100.0;
      }
    }
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::size_t n = 2 + in.Byte() % 32;
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = in.Number();
    points.emplace_back(x, in.Number());
  }
  twistbench::PlannerLimits limits;
  for (double* limit :
       {&limits.v_max_mps, &limits.a_max_mps2, &limits.w_max_radps, &limits.a_lat_max_mps2,
        &limits.alpha_max_radps2, &limits.ds_m, &limits.leg_spacing_m}) {
    *limit = in.Number();
  }
  if (twistbench::CheckPlannerInput(points, limits)) return 0;

  const twistbench::WaypointPlan plan = twistbench::ComputeWaypointPlan(points, limits);
  for (std::size_t j = 0; j < plan.t_s.size(); ++j) {
    if (!std::isfinite(plan.t_s[j]) || !std::isfinite(plan.v_mps[j]) || !plan.p_m[j].allFinite()) {
      std::abort();  // a plan the runner could not follow
    }
  }
  const auto reference = twistbench::PlanWaypoints(points, limits);
  const double end = reference->EndTime();
  for (const double t : {0.0, 0.25 * end, 0.5 * end, end}) {
    const twistbench::ReferenceSample sample = reference->Sample(t);
    if (!std::isfinite(sample.v_mps) || !std::isfinite(sample.pose.x_m)) std::abort();
  }
  return 0;
}
