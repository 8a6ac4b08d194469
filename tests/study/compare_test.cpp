// compare's reports for CI systems: JUnit XML and the markdown table, from a report made by hand
// (no run), whole outputs matched; the escaping they rely on; the files written and refused.
#include "sim/study/compare.hpp"

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/io/atomic_file.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// a suite with awkward names: two scenarios, smc lost on the second; a check that holds, one
// that does not (a threshold of 0.01 above 0.1), and one naming the lost run
CompareReport Report() {
  CompareReport r;
  r.suite = "a<b & \"c\"";
  r.controllers = {"stsmc", "smc"};
  r.wall_time_s = 1.5;
  CompareScenarioResult s1;
  s1.name = "../x&y.yaml";
  s1.runs = {{"stsmc", RunStatus::kOk, "", 0.25}, {"smc", RunStatus::kOk, "", 0.5}};
  s1.metrics["stsmc"]["rms_Lh_e_m"] = 0.1;
  s1.metrics["smc"]["rms_Lh_e_m"] = 0.123456789;
  s1.checks = {
      {"stsmc.rms_Lh_e_m <= smc.rms_Lh_e_m", "<=", 0.1, 0.123456789, true, {"rms_Lh_e_m"}, {}},
      {"stsmc.rms_Lh_e_m < 0.01", "<", 0.1, 0.01, false, {"rms_Lh_e_m"}, {}}};
  CompareScenarioResult s2;
  s2.name = "sub/z.yaml";
  s2.runs = {{"stsmc", RunStatus::kOk, "", 1.0},
             {"smc", RunStatus::kLost, "|Lh_e| > 1 m for 5 s", 0.125}};
  s2.metrics["stsmc"]["rms_Lh_e_m"] = 1e-5;
  s2.checks = {
      {"stsmc.rms_Lh_e_m <= smc.rms_Lh_e_m", "<=", 1e-5, NAN, false, {"rms_Lh_e_m"}, {"smc"}}};
  r.scenarios = {s1, s2};
  return r;
}

