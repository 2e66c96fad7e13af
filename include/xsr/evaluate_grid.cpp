#include "xsr/evaluate_grid.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "xsr/error.h"
#include "xsr/opencl_backend.h"

namespace xsr {

Backend parse_backend(const std::string& s) {
  if (s == "cpu") return Backend::cpu;
  if (s == "opencl") return Backend::opencl;
  throw InputError("", "--backend", "unknown backend '" + s + "' (expected cpu or opencl)");
}
std::string to_string(Backend b) { return b == Backend::cpu ? "cpu" : "opencl"; }

int thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? int(n) : 1;
}

namespace {
// Runs body(i) for i in [0, n) on `threads` threads, dynamically balanced.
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
}  // namespace

template <int D>
std::vector<CellBoundary<D>> cell_boundaries_with_field(const CellBoundaries<D>& B, const BoundaryField<D>& field) {
  std::vector<CellBoundary<D>> out(B.cells.size());
  std::vector<int> local(B.vertices.size(), -1);
  for (std::size_t c = 0; c < B.cells.size(); ++c) {
    std::vector<int> ids;
    for (const auto& s : B.cells[c])
      for (int v : s)
        if (local[v] < 0) { local[v] = int(ids.size()); ids.push_back(v); }
    auto& cb = out[c];
    cb.V.resize(ids.size(), D);
    cb.G.resize(ids.size(), D);
    cb.f.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      cb.V.row(i) = B.vertices[ids[i]].transpose();
      cb.G.row(i) = field.g[ids[i]].transpose();
      cb.f[i] = field.f[ids[i]];
    }
    cb.F.resize(B.cells[c].size(), D);
    for (std::size_t s = 0; s < B.cells[c].size(); ++s)
      for (int j = 0; j < D; ++j) cb.F(s, j) = local[B.cells[c][s][j]];
    for (int v : ids) local[v] = -1;
  }
  return out;
}

template <int D>
std::vector<CellBatch> batch_grid_points(const Partition<D>& P, const Grid<D>& grid, int threads) {
  const std::int64_t n = grid.count();
  std::vector<int> cell_of(n);
  const std::int64_t chunk = 4096;
  parallel_for((n + chunk - 1) / chunk, thread_count(threads), [&](std::int64_t c) {
    for (std::int64_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) cell_of[i] = P.locate(grid.point(i));
  });
  std::vector<CellBatch> batches(P.cells.size());
  for (std::size_t c = 0; c < batches.size(); ++c) batches[c].cell = int(c);
  for (std::int64_t i = 0; i < n; ++i) batches[cell_of[i]].points.push_back(i);
  batches.erase(std::remove_if(batches.begin(), batches.end(), [](const CellBatch& b) { return b.points.empty(); }),
                batches.end());
  return batches;
}

template <int D>
void evaluate_grid(const std::vector<CellBoundary<D>>& cells, const std::vector<CellBatch>& batches, Grid<D>& grid,
                   double eps, const EvaluateOptions& options, EvaluateStats* stats) {
  grid.values.assign(grid.count(), 0.0);
  EvaluateStats st;
  for (const auto& b : batches) {
    st.points += std::int64_t(b.points.size());
    st.pairs += std::int64_t(b.points.size()) * cells[b.cell].F.rows();
  }
  if (options.backend == Backend::opencl) {
    evaluate_grid_opencl<D>(cells, batches, grid, eps, options, st);
    if (stats) *stats = st;
    return;
  }
  // Tasks: slices of at most 256 points of one cell, the costliest cells first.
  struct Task { int batch; std::int64_t begin, end; };
  std::vector<Task> tasks;
  std::vector<int> order(batches.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return batches[a].points.size() * cells[batches[a].cell].F.rows() >
           batches[b].points.size() * cells[batches[b].cell].F.rows();
  });
  for (int b : order)
    for (std::int64_t s = 0; s < std::int64_t(batches[b].points.size()); s += 256)
      tasks.push_back({b, s, std::min<std::int64_t>(s + 256, batches[b].points.size())});

  const int threads = thread_count(options.threads);
  const bool show = options.progress && isatty(fileno(stderr));
  std::atomic<std::int64_t> done_pairs{0};
  std::mutex print;
  int last_percent = -1;
  parallel_for(std::int64_t(tasks.size()), threads, [&](std::int64_t t) {
    const Task& task = tasks[t];
    const CellBoundary<D>& cell = cells[batches[task.batch].cell];
    thread_local Eigen::VectorXd lambda;
    for (std::int64_t i = task.begin; i < task.end; ++i) {
      const std::int64_t p = batches[task.batch].points[i];
      grid.values[p] = hermite_mvc<D>(cell, grid.point(p), options.interpolation, eps, lambda);
    }
    if (show) {
      const std::int64_t d = done_pairs += (task.end - task.begin) * cell.F.rows();
      const int percent = int(100.0 * double(d) / double(std::max<std::int64_t>(1, st.pairs)));
      std::lock_guard<std::mutex> lock(print);
      if (percent != last_percent) {
        last_percent = percent;
        std::fprintf(stderr, "\rinterpolation %3d%%", percent);
        if (percent == 100) std::fprintf(stderr, "\n");
      }
    }
  });
  st.threads = threads;
  st.device = "cpu (" + std::to_string(threads) + " threads)";
  if (stats) *stats = st;
}

template std::vector<CellBoundary<2>> cell_boundaries_with_field<2>(const CellBoundaries<2>&, const BoundaryField<2>&);
template std::vector<CellBoundary<3>> cell_boundaries_with_field<3>(const CellBoundaries<3>&, const BoundaryField<3>&);
template std::vector<CellBatch> batch_grid_points<2>(const Partition<2>&, const Grid<2>&, int);
template std::vector<CellBatch> batch_grid_points<3>(const Partition<3>&, const Grid<3>&, int);
template void evaluate_grid<2>(const std::vector<CellBoundary<2>>&, const std::vector<CellBatch>&, Grid<2>&, double,
                               const EvaluateOptions&, EvaluateStats*);
template void evaluate_grid<3>(const std::vector<CellBoundary<3>>&, const std::vector<CellBatch>&, Grid<3>&, double,
                               const EvaluateOptions&, EvaluateStats*);

}  // namespace xsr
