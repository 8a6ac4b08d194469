// sim/io: the one CSV reader and the all-or-nothing outputs (a file, a folder of files).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sim/io/atomic_file.hpp"
#include "sim/io/csv.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;

TEST(CsvTest, SplitsFieldsWithTheirColumnsAndUnquotes) {
  const std::vector<csv::Field> f = csv::SplitLine("a,\"b,c\",,\"say \"\"hi\"\"\", d");
  ASSERT_EQ(f.size(), 5u);
  EXPECT_EQ(f[0].text, "a");
  EXPECT_EQ(f[0].column, 1);
  EXPECT_EQ(f[1].text, "b,c");
  EXPECT_EQ(f[1].column, 3);
  EXPECT_EQ(f[2].text, "");
  EXPECT_EQ(f[2].column, 9);
  EXPECT_EQ(f[3].text, "say \"hi\"");
  EXPECT_EQ(f[3].column, 10);
  EXPECT_EQ(f[4].text, " d");  // blanks are the caller's to trim
  EXPECT_EQ(f[4].column, 23);
  EXPECT_EQ(csv::SplitLineTexts(""), std::vector<std::string>{""});
  EXPECT_EQ(csv::SplitLineTexts(","), (std::vector<std::string>{"", ""}));
}

TEST(CsvTest, QuoteRoundTripsThroughSplit) {
  for (const std::string text : {"plain", "a,b", "q\"uote", "", "line\nbreak", "cr\r"}) {
    const std::string line = csv::Quote(text) + "," + csv::Quote(text);
    EXPECT_EQ(csv::SplitLineTexts(line), (std::vector<std::string>{text, text})) << line;
  }
  EXPECT_EQ(csv::Quote("plain"), "plain");
  EXPECT_EQ(csv::Quote("a,b"), "\"a,b\"");
}

TEST(CsvTest, LinesAreNumberedWithoutTheirEnds) {
  const auto lines = [](std::string_view text) {
    std::vector<std::pair<int, std::string>> out;
    csv::ForEachLine(text, [&](int n, std::string_view line) {
      out.emplace_back(n, std::string(line));
      return true;
    });
    return out;
  };
  using Lines = std::vector<std::pair<int, std::string>>;
  EXPECT_EQ(lines("a\nb\n"), (Lines{{1, "a"}, {2, "b"}}));
  EXPECT_EQ(lines("a\r\nb"), (Lines{{1, "a"}, {2, "b"}}));
  EXPECT_EQ(lines("a\n\nb\n"), (Lines{{1, "a"}, {2, ""}, {3, "b"}}));
  EXPECT_EQ(lines(""), (Lines{{1, ""}}));
  int seen = 0;
  csv::ForEachLine("a\nb\nc\n", [&](int, std::string_view) { return ++seen < 2; });
  EXPECT_EQ(seen, 2);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class FolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("twistbench_folder_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
  const std::vector<std::string> kRun = {"a.txt", "b.txt", "pictures"};
};

TEST_F(FolderTest, ANewFolderGetsTheWholeSet) {
  const fs::path dir = root_ / "deep" / "run";
  ASSERT_EQ(WriteFolderAtomically(dir, {{"a.txt", "A"}, {"b.txt", "B"}}, kRun), "");
  EXPECT_EQ(Entries(dir), (std::vector<std::string>{"a.txt", "b.txt"}));
  EXPECT_EQ(Slurp(dir / "a.txt"), "A");
  EXPECT_EQ(Entries(root_ / "deep"), std::vector<std::string>{"run"});  // no temporary left
}

// the earlier set goes as a whole, its pictures with it; nothing is left beside the folder
TEST_F(FolderTest, AnEarlierSetIsReplacedWhole) {
  const fs::path dir = root_ / "run";
  ASSERT_EQ(WriteFolderAtomically(dir, {{"a.txt", "old A"}, {"b.txt", "old B"}}, kRun), "");
  fs::create_directories(dir / "pictures");
  std::ofstream(dir / "pictures" / "old.png") << "png";
  ASSERT_EQ(WriteFolderAtomically(dir.string() + "/", {{"a.txt", "new A"}}, kRun), "");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"a.txt"});
  EXPECT_EQ(Slurp(dir / "a.txt"), "new A");
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"run"});
}

