// The worker pool (output/worker_pool.hpp): every index once whatever the thread count, the
// calling thread one of the workers, never more threads than indexes.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "afsim/output/worker_pool.hpp"

namespace afsim {
namespace {

TEST(WorkerPool, EveryIndexOnceWhateverTheThreadCount) {
  for (int threads : {-1, 0, 1, 2, 3, 8})
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<std::atomic<int>> calls(n);
      for_each_index(n, threads, [&](std::size_t i) { calls[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(calls[i].load(), 1) << threads << " " << n;
    }
}

TEST(WorkerPool, TheCallerIsAWorkerAndThereAreNoMoreThreadsThanIndexes) {
  std::mutex m;
  std::set<std::thread::id> ids;
  for_each_index(2, 8, [&](std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::lock_guard lock(m);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_LE(ids.size(), 2u);
  std::atomic<int> copies{0};
  std::atomic<bool> caller{false};
  const auto me = std::this_thread::get_id();
  run_on_threads(3, [&] {
    copies.fetch_add(1);
    if (std::this_thread::get_id() == me) caller.store(true);
  });
  EXPECT_EQ(copies.load(), 3);
  EXPECT_TRUE(caller.load());
}

}  // namespace
}  // namespace afsim
