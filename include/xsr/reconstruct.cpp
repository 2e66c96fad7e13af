#include "xsr/reconstruct.h"

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/extract/conforming_extraction.h"
#include "xsr/extract/marching_cubes.h"
#include "xsr/extract/marching_simplices.h"
#include "xsr/extract/marching_squares.h"
#include "xsr/extract/remesh.h"
#include "xsr/field/boundary_field.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/interpolate/hermite_across.h"
#include "xsr/interpolate/sample_grid.h"
#include "xsr/interpolate/sample_labels.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/sections/label_regions.h"
#include "xsr/sections/surface_normals.h"
#include "xsr/sections/thin_contours.h"
#include "xsr/sections/validate_sections.h"

namespace xsr {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Far from the origin against their size (survey coordinates: a section 100 m wide at 5e6 m)
// the coordinates' rounding passes the arrangement's tolerances (1e-9 of the domain's
// diagonal), and the face meshes fail. So the method runs about the domain's centre, rounded to
// a multiple of the largest power of two not above the diagonal: 0 for a domain about the
// origin, and otherwise an exact shift for every coordinate whose unit in the last place is at
// most that power of two (all of them, far from the origin).
template <int D>
Vec<D> working_origin(const Sections<D>& S, double domain_scale) {
  const Box<D> box = S.domain ? *S.domain : default_domain(S, domain_scale);
  const double diagonal = box.diagonal().norm();
  Vec<D> c = Vec<D>::Zero();
  if (!(diagonal > 0.0) || !std::isfinite(diagonal)) return c;
  const double step = std::exp2(std::floor(std::log2(diagonal)));
  for (int a = 0; a < D; ++a) c[a] = std::round(box.center()[a] / step) * step;
  return c;
}

template <int D>
void translate(Sections<D>& S, const Vec<D>& t) {
  for (auto& sec : S.sections) {
    sec.origin += t;
    for (auto& C : sec.contours) C.rowwise() += t.transpose();
  }
  if (S.domain) S.domain->translate(t);
}

template <int D>
void translate(Extracted<D>& X, const Vec<D>& t) {
  if (X.V.rows() > 0) X.V.rowwise() += t.transpose();   // (an empty V may have no columns)
  if constexpr (D == 2)
    bg::for_each_point(X.polygons, [&](Point2& p) {
      bg::set<0>(p, bg::get<0>(p) + t[0]);
      bg::set<1>(p, bg::get<1>(p) + t[1]);
    });
}

template <int D>
void translate(Result<D>& R, const Vec<D>& t) {
  translate<D>(static_cast<Extracted<D>&>(R), t);
  for (auto& m : R.materials) translate<D>(m, t);
  R.domain.translate(t);
  R.grid.origin += t;
}

// Collects every warning into `list` and passes it on to the caller's callback.
WarningCallback collect(std::vector<std::string>& list, const WarningCallback& user) {
  return [&list, user](const std::string& m) {
    list.push_back(m);
    if (user) user(m);
  };
}

template <int D>
bool has_contours(const Sections<D>& S) {
  for (const auto& s : S.sections)
    if (!s.contours.empty()) return true;
  return false;
}

// Contours narrower than the grid spacing fall between samples and may vanish: say so.
template <int D>
void warn_small_contours(const Sections<D>& S, double spacing, const WarningCallback& warn) {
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
      << " and may vanish from the result; raise the resolution";
    warn(m.str());
  }
}

// V (#V by 2) and E (#E by 2) of the polygons' rings, each ring's closing point not repeated.
void curves_of(Extracted<2>& out) {
  std::vector<Eigen::Vector2d> V;
  std::vector<Eigen::Vector2i> E;
  auto add_ring = [&](const auto& ring) {
    const int n = int(ring.size()) - 1, first = int(V.size());
    for (int i = 0; i < n; ++i) {
      V.emplace_back(ring[i].x(), ring[i].y());
      E.emplace_back(first + i, first + (i + 1) % n);
    }
  };
  for (const auto& poly : out.polygons) {
    add_ring(poly.outer());
    for (const auto& hole : poly.inners()) add_ring(hole);
  }
  out.V.resize(V.size(), 2);
  out.E.resize(E.size(), 2);
  for (std::size_t i = 0; i < V.size(); ++i) out.V.row(i) = V[i].transpose();
  for (std::size_t i = 0; i < E.size(); ++i) out.E.row(i) = E[i].transpose();
}

}  // namespace

