// The worker pool: every task runs once, on as many threads as the system starts; short of
// threads (an address-space limit) it works with those it has instead of terminating.
#include "sim/study/pool.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

TEST(PoolTest, EveryTaskRunsOnce) {
  std::vector<std::atomic<int>> ran(1000);
  const PoolRun run = ParallelFor(ran.size(), 4, nullptr, [&](std::size_t i) { ++ran[i]; });
  EXPECT_EQ(run.asked, 4u);
  EXPECT_EQ(run.started, 4u);
  for (const auto& n : ran) EXPECT_EQ(n.load(), 1);
}

// with the address space a few hundred MB above what the process uses, 1000 threads of 8 MB
// stacks cannot all start: the tasks still run, each once, and the result says how many did
TEST(PoolTest, ShortOfThreadsTheTasksStillRunEachOnce) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers reserve more address space than the limit leaves";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
  GTEST_SKIP() << "the sanitizers reserve more address space than the limit leaves";
#endif
#endif
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::size_t pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const auto used = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE));
    const rlimit limit{used + (300U << 20U), used + (300U << 20U)};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(10);
    std::vector<std::atomic<int>> ran(5000);
    const PoolRun run = ParallelFor(ran.size(), 1000, nullptr, [&](std::size_t i) { ++ran[i]; });
    for (const auto& n : ran) {
      if (n.load() != 1) _exit(11);
    }
    if (run.asked != 1000 || run.started >= 1000 || run.started == 0 || run.why.empty()) _exit(12);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the pool died (terminate?) with signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace twistbench
