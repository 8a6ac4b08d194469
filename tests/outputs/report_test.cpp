// `twistbench report`'s page (sim/outputs/report.cpp), made from folders the tests write:
// what a reader must find on it, what must be escaped, and the folders it refuses.
#include "sim/outputs/report.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/study/compare.hpp"

namespace twistbench::report {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// a scratch folder of the test's own, empty
fs::path Scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("twistbench_report_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// a whole PNG as the page checks it: the signature, an IHDR chunk (a 1 x 1 image) first and the
// IEND chunk last; embedded as is (the page does not decode images)
const std::string kPng =
    std::string("\x89PNG\r\n\x1a\n", 8) +
    std::string("\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\x02\0\0\0\x90\x77\x53\xde", 25) +
    std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12);

TEST(ReportTest, Base64MatchesRfc4648) {
  // RFC 4648 section 10
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(ReportTest, RunPageHasStatusMetricsImagesAndTheScenarioEscaped) {
  const fs::path dir = Scratch("run");
  Write(dir / "metrics.json", R"({"scenario": "demo", "controller": "stsmc", "status": "lost",
    "reason": "|Lh_e| > 0.9 m for 5 s", "seed": 3, "period_s": 0.1, "periods": 1234567,
    "metrics": {"rms_Lh_e_m": 0.0123456, "last_exit_s2_s": null},
    "feedback_view": {"rms_Lh_e_m": 0.02},
    "disturbances": [{"index": 0, "type": "force", "start_s": 30, "end_s": 30.2,
                      "zero_magnitude": false, "active_periods": 2}]})");
  Write(dir / "scenario.yaml", "name: demo\n# <script>alert(1)</script> & more\n");
  Write(dir / "plots" / "error_Lh.png", kPng);
  Write(dir / "plots" / "notes.png", "not an image");
  Write(dir / "plots" / "cut.png", kPng.substr(0, kPng.size() - 5));  // a write cut short
  Write(dir / "plots" / ".error_phi.png.tmp.png", kPng);              // a plot script's temporary
  Write(dir / "snapshots" / "t000.0s_top.png", kPng);

  FolderKind kind = FolderKind::kStudy;
  int images = -1;
  std::string error;
  const std::string html = ReportHtml(dir, kind, images, error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(kind, FolderKind::kRun);
  EXPECT_EQ(images, 2);  // the two whole PNG files; notes.png and cut.png are named, not shown
  EXPECT_EQ(Count(html, "<img src=\"data:image/png;base64," + Base64(kPng) + "\""), 2u);
  EXPECT_NE(html.find("notes.png: not a whole PNG file; not shown"), std::string::npos);
  EXPECT_NE(html.find("cut.png: not a whole PNG file; not shown"), std::string::npos);
  EXPECT_EQ(html.find(".error_phi"), std::string::npos);
  EXPECT_NE(html.find("<code>seed</code> 3"), std::string::npos);
  EXPECT_NE(html.find("<code>periods</code> 1234567"), std::string::npos);  // every digit
  EXPECT_NE(html.find("<span class=\"bad\">lost</span> (|Lh_e| &gt; 0.9 m for 5 s)"),
            std::string::npos);
  // a metric row: name, 4 significant digits, the feedback view, the unit and the definition
  EXPECT_NE(html.find("<td><code>rms_Lh_e_m</code></td><td>0.01235</td><td>0.02</td>"
                      "<td class=\"text\">m</td><td class=\"doc\"><code>sqrt(mean(Lh_e^2))</code>"),
            std::string::npos);
  EXPECT_NE(html.find("<td><code>last_exit_s2_s</code></td><td>&ndash;</td>"), std::string::npos);
  EXPECT_NE(html.find("<code>force</code>"), std::string::npos);
  // the scenario's text is text, never markup
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("# &lt;script&gt;alert(1)&lt;/script&gt; &amp; more"), std::string::npos);
  // one page, no script, no outside resource
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_NE(html.find("<meta name=\"viewport\""), std::string::npos);
}

TEST(ReportTest, StudyPageTabulatesEachPointAndListsTheFailedRunsWithTheirReasons) {
  const fs::path dir = Scratch("study");
  Write(dir / "summary.json", R"({"study": "radius", "runs": 4, "failed": 1, "groups": [
    {"controller": "stsmc", "point": {}, "runs": 2, "success_rate": 0.5,
     "metrics": {"rms_Lh_e_m": {"n": 1, "mean": 0.5, "std": 0, "median": 0.5, "p95": 0.5, "max": 0.5}}},
    {"controller": "stsmc", "point": {"k": "1"}, "runs": 1, "success_rate": 1.0,
     "metrics": {"rms_Lh_e_m": {"n": 1, "mean": 0.5, "std": 0, "median": 0.5, "p95": 0.5, "max": 0.5}}},
    {"controller": "stsmc", "point": {"k": "2"}, "runs": 1, "success_rate": 0.0,
     "metrics": {"rms_Lh_e_m": {"n": 0}}},
    {"controller": "smc", "point": {}, "runs": 2, "success_rate": 1.0,
     "metrics": {"rms_Lh_e_m": {"n": 2, "mean": 0.25, "std": 0.01, "median": 0.25, "p95": 0.26, "max": 0.26}}}
  ]})");
  Write(dir / "results.csv",
        "run_id,base,controller,sample,k,seed,status,reason,rms_Lh_e_m\n"
        "0,b.yaml,stsmc,0,1,11,ok,,0.5\n"
        "1,b.yaml,stsmc,0,2,12,diverged,\"|e| grew past 1e3, at 4.2 s\",nan\n"
        "2,b.yaml,smc,0,1,11,ok,,0.24\n"
        "3,b.yaml,smc,0,2,12,ok,,0.26\n");
  FolderKind kind = FolderKind::kRun;
  int images = -1;
  std::string error;
  const std::string html = ReportHtml(dir, kind, images, error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(kind, FolderKind::kStudy);
  EXPECT_EQ(images, 0);
  EXPECT_NE(html.find("No plots in this folder"), std::string::npos);
  // the success table: a column for the sweep key and one per controller; a point a controller
  // lacks is an empty cell
  EXPECT_NE(
      html.find("<th><code>k</code></th><th><code>stsmc</code></th><th><code>smc</code></th>"),
      std::string::npos);
  EXPECT_NE(html.find("<tr><td>2</td><td><span class=\"bad\">0 %</span> (1)</td><td></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>0.25 &plusmn; 0.01<br><small>0.25 / 0.26 / 0.26</small></td>"),
            std::string::npos);
  // the failed run, with its point, seed, status and the reason quoted in results.csv
  EXPECT_NE(html.find("<td>1</td><td class=\"text\"><code>stsmc</code></td><td class=\"text\">"
                      "<code>k</code> = 2</td><td>0</td><td>12</td><td class=\"text\"><span "
                      "class=\"bad\">diverged</span></td><td class=\"text\">|e| grew past 1e3, at "
                      "4.2 s</td>"),
            std::string::npos);
  EXPECT_NE(html.find("1 run did not end ok"), std::string::npos);
}

