#pragma once
/// Plots of a finished run: tools/plot_run.py (matplotlib) run as a child process, without a
/// shell. A missing plotting library is not an error of the run.

#include <filesystem>
#include <string>

namespace twistbench::plots {

/// What the plot script did.
struct PlotResult {
  bool ok = false;            ///< plots written into `dir`
  std::filesystem::path dir;  ///< RUN_DIR/plots
  int files = 0;              ///< PNG files in `dir` when ok
  std::string why;            ///< when not ok: e.g. "matplotlib is not available to ..."
  /// when not ok: the plots cannot be made here (no Python, no matplotlib, no script), as
  /// against a script that ran and failed (a full disk)
  bool unavailable = false;
};

/// A plot script by file name (plot_run.py, plot_study.py): in `share/twistbench/tools/` beside
/// the running binary's folder (`<prefix>/bin/twistbench` -> `<prefix>/share/twistbench/tools/`,
/// the build tree's `build/tools/twistbench` -> `build/share/twistbench/tools/`, where CMake
/// copies them). Empty, with `why`, when it is not there.
std::filesystem::path PlotScript(const std::string& name, std::string& why);

/// The interpreter: $TWISTBENCH_PLOT_PYTHON when set (tests use it), else /usr/bin/python3.
std::string PlotPython();

/// Runs `python script run_dir` (posix_spawn, no shell), its output captured. Exit 0: ok; exit
/// 3 (no matplotlib): `why` is the script's reason after its "no plots: "; any other failure:
/// `why` says how it failed, with the script's last message.
PlotResult PlotRun(const std::filesystem::path& script, const std::filesystem::path& run_dir);

}  // namespace twistbench::plots
