// One thread pool idiom for every stage: body(i) for i in [0, n) on `threads` threads (the
// calling one among them), dynamically balanced. Bodies write only their own outputs.
#pragma once
#include <algorithm>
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

// The same for many small bodies: [0, n) in chunks of `chunk` indices, one chunk per turn, so
// that the threads take turns on the counter once per chunk, not once per index.
template <class Body>
void parallel_for_chunked(std::int64_t n, std::int64_t chunk, int threads, Body body) {
  parallel_for((n + chunk - 1) / chunk, threads, [&](std::int64_t c) {
    for (std::int64_t i = c * chunk, end = std::min(n, (c + 1) * chunk); i < end; ++i) body(i);
  });
}

}  // namespace xsr
