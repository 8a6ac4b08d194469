// tools/plot_run.py run as the CLI runs it: /usr/bin/python3 with Debian's matplotlib
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "render/image.hpp"
#include "tests/render/test_paths.hpp"

namespace twistbench::render {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

constexpr const char* kPython = "/usr/bin/python3";

const std::vector<std::string> kFigures = {"trajectory.png",   "error_Lh.png",   "error_phi.png",
                                           "velocity_v.png",   "velocity_w.png", "sliding_s.png",
                                           "sliding_sigma.png"};

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// runs the script with `args`; its exit code, and its stderr in *err
int RunPlot(const std::string& python, const std::string& args, const std::filesystem::path& dir,
            std::string* err) {
  const std::filesystem::path err_file = dir / "stderr.txt";
  const std::string cmd = python + " " + Quote(SourcePath("tools/plot_run.py")) + " " + args +
                          " >/dev/null 2>" + Quote(err_file.string());
  const int status = std::system(cmd.c_str());
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  *err = text.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool HaveMatplotlib() {
  static const bool have =
      std::system((std::string(kPython) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0;
  return have;
}

// a run folder holding the small log.csv fixture (76 rows of the Bullet paper run)
std::filesystem::path MakeRun(const std::filesystem::path& parent, const std::string& name) {
  const std::filesystem::path run = parent / name;
  std::filesystem::create_directories(run);
  std::filesystem::copy_file(SourcePath("tests/data/plot_run/log.csv"), run / "log.csv");
  return run;
}

void ExpectPngs(const std::filesystem::path& dir, const std::string& prefix) {
  for (const std::string& name : kFigures) {
    const std::filesystem::path p = dir / (prefix + name);
    ASSERT_TRUE(std::filesystem::exists(p)) << p;
    EXPECT_GT(std::filesystem::file_size(p), 5000u) << p;
    const PngReadResult png = ReadPng(p);
    EXPECT_TRUE(png.ok()) << png.error;
    EXPECT_GT(png.image.width_px, 300) << p;
  }
  // nothing else (no temporary files) was left behind
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, kFigures.size());
}

TEST(PlotRunTest, WritesTheFiguresOfARunIntoItsPlotsFolder) {
  if (!HaveMatplotlib()) GTEST_SKIP() << kPython << " has no matplotlib";
  const auto dir = ScratchDir();
  const auto run = MakeRun(dir, "run");
  std::string err;
  ASSERT_EQ(RunPlot(kPython, Quote(run.string()), dir, &err), 0) << err;
  ExpectPngs(run / "plots", "");
}

TEST(PlotRunTest, OverlaysTwoRuns) {
  if (!HaveMatplotlib()) GTEST_SKIP() << kPython << " has no matplotlib";
  const auto dir = ScratchDir();
  const auto a = MakeRun(dir, "stsmc");
  const auto b = MakeRun(dir, "smc");
  const auto out = dir / "overlay";
  std::string err;
  ASSERT_EQ(RunPlot(kPython,
                    "--overlay " + Quote(a.string()) + " " + Quote(b.string()) +
                        " --labels STSMC SMC --out " + Quote(out.string()),
                    dir, &err),
            0)
      << err;
  ExpectPngs(out, "overlay_");
}

TEST(PlotRunTest, BadInputExitsWithTwo) {
  const auto dir = ScratchDir();
  std::string err;
  EXPECT_EQ(RunPlot(kPython, Quote((dir / "nothing").string()), dir, &err), 2);
  EXPECT_NE(err.find((dir / "nothing" / "log.csv").string()), std::string::npos) << err;
  // a log without the controller's columns
  std::filesystem::create_directories(dir / "short");
  std::ofstream(dir / "short" / "log.csv") << "t_s,x_m,y_m\n0,0,0\n";
  EXPECT_EQ(RunPlot(kPython, Quote((dir / "short").string()), dir, &err), 2);
  EXPECT_NE(err.find("missing columns xd_m, yd_m"), std::string::npos) << err;
  // --overlay without --out
  EXPECT_EQ(RunPlot(kPython, "--overlay a b", dir, &err), 2);
}

TEST(PlotRunTest, WithoutMatplotlibExitsWithThreeAndSaysWhy) {
  // -S: no site packages, so no matplotlib, the way a Python without it behaves
  const auto dir = ScratchDir();
  const auto run = MakeRun(dir, "run");
  std::string err;
  EXPECT_EQ(RunPlot(std::string(kPython) + " -S", Quote(run.string()), dir, &err), 3);
  EXPECT_NE(err.find("no plots: matplotlib is not available"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(run / "plots"));
}

}  // namespace
}  // namespace twistbench::render
