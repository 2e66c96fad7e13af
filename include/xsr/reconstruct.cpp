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

namespace {

[[noreturn]] void bad_option(const char* option, const std::string& problem, double got) {
  std::ostringstream m;
  m << problem << ", got " << got;
  throw InputError("", option, m.str());
}

// Every option a caller can get wrong is refused by name, before any work: none is silently
// replaced by a default.
void check_options(const ReconstructOptions& o) {
  if (o.resolution < 2) bad_option("--resolution", "must be an integer of at least 2", o.resolution);
  if (!(o.domain_scale >= 1.0) || !std::isfinite(o.domain_scale))
    bad_option("--domain-scale", "must be a finite number of at least 1", o.domain_scale);
  if (!(o.max_memory > 0.0)) bad_option("--max-memory", "must be a positive number of MiB", o.max_memory / double(1 << 20));
  if (o.evaluate.threads < 0 || o.evaluate.threads > 1024)
    bad_option("--threads", "must be between 0 (every core) and 1024", o.evaluate.threads);
  const double h = o.face_mesh.spacing;
  if (!(h >= 0.0) || !std::isfinite(h)) bad_option("--spacing", "must be a finite length, or 0 for automatic", h);
}

// Contours narrower than the grid spacing fall between samples and may vanish: say so.
template <int D>
void warn_small_contours(const Sections<D>& S, double spacing) {
  std::size_t small = 0;
  std::string first;
  for (std::size_t k = 0; k < S.sections.size(); ++k)
    for (std::size_t c = 0; c < S.sections[k].contours.size(); ++c) {
      const Points<D>& P = S.sections[k].contours[c];
      if (P.rows() == 0) continue;
      const Vec<D> lo = P.colwise().minCoeff().transpose(), hi = P.colwise().maxCoeff().transpose();
      if ((hi - lo).maxCoeff() < spacing && !small++)
        first = "section " + std::to_string(k) + ", contour " + std::to_string(c);
    }
  if (small) {
    std::ostringstream m;
    m << small << " contour(s) (the first: " << first << ") are narrower than the grid spacing " << spacing
      << " and may vanish from the result; raise --resolution";
    warn(m.str());
  }
}

}  // namespace

template <int D>
Reconstruction<D> reconstruct(const Sections<D>& input, const ReconstructOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  Reconstruction<D> R;
  check_options(o);
  R.domain = input.domain ? *input.domain : default_domain(input, o.domain_scale);
  // A finer face mesh has over 1e4 vertices along each side of a face: hours, not a better shape.
  const double diagonal = R.domain.diagonal().norm();
  if (o.face_mesh.spacing > 0.0 && o.face_mesh.spacing < 1e-4 * diagonal)
    bad_option("--spacing", "must be at least 1e-4 of the domain's diagonal (" + std::to_string(diagonal) + ")",
               o.face_mesh.spacing);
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
  warn_small_contours<D>(S, R.grid.spacing);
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
