#include "isoz/core/util/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace isoz {

int effectiveThreads(int threads, std::size_t items) {
  std::size_t t = threads > 0 ? std::size_t(threads) : std::size_t(std::thread::hardware_concurrency());
  if (t == 0) t = 1;
  if (t > items) t = items;
  return int(t == 0 ? 1 : t);
}

int threadsPerItem(int threads, std::size_t items) {
  return effectiveThreads(threads, 2 * items) >= int(2 * items) ? 2 : 1;
}

std::vector<std::size_t> heaviestFirst(const std::vector<std::size_t>& weights) {
  std::vector<std::size_t> order(weights.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weights[a] > weights[b]; });
  return order;
}

void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  const int t = effectiveThreads(threads, n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(t - 1));
  for (int k = 1; k < t; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace isoz