TEST(ReportTest, ComparePageShowsTheVerdictChecksAndMetricsFromCompareJson) {
  CompareReport report;
  report.suite = "ci";
  report.controllers = {"stsmc", "smc"};
  CompareScenarioResult s;
  s.name = "paper_path.yaml";
  s.runs = {{"stsmc", RunStatus::kOk, "", 1.5}, {"smc", RunStatus::kLost, "lost it", 1.0}};
  s.metrics["stsmc"]["rms_Lh_e_m"] = 0.0168;
  CompareCheckResult c;
  c.text = "stsmc.rms_Lh_e_m <= 0.5 * smc.rms_Lh_e_m";
  c.op = "<=";
  c.lhs = 0.0168;
  c.rhs = std::nan("");
  c.pass = false;
  s.checks.push_back(c);
  report.scenarios.push_back(s);

  const fs::path dir = Scratch("compare");
  Write(dir / "compare.json", CompareJson(report));
  FolderKind kind = FolderKind::kRun;
  int images = -1;
  std::string error;
  const std::string html = ReportHtml(dir, kind, images, error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(kind, FolderKind::kCompare);
  EXPECT_NE(html.find("Verdict: <span class=\"bad\">FAIL</span>"), std::string::npos);
  EXPECT_NE(html.find("<span class=\"bad\">lost</span> (lost it)"), std::string::npos);
  EXPECT_NE(html.find("<tr><td><code>stsmc.rms_Lh_e_m &lt;= 0.5 * smc.rms_Lh_e_m</code></td>"
                      "<td>0.0168</td><td>&ndash;</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td><code>rms_Lh_e_m</code></td><td>0.0168</td><td>&ndash;</td>"),
            std::string::npos);
}

TEST(ReportTest, TunePageShowsTheBestTheHistoryAndWhetherItFinished) {
  const fs::path dir = Scratch("tune");
  Write(dir / "fingerprint.txt", "tune t\n");
  Write(dir / "history.csv",
        "evaluation,phase,controller.ke[0],runs,not_ok,feasible,objective,violation,penalized\n"
        "0,crs2,1.25,4,0,1,0.25,0,0.25\n"
        "1,crs2,2.5,4,1,0,0.5,0,2000000\n"
        "2,bobyqa,1.75,4,0,1,0.125,0,0.125\n");
  FolderKind kind = FolderKind::kRun;
  int images = -1;
  std::string error;
  std::string html = ReportHtml(dir, kind, images, error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(kind, FolderKind::kTune);
  EXPECT_NE(html.find("3 evaluations, 2 feasible"), std::string::npos);
  EXPECT_NE(html.find("not finished"), std::string::npos);
  EXPECT_NE(html.find("So far: evaluation 2, objective 0.125."), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"ok\"><td>2</td><td>bobyqa</td><td>1.75</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"bad\"><td>1</td>"), std::string::npos);  // infeasible
  Write(dir / "best.yaml",
        "# twistbench tune t\nname: gains\noverrides:\n  - \"controller.ke[0]=1.75\"\n");
  html = ReportHtml(dir, kind, images, error);
  ASSERT_EQ(error, "");
  EXPECT_NE(html.find("<h1>Tune gains</h1>"), std::string::npos);
  EXPECT_NE(html.find("&quot;controller.ke[0]=1.75&quot;"), std::string::npos);
  EXPECT_NE(html.find("finished</span>"), std::string::npos);
}

TEST(ReportTest, RefusesFoldersAndFilesItCannotMakeAPageOf) {
  FolderKind kind;
  int images = 0;
  std::string error;
  const fs::path none = Scratch("none");
  EXPECT_EQ(ReportHtml(none / "missing", kind, images, error), "");
  EXPECT_NE(error.find("missing: no such folder"), std::string::npos) << error;

  EXPECT_EQ(ReportHtml(none, kind, images, error), "");
  EXPECT_NE(error.find("not a run, study, comparison or tune folder"), std::string::npos) << error;

  // malformed JSON: the file, line and column of the token that is not JSON (`ok`)
  const fs::path bad = Scratch("bad_json");
  Write(bad / "metrics.json", "{\n  \"scenario\": \"x\",\n  \"status\": ok\n}\n");
  EXPECT_EQ(ReportHtml(bad, kind, images, error), "");
  EXPECT_NE(error.find((bad / "metrics.json").string() + ":3:13: not valid JSON"),
            std::string::npos)
      << error;

  // a key missing or of the wrong type: named, with its path
  const fs::path missing = Scratch("missing_key");
  Write(missing / "summary.json", R"({"study": "s", "runs": 1, "failed": 0,
                                      "groups": [{"controller": 3}]})");
  EXPECT_EQ(ReportHtml(missing, kind, images, error), "");
  EXPECT_NE(error.find("summary.json: groups[0].controller: expected a string"), std::string::npos)
      << error;

  // points that do not share the sweep keys: refused, not mislabelled or read past their end
  const fs::path points = Scratch("points");
  Write(points / "summary.json", R"({"study": "s", "runs": 2, "failed": 0, "groups": [
    {"controller": "stsmc", "point": {"a": "1"}, "runs": 1, "success_rate": 1, "metrics": {}},
    {"controller": "stsmc", "point": {"b": "2"}, "runs": 1, "success_rate": 1, "metrics": {}}]})");
  Write(points / "results.csv", "run_id,base,controller,sample,a,seed,status,reason\n");
  EXPECT_EQ(ReportHtml(points, kind, images, error), "");
  EXPECT_NE(error.find("summary.json: groups[1].point.a: missing"), std::string::npos) << error;

  // WriteReport: bad input, and nothing written
  const ReportResult r = WriteReport(bad);
  EXPECT_TRUE(r.bad_input);
  EXPECT_FALSE(fs::exists(bad / "report.html"));
}

TEST(ReportTest, WriteReportWritesTheFileItNames) {
  const fs::path dir = Scratch("write");
  Write(dir / "compare.json", CompareJson(CompareReport{"s", {"a", "b"}, {}, {}, 0.0}));
  const ReportResult r = WriteReport(dir, dir / "out" / "page.html");
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.kind, FolderKind::kCompare);
  std::ifstream in(dir / "out" / "page.html");
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "<!DOCTYPE html>");
}

}  // namespace
}  // namespace twistbench::report
