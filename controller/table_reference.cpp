#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <memory>
#include <utility>
#include <vector>

#include "controller/check.hpp"
#include "controller/reference.hpp"

namespace twistbench {
namespace {

class TableReference final : public Reference {
 public:
  explicit TableReference(std::vector<ReferenceSample> rows) : rows_(std::move(rows)) {}

  ReferenceSample Sample(double t_s) const override {
    TB_DEMAND(!std::isnan(t_s));
    // outside the table the virtual robot stands still at the nearest row
    if (t_s < rows_.front().t_s || t_s > rows_.back().t_s) {
      ReferenceSample held = (t_s < rows_.front().t_s) ? rows_.front() : rows_.back();
      held.t_s = t_s;
      held.pose.theta_rad = WrapAngle(held.pose.theta_rad);
      held.v_mps = 0.0;
      held.w_radps = 0.0;
      return held;
    }

    // the row at or before t_s and the one after it
    const auto it =
        std::upper_bound(rows_.begin(), rows_.end(), t_s,
                         [](double value, const ReferenceSample& row) { return value < row.t_s; });
    const ReferenceSample& a = *std::prev(it);
    if (it == rows_.end()) {
      ReferenceSample last = a;
      last.pose.theta_rad = WrapAngle(last.pose.theta_rad);
      return last;
    }
    const ReferenceSample& b = *it;

    // linear in time, the heading along the shorter arc
    const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
    ReferenceSample sample;
    sample.t_s = t_s;
    sample.pose.x_m = a.pose.x_m + f * (b.pose.x_m - a.pose.x_m);
    sample.pose.y_m = a.pose.y_m + f * (b.pose.y_m - a.pose.y_m);
    sample.pose.theta_rad =
        WrapAngle(a.pose.theta_rad + f * WrapAngle(b.pose.theta_rad - a.pose.theta_rad));
    sample.v_mps = a.v_mps + f * (b.v_mps - a.v_mps);
    sample.w_radps = a.w_radps + f * (b.w_radps - a.w_radps);
    return sample;
  }

  double EndTime() const override { return rows_.back().t_s; }

 private:
  std::vector<ReferenceSample> rows_;  // times strictly increasing
};

}  // namespace

std::unique_ptr<Reference> MakeTableReference(std::vector<ReferenceSample> rows) {
  TB_DEMAND(!rows.empty());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ReferenceSample& r = rows[i];
    TB_DEMAND(std::isfinite(r.t_s) && std::isfinite(r.pose.x_m) && std::isfinite(r.pose.y_m) &&
              std::isfinite(r.pose.theta_rad) && std::isfinite(r.v_mps) &&
              std::isfinite(r.w_radps));
    if (i + 1 < rows.size()) TB_DEMAND(rows[i + 1].t_s > r.t_s);
  }
  return std::make_unique<TableReference>(std::move(rows));
}

}  // namespace twistbench
