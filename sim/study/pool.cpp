#include "sim/study/pool.hpp"

#include <algorithm>
#include <system_error>
#include <thread>
#include <vector>

namespace twistbench {

PoolRun ParallelFor(std::size_t count, int jobs, const std::atomic<bool>* cancel,
                    const std::function<void(std::size_t)>& task) {
  PoolRun run;
  run.asked = std::min<std::size_t>(
      std::max<std::size_t>(1, count),
      jobs > 0 ? static_cast<std::size_t>(jobs)
               : std::max<std::size_t>(1, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    while (cancel == nullptr || !cancel->load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      task(i);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(run.asked);
  bool short_of_threads = false;
  for (std::size_t k = 0; k < run.asked; ++k) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      run.why = e.what();
      short_of_threads = true;
      break;
    }
  }
  run.started = pool.size();
  // short of threads, this one works too (with none started it does all the work)
  if (short_of_threads) {
    ++run.started;
    worker();
  }
  for (std::thread& t : pool) t.join();
  return run;
}

}  // namespace twistbench