std::string Timings::to_json() const {
  std::ostringstream o;
  o << "{\"partition\": " << partition << ", \"face_meshes\": " << face_meshes << ", \"field\": " << field
    << ", \"interpolation\": " << interpolation << ", \"extraction\": " << extraction << ", \"total\": " << total
    << ", \"cells\": " << cells << ", \"boundary_vertices\": " << boundary_vertices
    << ", \"boundary_simplices\": " << boundary_simplices << ", \"grid_points\": " << evaluate.points
    << ", \"pairs\": " << evaluate.pairs << ", \"pairs_per_second\": "
    << (interpolation > 0 ? double(evaluate.pairs) / interpolation : 0.0) << ", \"threads\": " << evaluate.threads
    << ", \"device\": \"" << evaluate.device << "\"}";
  return o.str();
}

namespace {

// Consecutive contour points closer than tol count once (validate_sections warns about them), and
// so do their surface normals: the face meshes never see two coincident vertices.
void drop_repeated_points(Sections<3>& S, double tol) {
  for (std::size_t k = 0; k < S.sections.size(); ++k) {
    Section<3>& sec = S.sections[k];
    if (!surface_normals_fit(sec))
      throw InputError("", "section " + std::to_string(k), "its surface normals do not match its contours (one per point, or none)");
    for (std::size_t c = 0; c < sec.contours.size(); ++c) {
      const std::vector<Eigen::Index> rows = distinct_point_rows<3>(sec.contours[c], tol);
      sec.contours[c] = sec.contours[c](rows, Eigen::all).eval();
      if (!sec.surface_normals.empty()) sec.surface_normals[c] = sec.surface_normals[c](rows, Eigen::all).eval();
    }
  }
}

// Options::contour_tolerance thins the contours, within the grid of the contours as given (the
// domain is fixed first). Without it, contours traced much finer than the grid are worth a word:
// every point costs in every stage, and the grid shows nothing that fine.
void thin_or_warn(Sections<3>& S, const Options& o, const WarningCallback& warn) {
  const Box<3> domain = S.domain ? *S.domain : default_domain(S, o.domain_scale);
  const double diagonal = domain.diagonal().norm();
  if (!(diagonal > 0.0)) return;
  if (o.contour_tolerance > 0.0) {
    S.domain = domain;
    const ThinningStats st = thin_contours(S, o.contour_tolerance * diagonal, o.plane_tolerance * diagonal);
    if (st.kept)
      warn(std::to_string(st.kept) + " contour(s) kept every point (contour_tolerance): thinned, they would have met " +
           "themselves or another contour, or kept fewer than 3 points");
    return;
  }
  const double h = make_grid<3>(domain, o.resolution).spacing;
  const ContourDensity d = contour_density(S);
  if (d.points < 20000 || !(d.median_segment < 0.25 * h)) return;
  // Thinning within a fiftieth of a spacing changes nothing the grid can show.
  const double t = 0.02 * h / diagonal, step = std::pow(10.0, std::floor(std::log10(t)));
  std::ostringstream m;
  m << "the contours have " << d.points << " points, " << d.median_segment / h
    << " grid spacings apart (median): each costs time in every stage, and the grid shows nothing that fine; "
    << "contour_tolerance " << std::floor(t / step) * step << " would thin them to within that fraction of the domain's diagonal";
  warn(m.str());
}

// What the field of every label is built on: the sections as the face meshes see them, the
// partition and the face meshes.
template <int D>
struct Stage {
  Sections<D> S;
  Partition<D> P;
  CellBoundaries<D> B;
};

// The domain, the memory check, the partition and the face meshes, into R's domain and timings.
// fields: how many fields share the grid (several labels: one per label and the outside's, and
// a byte per sample for the labels).
template <int D>
Stage<D> partition_and_mesh(const Sections<D>& input, const Options& o, Result<D>& R, const WarningCallback& warn,
                            int fields = 1) {
  check_options(o);
  R.domain = input.domain ? *input.domain : default_domain(input, o.domain_scale);
  // A finer face mesh has over 1e4 vertices along each side of a face: hours, not a better shape.
  const double diagonal = R.domain.diagonal().norm();
  if (o.spacing > 0.0 && o.spacing < 1e-4 * diagonal) {
    std::ostringstream m;
    m << "must be at least 1e-4 of the domain's diagonal (" << diagonal << "), got " << o.spacing;
    throw InputError("", "spacing", m.str());
  }
  if (D == 3 && o.remesh > 0.0 && o.remesh < 1e-4 * diagonal) {   // likewise: 1e8 triangles and more
    std::ostringstream m;
    m << "must be at least 1e-4 of the domain's diagonal (" << diagonal << "), got " << o.remesh;
    throw InputError("", "remesh", m.str());
  }
  Stage<D> st{input, {}, {}};
  if constexpr (D == 3) drop_repeated_points(st.S, o.plane_tolerance * diagonal);
  double bytes = fields * sampling_memory<D>(R.domain, st.S, o);
  if (fields > 1) bytes += double(make_grid<D>(R.domain, o.resolution).count());
  if (!(bytes <= o.max_memory_mib * double(1 << 20))) {
    std::ostringstream m;
    m << "a " << to_string(o.sampling) << " grid of resolution " << o.resolution << " would need about "
      << bytes / double(1 << 20) << " MiB, over the limit of " << o.max_memory_mib << " MiB (max_memory_mib)";
    throw InputError("", "resolution", m.str());
  }

  auto t = std::chrono::steady_clock::now();
  std::vector<Hyperplane<D>> cuts;
  for (const auto& s : st.S.sections) cuts.push_back(s.hyperplane());
  st.P = partition_domain<D>(R.domain, cuts, o);
  R.timings.partition = seconds_since(t);
  R.timings.cells = int(st.P.cells.size());

  t = std::chrono::steady_clock::now();
  st.B = mesh_cell_boundaries<D>(st.P, st.S, o, warn);
  R.timings.face_meshes = seconds_since(t);
  R.timings.boundary_vertices = std::int64_t(st.B.vertices.size());
  for (const auto& c : st.B.cells) R.timings.boundary_simplices += std::int64_t(c.size());
  return st;
}

// Several labels: every label's field and every sample's label, the shapes of every label and
// of all of them together.
template <int D>
void reconstruct_labels(const Sections<D>& input, const Options& o, Result<D>& R, const WarningCallback& warn) {
  const auto t_start = std::chrono::steady_clock::now();
  std::set<int> labels;
  for (const auto& s : input.sections)
    for (std::size_t c = 0; c < s.contours.size(); ++c) labels.insert(s.label(c));
  labels.erase(0);
  // The regions first: the face meshes hold their boundaries, where contours of different
  // labels that overlap have been resolved and touching ones share their points.
  auto t = std::chrono::steady_clock::now();
  const Box<D> domain = input.domain ? *input.domain : default_domain(input, o.domain_scale);
  const double diagonal = domain.diagonal().norm();
  Sections<D> S = input;
  bool normals = false;
  for (auto& sec : S.sections) {
    normals = normals || !sec.surface_normals.empty();
    sec.surface_normals.clear();
  }
  if (normals) warn("the sections' surface normals are not used with several materials (labels)");
  if constexpr (D == 3) drop_repeated_points(S, o.plane_tolerance * diagonal);
  const LabelRegions<D> regions = label_regions<D>(S, input.source, o.plane_tolerance * diagonal, warn);
  Sections<D> boundaries = regions.boundaries;
  boundaries.domain = domain;
  const double t_regions = seconds_since(t);
  const Stage<D> st = partition_and_mesh<D>(boundaries, o, R, warn, int(labels.size()) + 1);
  R.timings.field = t_regions;

  t = std::chrono::steady_clock::now();
  R.grid = make_grid<D>(R.domain, o.resolution);
  warn_small_contours<D>(st.S, R.grid.spacing, warn);
  const LabelGrid<D> lg = sample_labels<D>(st.P, st.B, regions, R.grid, 1e-12 * diagonal, o, warn, &R.timings.evaluate);
  R.grid = lg.fields[0];   // minus the outside's field: the occupied region's
  for (double& v : R.grid.values) v = -v;
  for (auto& s : R.grid.sign) s = std::int8_t(-s);
  R.timings.interpolation = seconds_since(t);

  t = std::chrono::steady_clock::now();
  R.materials.resize(regions.labels.size());
  if constexpr (D == 2) {
    const std::vector<MultiPolygon2> shapes = marching_triangles(lg, &R.polygons, warn);
    curves_of(R);
    for (std::size_t l = 0; l < shapes.size(); ++l) {
      R.materials[l].polygons = shapes[l];
      curves_of(R.materials[l]);
    }
  } else {
    TriangleMesh all;
    const std::vector<TriangleMesh> shapes = marching_tetrahedra(lg, &all);
    R.V = all.V;
    R.F = all.F;
    R.N = all.N;
    for (std::size_t l = 0; l < shapes.size(); ++l) {
      R.materials[l].V = shapes[l].V;
      R.materials[l].F = shapes[l].F;
      R.materials[l].N = shapes[l].N;
    }
  }
  for (std::size_t l = 0; l < regions.labels.size(); ++l) {
    R.materials[l].label = regions.labels[l];
    if (R.materials[l].V.rows() == 0)
      warn("label " + std::to_string(regions.labels[l]) + " has contours but its reconstruction is empty: the grid (spacing " +
           std::to_string(R.grid.spacing) + ") is too coarse for it; raise the resolution");
  }
  R.timings.extraction = seconds_since(t);
  R.timings.total = seconds_since(t_start);
}

// The field sampled on the grid, with what it was built on (in 2D the conforming extraction
// meshes every cell from its face meshes and their data).
template <int D>
struct Sampled {
  Stage<D> st;
  BoundaryField<D> field;
  std::vector<CellBoundary<D>> cells;
};

template <int D>
Sampled<D> sample_stage(const Sections<D>& input, const Options& o, Result<D>& R, const WarningCallback& warn) {
  const auto t_start = std::chrono::steady_clock::now();
  Sampled<D> s{partition_and_mesh<D>(input, o, R, warn), {}, {}};
  const double diagonal = R.domain.diagonal().norm();

  auto t = std::chrono::steady_clock::now();
  s.field = boundary_field<D>(s.st.P, s.st.B, s.st.S, o, warn);
  s.cells = cell_boundaries_with_field<D>(s.st.B, s.field);
  if (o.interpolation == Interpolation::across) assign_across_directions<D>(s.st.P, s.cells);
  R.timings.field = seconds_since(t);

  t = std::chrono::steady_clock::now();
  R.grid = make_grid<D>(R.domain, o.resolution);
  if (o.extraction == Extraction::grid) warn_small_contours<D>(s.st.S, R.grid.spacing, warn);
  sample_grid<D>(s.st.P, s.cells, s.st.S, R.grid, 1e-12 * diagonal, o, &R.timings.evaluate);
  R.timings.interpolation = seconds_since(t);
  R.timings.total = seconds_since(t_start);
  return s;
}

// CGAL's isotropic remeshing to edge length L leaves about 2.8 A / L² triangles on an area A
// (its edges end between 4/5 and 4/3 of L; equilateral ones would give 2.3) and holds about 300
// bytes per triangle (a sphere: 562 000 triangles, 167 MiB more), 400 with the output's arrays.
// Refused before the remeshing runs for minutes and runs out of memory.
void check_remesh_memory(const TriangleMesh& m, const Options& o) {
  double area = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Vec<3> a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  const double per_triangle = 400.0, limit = o.max_memory_mib * double(1 << 20);
  const double triangles = 2.9 * area / (o.remesh * o.remesh);
  if (triangles * per_triangle <= limit) return;
  std::ostringstream msg;
  msg << "an edge length of " << o.remesh << " gives about " << triangles << " triangles on this surface (area "
      << area << "), about " << triangles * per_triangle / double(1 << 20) << " MiB, over the limit of "
      << o.max_memory_mib << " MiB (max_memory_mib); the shortest edge within it is about "
      << std::sqrt(2.9 * area * per_triangle / limit);
  throw InputError("", "remesh", msg.str());
}

}  // namespace

