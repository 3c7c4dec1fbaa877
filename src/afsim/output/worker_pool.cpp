// The worker pool (see worker_pool.hpp).
#include "afsim/output/worker_pool.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace afsim {

void run_on_threads(int threads, const std::function<void()>& worker) {
  std::vector<std::jthread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
}  // joins the pool

void for_each_index(std::size_t n, int threads, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  const std::size_t at_most = std::max<std::size_t>(n, 1);
  const auto wanted = static_cast<std::size_t>(std::max(threads, 1));
  run_on_threads(static_cast<int>(std::min(wanted, at_most)), [&] {
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) work(i);
  });
}

}  // namespace afsim
