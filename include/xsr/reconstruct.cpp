#include "xsr/reconstruct.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "xsr/error.h"

namespace xsr {
namespace {
// Consecutive contour points closer than validate_sections's tolerance count once (it warns
// about them): drop the repeats here, so the face meshes never see two coincident vertices.
template <int D>
Sections<D> without_repeated_points(const Sections<D>& S, double tol) {
  Sections<D> out = S;
  if constexpr (D == 3)
    for (auto& sec : out.sections)
      for (auto& c : sec.contours) {
        std::vector<int> keep;
        for (int i = 0; i < c.rows(); ++i)
          if (keep.empty() || (c.row(i) - c.row(keep.back())).norm() > tol) keep.push_back(i);
        while (keep.size() > 1 && (c.row(keep.back()) - c.row(keep.front())).norm() <= tol) keep.pop_back();
        Points<D> p(keep.size(), D);
        for (std::size_t i = 0; i < keep.size(); ++i) p.row(i) = c.row(keep[i]);
        c = p;
      }
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::string Timings::to_json(const std::string& extra) const {
  std::ostringstream o;
  o << "{\"partition\": " << partition << ", \"face_meshes\": " << face_meshes << ", \"field\": " << field
    << ", \"interpolation\": " << interpolation << ", \"extraction\": " << extraction << ", \"total\": " << total
    << ", \"cells\": " << cells << ", \"boundary_vertices\": " << boundary_vertices
    << ", \"boundary_simplices\": " << boundary_simplices << ", \"grid_points\": " << evaluate.points
    << ", \"pairs\": " << evaluate.pairs << ", \"pairs_per_second\": "
    << (interpolation > 0 ? double(evaluate.pairs) / interpolation : 0.0) << ", \"threads\": " << evaluate.threads
    << ", \"device\": \"" << evaluate.device << "\"" << extra << "}";
  return o.str();
}

template <int D>
double grid_memory(const Box<D>& domain, int resolution) {
  const Vec<D> sz = domain.sizes();
  const double spacing = sz.maxCoeff() / double(resolution - 1);
  double n = 1.0;
  for (int a = 0; a < D; ++a) n *= std::floor(sz[a] / spacing + 1e-9) + 1.0;
  // values (8 bytes) + the cell of each point during batching (4) + its index in a batch (8)
  return n * 20.0;
}

template <int D>
Reconstruction<D> reconstruct(const Sections<D>& input, const ReconstructOptions& o) {
  if (o.resolution < 2) throw InputError("", "--resolution", "must be an integer of at least 2, got " + std::to_string(o.resolution));
  const auto t_start = std::chrono::steady_clock::now();
  Reconstruction<D> R;
  R.domain = input.domain ? *input.domain : default_domain(input, o.domain_scale);
  const Sections<D> S = without_repeated_points(input, 1e-6 * R.domain.diagonal().norm());
  const double bytes = grid_memory(R.domain, o.resolution);
  if (!(bytes <= o.max_memory)) {
    std::ostringstream m;
    m << "a grid of resolution " << o.resolution << " would need about " << bytes / double(1 << 20)
      << " MiB, over the limit of " << o.max_memory / double(1 << 20) << " MiB (--max-memory)";
    throw InputError("", "--resolution", m.str());
  }

  auto t = std::chrono::steady_clock::now();
  std::vector<Hyperplane<D>> cuts;
  for (const auto& s : S.sections) cuts.push_back(s.hyperplane());
  const Partition<D> P = partition_domain<D>(R.domain, cuts, o.partition);
  R.timings.partition = seconds_since(t);
  R.timings.cells = int(P.cells.size());

  t = std::chrono::steady_clock::now();
  const CellBoundaries<D> B = mesh_cell_boundaries<D>(P, S, o.face_mesh);
  R.timings.face_meshes = seconds_since(t);
  R.timings.boundary_vertices = std::int64_t(B.vertices.size());
  for (const auto& c : B.cells) R.timings.boundary_simplices += std::int64_t(c.size());

  t = std::chrono::steady_clock::now();
  const BoundaryField<D> field = boundary_field<D>(P, B, S, o.field);
  const std::vector<CellBoundary<D>> cells = cell_boundaries_with_field<D>(B, field);
  R.timings.field = seconds_since(t);

  t = std::chrono::steady_clock::now();
  R.grid = make_grid<D>(R.domain, o.resolution);
  const std::vector<CellBatch> batches = batch_grid_points<D>(P, R.grid, o.evaluate.threads);
  evaluate_grid<D>(cells, batches, R.grid, 1e-12 * R.domain.diagonal().norm(), o.evaluate, &R.timings.evaluate);
  R.timings.interpolation = seconds_since(t);
  R.timings.total = seconds_since(t_start);
  return R;
}

template double grid_memory<2>(const Box<2>&, int);
template double grid_memory<3>(const Box<3>&, int);
template Reconstruction<2> reconstruct<2>(const Sections<2>&, const ReconstructOptions&);
template Reconstruction<3> reconstruct<3>(const Sections<3>&, const ReconstructOptions&);

}  // namespace xsr