template <int D>
Result<D> sample_field(const Sections<D>& input, const Options& o) {
  Sections<D> S = input;
  const Vec<D> c = working_origin<D>(S, o.domain_scale);
  translate<D>(S, -c);
  Result<D> R;
  sample_stage<D>(S, o, R, collect(R.warnings, o.warning));
  translate<D>(R, c);
  return R;
}

template <int D>
Result<D> reconstruct(const Sections<D>& input, const Options& o) {
  check_options(o);
  std::vector<std::string> early;
  const WarningCallback warn = collect(early, o.warning);
  if (o.interpolation == Interpolation::across && o.backend == Backend::opencl)
    warn("interpolation across is evaluated on the CPU: the OpenCL backend is not used");
  Sections<D> S = input;
  merge_duplicate_sections<D>(S, S.source, o, warn);
  validate_sections<D>(S, S.source, o, warn);
  if (D == 2 && o.contour_tolerance > 0.0)
    throw InputError("", "contour_tolerance", "is for contours on planes (3D): an interval has only its two ends");
  if constexpr (D == 3) thin_or_warn(S, o, warn);
  if (o.remesh > 0.0 && (D == 2 || has_labels(S)))
    throw InputError("", "remesh", D == 2 ? "is for surfaces (3D): a curve is not remeshed"
                                          : "is not available with several materials (labels): their shared interfaces would part");
  const Vec<D> c = working_origin<D>(S, o.domain_scale);
  translate<D>(S, -c);
  if (has_labels(S)) {
    Result<D> R;
    R.warnings = early;
    reconstruct_labels<D>(S, o, R, collect(R.warnings, o.warning));
    translate<D>(R, c);
    return R;
  }
  Result<D> R;
  R.warnings = early;
  const WarningCallback later = collect(R.warnings, o.warning);
  const Sampled<D> s = sample_stage<D>(S, o, R, later);

  const auto t = std::chrono::steady_clock::now();
  bool empty = false;
  if constexpr (D == 2) {
    R.polygons = o.extraction == Extraction::conforming
                     ? conforming_extraction_2(s.st.P, s.st.B, s.field, s.cells, R.grid,
                                               1e-12 * R.domain.diagonal().norm(), o, o.keep_unsupported, later,
                                               nullptr, &R.timings.evaluate)
                     : marching_squares(R.grid, 0.0, later);
    curves_of(R);
    empty = R.polygons.empty();
  } else {
    ConformingStats cs;
    const TriangleMesh m = o.extraction == Extraction::conforming
                               ? conforming_extraction_3(s.st.S, R.grid, o.keep_unsupported, later, &cs, o.threads)
                               : marching_cubes(R.grid, 0.0, o.threads);
    if (cs.fell_back) warn_small_contours<D>(s.st.S, R.grid.spacing, later);   // marching cubes may lose them
    const TriangleMesh* out = &m;
    TriangleMesh remeshed;
    if (o.remesh > 0.0 && m.F.rows() > 0) {
      check_remesh_memory(m, o);
      RemeshStats rs;
      remeshed = remesh_holding_contours(m, s.st.S, o.remesh, 1e-9 * R.domain.diagonal().norm(), &rs);
      if (rs.flat_triangles)
        later("the remeshing left " + std::to_string(rs.flat_triangles) +
              " triangle(s) lying in a plane; the mesh is given as extracted, not remeshed");
      else
        out = &remeshed;
      if (rs.low_patches) {
        std::ostringstream msg;
        msg << "the remeshing kept " << rs.low_patches << " of " << rs.patches << " patches (" << 100.0 * rs.low_area
            << " % of the area) as extracted: they rise less than the edge length (" << o.remesh
            << ") from the planes, and would collapse into them" << (rs.low_patches == rs.patches ? "; nothing was remeshed" : "");
        later(msg.str());
      }
    }
    R.V = out->V;
    R.F = out->F;
    R.N = out->N;
    empty = m.F.rows() == 0;
  }
  R.timings.extraction = seconds_since(t);
  R.timings.total += R.timings.extraction;
  if (empty && has_contours(S)) {
    std::ostringstream m;
    m << "the reconstruction is empty although the sections have contours: the grid (spacing " << R.grid.spacing
      << ") is too coarse for them; raise the resolution";
    later(m.str());
  }
  translate<D>(R, c);
  return R;
}

template Result<2> sample_field<2>(const Sections<2>&, const Options&);
template Result<3> sample_field<3>(const Sections<3>&, const Options&);
template Result<2> reconstruct<2>(const Sections<2>&, const Options&);
template Result<3> reconstruct<3>(const Sections<3>&, const Options&);

}  // namespace xsr
