#include "xsr/interpolate/evaluate_grid.h"

#include <algorithm>

#include "xsr/core/error.h"
#include "xsr/interpolate/hermite_across.h"

namespace xsr {

namespace {

// The cell's corners at contour vertices (ContourCorner) whose adjusted gradients differ from
// their vertices' own, as copies of their vertices (CornerCopy). A contour edge counts where the
// field vanishes at both ends (so not where another label's contour runs).
std::vector<CornerCopy<3>> corner_copies(const CellBoundaries<3>& B, const BoundaryField<3>& field,
                                         const std::vector<ContourCorner<3>>& corners,
                                         const std::vector<std::array<int, 3>>& simplices, const std::vector<int>& local) {
  std::vector<CornerCopy<3>> copies;
  auto zero = [&](int v) { return B.on_contour[std::size_t(v)] && field.f[v] == 0.0; };
  for (const ContourCorner<3>& k : corners) {
    const int v = simplices[std::size_t(k.simplex)][std::size_t(k.corner)];
    if (!zero(v)) continue;
    const Vec<3>& g = field.g[std::size_t(v)];
    Vec<3> h = g;
    for (int e = 0; e < 2; ++e)
      if (k.ends[std::size_t(e)] >= 0 && zero(k.ends[std::size_t(e)]))
        h -= k.shift[std::size_t(e)] * k.edge[std::size_t(e)].dot(g);
    if (h != g) copies.push_back({local[std::size_t(v)], k.simplex, k.corner, h});
  }
  return copies;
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
    if constexpr (D == 3)
      if (!B.contour_corners.empty())
        append_corner_copies(cb, corner_copies(B, field, B.contour_corners[c], B.cells[c], local));
    for (int v : ids) local[v] = -1;
    if constexpr (D == 3) cb.far = far_records(cb.V, cb.F);
  }
  return out;
}

template <int D>
std::vector<CellBatch> batch_points(const Partition<D>& P, const Grid<D>& grid, const std::vector<std::int64_t>& points,
                                    int threads) {
  const bool all = points.empty();
  const std::int64_t n = all ? grid.count() : std::int64_t(points.size());
  std::vector<int> cell_of(n);
  parallel_for_chunked(n, 4096, thread_count(threads),
                       [&](std::int64_t i) { cell_of[i] = P.locate(grid.point(all ? i : points[i])); });
  std::vector<CellBatch> batches(P.cells.size());
  for (std::size_t c = 0; c < batches.size(); ++c) batches[c].cell = int(c);
  for (std::int64_t i = 0; i < n; ++i) batches[cell_of[i]].points.push_back(all ? i : points[i]);
  batches.erase(std::remove_if(batches.begin(), batches.end(), [](const CellBatch& b) { return b.points.empty(); }),
                batches.end());
  return batches;
}

template <int D>
void evaluate_points(const std::vector<CellBoundary<D>>& cells, std::vector<CellBatch>& batches, const Grid<D>& grid,
                     double eps, const Options& options, EvaluateStats* stats) {
  EvaluateStats st;
  for (const auto& b : batches) {
    st.points += std::int64_t(b.points.size());
    st.pairs += std::int64_t(b.points.size()) * simplices_read<D>(cells[b.cell], options.interpolation);
  }
  // The one place where the backend is chosen. Going across reads two face simplices per point
  // from bucket tables: the CPU's work whatever the backend (evaluate_cpu also takes the rare
  // cell without a direction); a build without OpenCL still refuses the backend asked for.
  const bool cpu = options.backend == Backend::cpu ||
                   (options.interpolation == Interpolation::across && built_with_opencl());
  const Evaluator<D> evaluate = cpu ? &evaluate_cpu<D> : &evaluate_opencl<D>;
  evaluate(cells, batches, grid, eps, options, st);
  if (stats) {
    stats->points += st.points;
    stats->pairs += st.pairs;
    stats->threads = st.threads;
    stats->device = st.device;
  }
}

#ifndef XSR_WITH_OPENCL
// Without OpenCL the backend exists as a clear refusal.
template <int D>
void evaluate_opencl(const std::vector<CellBoundary<D>>&, std::vector<CellBatch>&, const Grid<D>&, double,
                     const Options&, EvaluateStats&) {
  throw InputError("", "backend", "opencl: this build of xsr has no OpenCL (configured with XSR_WITH_OPENCL=OFF)");
}
template void evaluate_opencl<2>(const std::vector<CellBoundary<2>>&, std::vector<CellBatch>&, const Grid<2>&, double,
                                 const Options&, EvaluateStats&);
template void evaluate_opencl<3>(const std::vector<CellBoundary<3>>&, std::vector<CellBatch>&, const Grid<3>&, double,
                                 const Options&, EvaluateStats&);
std::vector<std::string> list_opencl_devices() { return {}; }
bool built_with_opencl() { return false; }
#endif

template std::vector<CellBoundary<2>> cell_boundaries_with_field<2>(const CellBoundaries<2>&, const BoundaryField<2>&);
template std::vector<CellBoundary<3>> cell_boundaries_with_field<3>(const CellBoundaries<3>&, const BoundaryField<3>&);
template std::vector<CellBatch> batch_points<2>(const Partition<2>&, const Grid<2>&, const std::vector<std::int64_t>&, int);
template std::vector<CellBatch> batch_points<3>(const Partition<3>&, const Grid<3>&, const std::vector<std::int64_t>&, int);
template void evaluate_points<2>(const std::vector<CellBoundary<2>>&, std::vector<CellBatch>&, const Grid<2>&, double,
                                 const Options&, EvaluateStats*);
template void evaluate_points<3>(const std::vector<CellBoundary<3>>&, std::vector<CellBatch>&, const Grid<3>&, double,
                                 const Options&, EvaluateStats*);

}  // namespace xsr