// a write that fails half-way leaves the earlier set as it was, and no temporary folder
TEST_F(FolderTest, AFailedWriteLeavesTheEarlierSet) {
  const fs::path dir = root_ / "run";
  ASSERT_EQ(WriteFolderAtomically(dir, {{"a.txt", "old A"}, {"b.txt", "old B"}}, kRun), "");
  const std::string err =
      WriteFolderAtomically(dir, {{"a.txt", "new A"}, {"no_such_folder/b.txt", "new B"}}, kRun);
  EXPECT_NE(err, "");
  EXPECT_EQ(Slurp(dir / "a.txt"), "old A");
  EXPECT_EQ(Slurp(dir / "b.txt"), "old B");
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"run"});
}

// the temporaries of a writer that was killed (its pid gone) are removed, in subfolders too;
// a live writer's, and files that only look like temporaries, are kept
TEST_F(FolderTest, AKilledWritersTemporariesAreRemovedALiveOnesKept) {
  const fs::path dir = root_ / "study";
  fs::create_directories(dir / "runs" / "r1");
  const pid_t child = fork();
  if (child == 0) {
    // a writer that dies with its temporaries half-written
    std::ofstream(dir / fmt::format(".summary.json.{}.0.tmp", getpid())) << "{";
    std::ofstream(dir / "runs" / "r1" / fmt::format(".log.csv.{}.7.tmp", getpid())) << "t";
    _exit(0);
  }
  ASSERT_GT(child, 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const std::string mine = fmt::format(".journal.csv.{}.3.tmp", getpid());
  std::ofstream(dir / mine) << "live";
  for (const char* kept : {".notes.tmp", ".a.b.tmp", ".x.12.tmp", "y.12.3.tmp"}) {
    std::ofstream(dir / kept) << "kept";
  }
  EXPECT_EQ(RemoveStaleTemporaries(dir), 2);
  EXPECT_EQ(Entries(dir), (std::vector<std::string>{".a.b.tmp", mine, ".notes.tmp", ".x.12.tmp",
                                                    "runs", "y.12.3.tmp"}));
  EXPECT_TRUE(Entries(dir / "runs" / "r1").empty());
  EXPECT_EQ(RemoveStaleTemporaries(root_ / "missing"), 0);
}

// a folder that is not an earlier set (a home folder, a source tree) is never swapped away
TEST_F(FolderTest, AFolderThatIsNotASetIsRefusedAndKept) {
  const fs::path dir = root_ / "mine";
  fs::create_directories(dir);
  std::ofstream(dir / "thesis.tex") << "precious";
  const std::string err = WriteFolderAtomically(dir, {{"a.txt", "A"}}, kRun);
  EXPECT_EQ(err, dir.string() +
                     " holds thesis.tex, which no earlier output there would: refusing to "
                     "replace the folder; choose another");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"thesis.tex"});
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"mine"});
  std::ofstream(root_ / "file") << "x";
  EXPECT_EQ(CheckReplaceableFolder(root_ / "file", kRun),
            (root_ / "file").string() + " exists and is not a folder: refusing to replace it");
  EXPECT_EQ(CheckReplaceableFolder("/", kRun), "/ is the root folder");
  const fs::path before = fs::current_path();
  fs::create_directories(root_ / "cwd" / "inner");
  fs::current_path(root_ / "cwd" / "inner");
  EXPECT_EQ(CheckReplaceableFolder(".", kRun),
            ". is the current folder or holds it: choose another");
  EXPECT_EQ(CheckReplaceableFolder("..", kRun),
            ".. is the current folder or holds it: choose another");
  fs::current_path(before);
  EXPECT_EQ(CheckReplaceableFolder(root_ / "absent", kRun), "");
}

}  // namespace
}  // namespace twistbench
