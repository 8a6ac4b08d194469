#include <memory>

#include "controller/check.hpp"
#include "controller/excitation.hpp"
#include "controller/reference.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::unique_ptr<Reference> MakeReference(const ReferenceSpec& spec) {
  // one builder per reference type; the loader has checked their preconditions
  switch (spec.type) {
    case ReferenceType::kVelocityProfile:
      return MakeVelocityProfile(spec.initial_pose, spec.knots);
    case ReferenceType::kWaypoints:
      return PlanWaypoints(spec.waypoints_m, spec.limits);
    case ReferenceType::kCsv:
      return MakeTableReference(spec.table);
    case ReferenceType::kMultisine:
      // the signal every 10 ms, linear between: the periods sample it at the knots
      return MakeVelocityProfile({}, MultisineKnots(spec.multisine, spec.end_s, 0.01));
  }
  TB_DEMAND(false && "unknown ReferenceType");
  return nullptr;
}

}  // namespace twistbench
