#pragma once
/// One worker pool for every study command (batch, compare, tune): `count` tasks on `jobs`
/// threads, each task index handed out once, in order; a set `cancel` stops handing out new ones
/// (the tasks in progress finish).

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace twistbench {

/// What ParallelFor ran on.
struct PoolRun {
  std::size_t asked = 0;    ///< min(jobs, count) threads
  std::size_t started = 0;  ///< of them, the ones the system started (the caller's counts too)
  std::string why;          ///< when fewer: why the next one could not start
};

/// Runs task(0) .. task(count - 1) on min(jobs, count) threads (jobs 0: every core) and waits
/// for them. `task` must be safe to call from several threads at once. When the system starts
/// fewer threads than asked (an address-space or process limit), the tasks run on those it
/// started, the calling thread among them, and the result says so; every task still runs.
PoolRun ParallelFor(std::size_t count, int jobs, const std::atomic<bool>* cancel,
                    const std::function<void(std::size_t)>& task);

}  // namespace twistbench
