// Runs the bundled paper scenario through the installed libraries and prints its status and
// RMS formation error; exit 0 when the run is ok.
#include <cstdio>

#include "sim/loader/scenario_loader.hpp"
#include "sim/run/runner.hpp"

int main() {
  namespace tb = twistbench;
  const tb::LoadResult loaded =
      tb::LoadScenario(TWISTBENCH_DATA_DIR "/scenarios/paper_path.yaml", {"duration_s=30"});
  for (const tb::ConfigError& e : loaded.errors) std::fprintf(stderr, "%s\n", e.Format().c_str());
  if (!loaded.scenario) return 2;
  const tb::RunResult r = tb::RunScenario(*loaded.scenario);
  std::printf("status %s, %zu periods, RMS Lh_e %.4f m\n", tb::RunStatusName(r.status),
              r.rows.size(), r.metrics.channel[0].rms);
  return r.status == tb::RunStatus::kOk ? 0 : 1;
}
