#include "controller/control_law.hpp"

namespace twistbench {

const ControlLawInfo* FindControlLaw(std::string_view name) {
  for (const ControlLawInfo& law : ControlLaws()) {
    if (name == law.name) return &law;
  }
  return nullptr;
}

}  // namespace twistbench
