// The CPU evaluator: slices of at most 256 points of one cell, the costliest cells first, on
// Options::threads threads; in 3D through each cell's tables (cell_tables_3.h), four points at a
// time. With Interpolation::across, every cell with a direction goes across (hermite_across.h).
#include <algorithm>
#include <atomic>
#include <mutex>

#include "xsr/interpolate/cell_tables_3.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/interpolate/hermite_across.h"

namespace xsr {

template <int D>
void evaluate_cpu(const std::vector<CellBoundary<D>>& cells, std::vector<CellBatch>& batches, const Grid<D>& grid,
                  double eps, const Options& options, EvaluateStats& stats) {
  const auto across = [&](int cell) { return goes_across<D>(cells[std::size_t(cell)], options.interpolation); };
  const auto cost = [&](int cell) { return simplices_read<D>(cells[std::size_t(cell)], options.interpolation); };
  const Interpolation mean_value = options.interpolation == Interpolation::linear ? Interpolation::linear
                                                                                  : Interpolation::hermite;
  struct Task { int batch; std::int64_t begin, end; };
  std::vector<Task> tasks;
  std::vector<int> order(batches.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return batches[a].points.size() * cost(batches[a].cell) > batches[b].points.size() * cost(batches[b].cell);
  });
  for (int b : order) {
    batches[b].values.resize(batches[b].points.size());
    for (std::int64_t s = 0; s < std::int64_t(batches[b].points.size()); s += 256)
      tasks.push_back({b, s, std::min<std::int64_t>(s + 256, batches[b].points.size())});
  }

  std::vector<CellTables3> tables;
  std::vector<AcrossTables<D>> across_tables_of(cells.size());
  {
    std::vector<char> used(cells.size());
    for (const auto& b : batches) used[std::size_t(b.cell)] = used[std::size_t(b.cell)] || !b.points.empty();
    if constexpr (D == 3) tables.resize(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!used[c]) continue;
      if (across(int(c))) across_tables_of[c] = across_tables<D>(cells[c]);
      else if constexpr (D == 3) tables[c] = cell_tables_3(cells[c]);
    }
  }

  const int threads = thread_count(options.threads);
  std::atomic<std::int64_t> done_pairs{0};
  std::mutex report;
  int last_percent = -1;
  parallel_for(std::int64_t(tasks.size()), threads, [&](std::int64_t t) {
    const Task& task = tasks[t];
    CellBatch& batch = batches[task.batch];
    const CellBoundary<D>& cell = cells[batch.cell];
    if (across(batch.cell)) {
      const AcrossTables<D>& t = across_tables_of[std::size_t(batch.cell)];
      for (std::int64_t i = task.begin; i < task.end; ++i)
        batch.values[i] = hermite_across<D>(cell, t, grid.point(batch.points[i]));
    } else if constexpr (D == 3) {
      thread_local Scratch3 scratch;
      scratch.tables = nullptr;   // the tables of an earlier call may share this address
      // Four points at a time (the last ones repeated to fill the four).
      for (std::int64_t i = task.begin; i < task.end; i += 4) {
        Vec<3> x[4];
        double out[4];
        for (int l = 0; l < 4; ++l) x[l] = grid.point(batch.points[std::min(i + l, task.end - 1)]);
        hermite_mvc_3x4(cell, tables[std::size_t(batch.cell)], x, mean_value, eps,
                        options.far_field_tolerance, scratch, out);
        for (int l = 0; l < 4 && i + l < task.end; ++l) batch.values[i + l] = out[l];
      }
    } else {
      thread_local Eigen::VectorXd lambda;
      for (std::int64_t i = task.begin; i < task.end; ++i)
        batch.values[i] = hermite_mvc<D>(cell, grid.point(batch.points[i]), mean_value, eps, lambda,
                                         options.far_field_tolerance);
    }
    if (options.progress) {
      const std::int64_t d = done_pairs += (task.end - task.begin) * cost(batch.cell);
      const int percent = int(100.0 * double(d) / double(std::max<std::int64_t>(1, stats.pairs)));
      std::lock_guard<std::mutex> lock(report);
      if (percent > last_percent) {
        last_percent = percent;
        options.progress("interpolation", percent / 100.0);
      }
    }
  });
  stats.threads = threads;
  stats.device = "cpu (" + std::to_string(threads) + " threads)";
}

template void evaluate_cpu<2>(const std::vector<CellBoundary<2>>&, std::vector<CellBatch>&, const Grid<2>&, double,
                              const Options&, EvaluateStats&);
template void evaluate_cpu<3>(const std::vector<CellBoundary<3>>&, std::vector<CellBatch>&, const Grid<3>&, double,
                              const Options&, EvaluateStats&);

}  // namespace xsr