TEST(CompareReportTest, XmlEscapesMarkupQuotesAndWhatXmlCannotCarry) {
  EXPECT_EQ(XmlEscape("a < b && c > \"d\" 'e'", false),
            "a &lt; b &amp;&amp; c &gt; &quot;d&quot; &apos;e&apos;");
  // line breaks and tabs survive attribute normalisation as references; in text only CR needs one
  EXPECT_EQ(XmlEscape("1\n2\t3\r4", true), "1&#10;2&#9;3&#13;4");
  EXPECT_EQ(XmlEscape("1\n2\t3\r4", false), "1\n2\t3&#13;4");
  // XML 1.0 has no C0 controls but those three, not even as references
  EXPECT_EQ(XmlEscape(std::string("a\x01"
                                  "b\x1f"
                                  "c\0d",
                                  7),
                      false),
            "a\xEF\xBF\xBD"
            "b\xEF\xBF\xBD"
            "c\xEF\xBF\xBD"
            "d");
  // valid UTF-8 is kept; a stray, truncated, overlong or surrogate sequence is one U+FFFD a byte
  EXPECT_EQ(XmlEscape("\xCE\x94 \xE2\x89\xA4 \xF0\x9F\x98\x80", false),
            "\xCE\x94 \xE2\x89\xA4 \xF0\x9F\x98\x80");
  EXPECT_EQ(XmlEscape("\xFF"
                      "a",
                      false),
            "\xEF\xBF\xBD"
            "a");
  EXPECT_EQ(XmlEscape("a\xE2\x89", false), "a\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(XmlEscape("\xC0\xAF", false), "\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(XmlEscape("\xED\xA0\x80", false), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(XmlEscape("\xEF\xBF\xBE", false), "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // U+FFFE
}

TEST(CompareReportTest, MarkdownCellEscapesPipesMarkupAndLineBreaks) {
  EXPECT_EQ(MarkdownCell("|Lh_e| > 1 & <b>\r\nnext\nline &amp; <= 2"),
            "\\|Lh_e\\| > 1 & &lt;b> next line &amp;amp; <= 2");
  // what could open HTML is made plain, nothing else: the docs' `> 0` and `<=` stay as written
  EXPECT_EQ(MarkdownCell("</b> <!-- &#60; a<b"), "&lt;/b> &lt;!-- &amp;#60; a&lt;b");
  EXPECT_EQ(MarkdownCell("`a|b`"), "`a\\|b`");
  EXPECT_EQ(MarkdownCell("rms_Lh_e_m 0.05"), "rms_Lh_e_m 0.05");
}

TEST(CompareReportTest, VerdictFailsOnAFailingCheckOrARunNotOk) {
  CompareReport r = Report();
  EXPECT_FALSE(ComparePasses(r));
  r.scenarios[0].checks.pop_back();
  EXPECT_FALSE(ComparePasses(r));  // smc lost on the second scenario
  r.scenarios.pop_back();
  EXPECT_TRUE(ComparePasses(r));
}

// the whole JUnit XML: a testsuite per scenario, a testcase per run and per check; lost is a
// failure, a check on a lost run an error; numbers exact in the text, to 6 digits in messages
TEST(CompareReportTest, JunitXmlOfAReport) {
  EXPECT_EQ(CompareJunitXml(Report()),
            R"(<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="twistbench compare a&lt;b &amp; &quot;c&quot;" tests="7" failures="2" errors="1" time="1.500">
  <testsuite name="a&lt;b &amp; &quot;c&quot;: ../x&amp;y.yaml" tests="4" failures="1" errors="0" skipped="0" time="0.750">
    <testcase name="run stsmc" classname="a&lt;b &amp; &quot;c&quot;.x&amp;y" time="0.250"/>
    <testcase name="run smc" classname="a&lt;b &amp; &quot;c&quot;.x&amp;y" time="0.500"/>
    <testcase name="stsmc.rms_Lh_e_m &lt;= smc.rms_Lh_e_m" classname="a&lt;b &amp; &quot;c&quot;.x&amp;y" time="0.000"/>
    <testcase name="stsmc.rms_Lh_e_m &lt; 0.01" classname="a&lt;b &amp; &quot;c&quot;.x&amp;y" time="0.000">
      <failure message="0.1 &lt; 0.01 does not hold; rms_Lh_e_m: stsmc 0.1, smc 0.123457" type="check">check: stsmc.rms_Lh_e_m &lt; 0.01
scenario: ../x&amp;y.yaml
rms_Lh_e_m: stsmc 0.1, smc 0.123456789
left side: 0.1
right side (the threshold): 0.01
0.1 &lt; 0.01 does not hold
</failure>
    </testcase>
  </testsuite>
  <testsuite name="a&lt;b &amp; &quot;c&quot;: sub/z.yaml" tests="3" failures="1" errors="1" skipped="0" time="1.125">
    <testcase name="run stsmc" classname="a&lt;b &amp; &quot;c&quot;.sub.z" time="1.000"/>
    <testcase name="run smc" classname="a&lt;b &amp; &quot;c&quot;.sub.z" time="0.125">
      <failure message="smc lost: |Lh_e| &gt; 1 m for 5 s" type="lost">scenario: sub/z.yaml
smc lost: |Lh_e| &gt; 1 m for 5 s
</failure>
    </testcase>
    <testcase name="stsmc.rms_Lh_e_m &lt;= smc.rms_Lh_e_m" classname="a&lt;b &amp; &quot;c&quot;.sub.z" time="0.000">
      <error message="not evaluated: the run of smc did not end ok; rms_Lh_e_m: stsmc 1e-05, smc lost" type="run not ok">check: stsmc.rms_Lh_e_m &lt;= smc.rms_Lh_e_m
scenario: sub/z.yaml
rms_Lh_e_m: stsmc 1e-05, smc lost
left side: 1e-05
right side (the threshold): nan
not evaluated:
  smc lost (|Lh_e| &gt; 1 m for 5 s)
</error>
    </testcase>
  </testsuite>
</testsuites>
)");
  // a failed run (NaN, exception) is an error, not a failure
  CompareReport r = Report();
  r.scenarios[1].runs[1].status = RunStatus::kFailed;
  const std::string xml = CompareJunitXml(r);
  EXPECT_NE(xml.find(R"(<error message="smc failed: |Lh_e| &gt; 1 m for 5 s" type="failed">)"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find(R"(tests="7" failures="1" errors="2")"), std::string::npos) << xml;
}

// the whole markdown: per scenario the metrics side by side, then the verdict with each
// controller's value of the check's metric, the lost run's status, escaped names and reasons
TEST(CompareReportTest, MarkdownOfAReport) {
  const std::string md = CompareMarkdown(Report());
  const std::string verdict = md.substr(md.find("## Verdict"));
  EXPECT_EQ(verdict, R"(## Verdict

| check | scenario | stsmc | smc | left | right | result |
|---|---|---|---|---|---|---|
| every run ok | ../x&amp;y.yaml | ok | ok | - | - | pass |
| `stsmc.rms_Lh_e_m <= smc.rms_Lh_e_m` | ../x&amp;y.yaml | 0.1 | 0.1235 | 0.1 | 0.1235 | pass |
| `stsmc.rms_Lh_e_m < 0.01` | ../x&amp;y.yaml | 0.1 | 0.1235 | 0.1 | 0.01 | **FAIL** |
| every run ok | sub/z.yaml | ok | lost | - | - | **FAIL** (smc lost (\|Lh_e\| > 1 m for 5 s)) |
| `stsmc.rms_Lh_e_m <= smc.rms_Lh_e_m` | sub/z.yaml | 1e-05 | lost | 1e-05 | nan | **FAIL** |

Some checks FAIL.
)");
  EXPECT_EQ(md.rfind("# compare: a&lt;b & \"c\"\n\n## ../x&amp;y.yaml\n\n| metric | stsmc | "
                     "smc |\n|---|---|---|\n",
                     0),
            0u)
      << md;
  EXPECT_NE(md.find("| rms_Lh_e_m | 0.1 | 0.1235 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| max_Lh_e_m | - | - |\n"), std::string::npos) << md;  // not in the report
  EXPECT_NE(md.find("## sub/z.yaml\n\nNot ok: smc lost (\\|Lh_e\\| > 1 m for 5 s)\n\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| rms_Lh_e_m | 1e-05 | - |\n"), std::string::npos) << md;
}

class CompareFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twistbench_compare_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// the files are what the formatters give, folders above them made; one that cannot be written
// is reported by name and the other is still written
TEST_F(CompareFilesTest, WritesBothFilesAndReportsOneThatCannotBeWritten) {
  const CompareReport r = Report();
  EXPECT_TRUE(WriteCompareReportFiles(r, {dir_ / "a" / "b" / "junit.xml", dir_ / "t.md"}).empty());
  EXPECT_EQ(ReadFile(dir_ / "a" / "b" / "junit.xml"), CompareJunitXml(r));
  EXPECT_EQ(ReadFile(dir_ / "t.md"), CompareMarkdown(r));
  std::ofstream(dir_ / "file") << "x";
  const std::vector<std::string> errors =
      WriteCompareReportFiles(r, {dir_ / "file" / "junit.xml", dir_ / "u.md"});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find((dir_ / "file").string()), std::string::npos) << errors[0];
  EXPECT_EQ(ReadFile(dir_ / "u.md"), CompareMarkdown(r));
  EXPECT_TRUE(WriteCompareReportFiles(r, {}).empty());  // neither asked for
}

// what --junit and --markdown refuse before anything runs
TEST_F(CompareFilesTest, CheckWritableFileRefusesFoldersAndPathsUnderAFile) {
  std::ofstream(dir_ / "file") << "x";
  EXPECT_EQ(CheckWritableFile(""), "the file name is empty");
  EXPECT_EQ(CheckWritableFile(dir_),
            dir_.string() + " exists and is not a regular file: refusing to replace it");
  EXPECT_EQ(CheckWritableFile(dir_ / ""), (dir_ / "").string() + " names a folder, not a file");
  EXPECT_EQ(CheckWritableFile(dir_ / "."), (dir_ / ".").string() + " names a folder, not a file");
  EXPECT_EQ(CheckWritableFile(dir_ / "file" / "x.xml"),
            "cannot write " + (dir_ / "file" / "x.xml").string() + ": " + (dir_ / "file").string() +
                " is not a folder");
  EXPECT_EQ(CheckWritableFile(dir_ / "file" / "sub" / "x.xml"),
            "cannot write " + (dir_ / "file" / "sub" / "x.xml").string() + ": " +
                (dir_ / "file").string() + " is not a folder");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  EXPECT_EQ(CheckWritableFile(dir_ / "fifo"),
            (dir_ / "fifo").string() + " exists and is not a regular file: refusing to replace it");
  // an existing file is replaced; missing folders are made
  EXPECT_EQ(CheckWritableFile(dir_ / "file"), "");
  EXPECT_EQ(CheckWritableFile(dir_ / "new" / "deeper" / "x.xml"), "");
  EXPECT_FALSE(fs::exists(dir_ / "new"));     // checked, not made
  EXPECT_EQ(CheckWritableFile("x.xml"), "");  // in the current folder
  // nothing left behind by the probe
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 2u);  // file, fifo
}

}  // namespace
}  // namespace twistbench
