// One thread pool idiom for every stage: body(i) for i in [0, n) on `threads` threads (the
// calling one among them), dynamically balanced. Bodies write only their own outputs.
#pragma once
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace xsr {

template <class Body>
void parallel_for(std::int64_t n, int threads, Body body) {
  std::atomic<std::int64_t> next{0};
  auto work = [&] {
    for (std::int64_t i; (i = next.fetch_add(1)) < n;) body(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace xsr
