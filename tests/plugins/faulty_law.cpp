// A test plugin whose params say how it fails (tests/sim/plugin_law_test.cpp): `mode` is
// "none" (a law of its own that sends the reference's v and w, the command kind), "throw" or
// "nan" from `at_s` on, or "create" (its constructor throws).
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/laws/law_plugin.hpp"

namespace {

class Faulty {
 public:
  static constexpr twistbench::plugin::Output kOutput = twistbench::plugin::Output::kCommand;

  explicit Faulty(const nlohmann::json& params)
      : mode_(params.at("mode").get<std::string>()), at_s_(params.value("at_s", 1.0)) {
    if (mode_ == "create") throw std::runtime_error("cannot make it");
  }

  std::array<double, 2> Update(const twistbench_law_input& x) const {
    if (x.t_s >= at_s_ && mode_ == "throw") throw std::runtime_error("boom");
    if (x.t_s >= at_s_ && mode_ == "nan") return {std::nan(""), 0.0};
    return {x.reference[3], x.reference[4]};
  }

 private:
  std::string mode_;
  double at_s_;
};

}  // namespace

TWISTBENCH_LAW_PLUGIN(Faulty, "faulty")
