#include "xsr/interpolate/sample_labels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "xsr/core/geometry_2.h"
#include "xsr/core/planar.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/interpolate/hermite_across.h"
#include "xsr/interpolate/sample_grid.h"

#include <boost/geometry/index/rtree.hpp>

namespace xsr {
namespace {

namespace bgi = boost::geometry::index;
using Box2 = bg::model::box<Point2>;
constexpr double inf = std::numeric_limits<double>::infinity();

// One plane's region boundary: its segments in the plane's frame, each with its inward normal
// (the region lies on the left of its rings: counter-clockwise outer rings, clockwise holes).
struct PlaneSegments {
  Vec<3> u, v;
  std::vector<std::pair<Vec<2>, Vec<2>>> segments;
  std::vector<Vec<2>> inward;
  bgi::rtree<std::pair<Box2, std::size_t>, bgi::quadratic<16>> tree;

  explicit PlaneSegments(const Section<3>& s) {
    plane_frame(s.normal.normalized(), u, v);
    std::vector<std::pair<Box2, std::size_t>> boxes;
    for (const Points<2>& r : to_frame(s.contours, u, v))
      for (Eigen::Index i = 0; i < r.rows(); ++i) {
        const Vec<2> a = r.row(i).transpose(), b = r.row((i + 1) % r.rows()).transpose();
        const Vec<2> t = b - a;
        if (!(t.norm() > 0)) continue;
        boxes.emplace_back(Box2(Point2(std::min(a.x(), b.x()), std::min(a.y(), b.y())),
                                Point2(std::max(a.x(), b.x()), std::max(a.y(), b.y()))),
                           segments.size());
        segments.emplace_back(a, b);
        inward.push_back(Vec<2>(-t.y(), t.x()).normalized());
      }
    tree = decltype(tree)(boxes.begin(), boxes.end());
  }
  // The sum of the inward normals of the segments within tol of x (3D), false if none.
  bool normal_at(const Vec<3>& x, double tol, Vec<3>& n) const {
    const Vec<2> q(x.dot(u), x.dot(v));
    std::vector<std::pair<Box2, std::size_t>> hits;
    tree.query(bgi::intersects(Box2(Point2(q.x() - tol, q.y() - tol), Point2(q.x() + tol, q.y() + tol))),
               std::back_inserter(hits));
    Vec<2> m = Vec<2>::Zero();
    bool found = false;
    for (const auto& h : hits) {
      const auto& [a, b] = segments[h.second];
      const double s = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      if ((a + s * (b - a) - q).norm() > tol) continue;
      m += inward[h.second];
      found = true;
    }
    n = m.x() * u + m.y() * v;
    return found;
  }
};

// A sample's label from what is known of each field there: a value, or a side only (±inf;
// NaN: no value, never the largest). Returns false, with the fields to evaluate in `need`,
// where that does not decide it.
bool decide(const double* v, int n, std::uint8_t& label, std::vector<int>& need) {
  need.clear();
  int plus = -1, positives = 0, best = -1;
  for (int l = 0; l < n; ++l) {
    if (v[l] == inf) { plus = l; ++positives; }
    if (std::isfinite(v[l]) && v[l] > 0) ++positives;
    if (std::isfinite(v[l]) && (best < 0 || v[l] > v[best])) best = l;
  }
  if (positives == 1 && plus >= 0) { label = std::uint8_t(plus); return true; }
  if (positives == 0 && best >= 0 && v[best] >= 0) { label = std::uint8_t(best); return true; }
  if (positives >= 1 && plus < 0) { label = std::uint8_t(best); return true; }   // -inf and NaN lose to a positive value
  for (int l = 0; l < n; ++l)
    if (std::isinf(v[l])) need.push_back(l);
  if (need.empty()) {   // every field known (or NaN), all below 0: the largest
    label = std::uint8_t(best < 0 ? 0 : best);
    return true;
  }
  return false;
}

template <int D>
void evaluate_into(const Partition<D>& P, const std::vector<CellBoundary<D>>& cells, Grid<D>& g,
                   std::vector<std::int64_t>& points, double eps, const Options& o, EvaluateStats* stats) {
  if (points.empty()) return;
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  std::vector<CellBatch> batches = batch_points<D>(P, g, points, o.threads);
  evaluate_points<D>(cells, batches, g, eps, o, stats);
  for (const auto& b : batches)
    for (std::size_t k = 0; k < b.points.size(); ++k) g.set(b.points[k], b.values[k]);
  points.clear();
}

}  // namespace

template <>
CellBoundaries<3> mark_region_contours<3>(const Partition<3>& P, const CellBoundaries<3>& B, const Sections<3>& region,
                                          double tol) {
  CellBoundaries<3> out = B;
  std::vector<PlaneSegments> planes;
  planes.reserve(region.sections.size());
  for (const auto& s : region.sections) planes.emplace_back(s);
  for (std::size_t i = 0; i < B.vertices.size(); ++i) {
    out.on_contour[i] = 0;
    out.contour_normal[i].setZero();
    if (!B.on_contour[i]) continue;
    Vec<3> sum = Vec<3>::Zero();
    for (int p : B.planes[i]) {
      if (!P.is_cut(p)) continue;
      Vec<3> n;
      if (planes[std::size_t(p - P.first_cut)].normal_at(B.vertices[i], tol, n)) {
        out.on_contour[i] = 1;
        sum += n;
      }
    }
    if (sum.norm() > 1e-12) out.contour_normal[i] = sum.normalized();
  }
  return out;
}

template <>
CellBoundaries<2> mark_region_contours<2>(const Partition<2>& P, const CellBoundaries<2>& B, const Sections<2>& region,
                                          double tol) {
  CellBoundaries<2> out = B;
  for (std::size_t i = 0; i < B.vertices.size(); ++i) {
    out.on_contour[i] = 0;
    out.contour_normal[i].setZero();
    if (!B.on_contour[i]) continue;
    Vec<2> sum = Vec<2>::Zero();
    for (int p : B.planes[i]) {
      if (!P.is_cut(p)) continue;
      for (const Points<2>& c : region.sections[std::size_t(p - P.first_cut)].contours)
        for (int e = 0; e < 2; ++e) {
          const Vec<2> end = c.row(e).transpose(), other = c.row(1 - e).transpose();
          if ((end - B.vertices[i]).norm() > tol) continue;
          out.on_contour[i] = 1;
          sum += (other - end).normalized();
        }
    }
    if (sum.norm() > 1e-12) out.contour_normal[i] = sum.normalized();
  }
  return out;
}

template <int D>
LabelGrid<D> sample_labels(const Partition<D>& P, const CellBoundaries<D>& B, const LabelRegions<D>& R,
                           const Grid<D>& grid, double eps, const Options& o, const WarningCallback& warn,
                           EvaluateStats* stats) {
  LabelGrid<D> out;
  out.labels.push_back(0);
  out.labels.insert(out.labels.end(), R.labels.begin(), R.labels.end());
  const int L = int(out.labels.size());
  if (L > 255)
    throw InputError("", "", std::to_string(L - 1) + " labels are used; at most 254 can be reconstructed together");
  const double tol = o.plane_tolerance * P.domain.diagonal().norm();

  // Each label's field, as for a single label; the outside's is minus the occupied region's.
  std::vector<std::vector<CellBoundary<D>>> cells(static_cast<std::size_t>(L));
  out.fields.assign(std::size_t(L), grid);
  for (int l = 0; l < L; ++l) {
    const Sections<D>& region = l == 0 ? R.occupied : R.regions[std::size_t(l - 1)];
    const CellBoundaries<D> marked = mark_region_contours<D>(P, B, region, tol);
    const std::string name = l == 0 ? "the occupied region" : "label " + std::to_string(out.labels[std::size_t(l)]);
    BoundaryField<D> field =
        boundary_field<D>(P, marked, region, o, [&](const std::string& m) { warn(name + ": " + m); });
    if (l == 0) {
      field.f = -field.f;
      for (auto& g : field.g) g = -g;
    }
    cells[std::size_t(l)] = cell_boundaries_with_field<D>(marked, field);
    if (o.interpolation == Interpolation::across) assign_across_directions<D>(P, cells[std::size_t(l)]);
    sample_grid<D>(P, cells[std::size_t(l)], region, out.fields[std::size_t(l)], eps, o, stats);
  }

  // Every sample's label; where the known sides do not decide it, the undecided fields are
  // evaluated there and it is decided again.
  const Grid<D>& g = grid;
  out.label.assign(std::size_t(g.count()), 0);
  std::vector<std::vector<std::int64_t>> need(static_cast<std::size_t>(L));
  std::vector<double> v(static_cast<std::size_t>(L));
  std::vector<int> missing;
  std::vector<std::int64_t> undecided;
  auto values_at = [&](std::int64_t i) {
    for (int l = 0; l < L; ++l) v[std::size_t(l)] = out.fields[std::size_t(l)].value(i);
  };
  for (std::int64_t i = 0; i < g.count(); ++i) {
    values_at(i);
    if (!decide(v.data(), L, out.label[std::size_t(i)], missing)) {
      undecided.push_back(i);
      for (int l : missing) need[std::size_t(l)].push_back(i);
    }
  }
  for (int l = 0; l < L; ++l) evaluate_into<D>(P, cells[std::size_t(l)], out.fields[std::size_t(l)], need[std::size_t(l)], eps, o, stats);
  for (std::int64_t i : undecided) {
    values_at(i);
    decide(v.data(), L, out.label[std::size_t(i)], missing);
  }

  // Both fields at both ends of every Kuhn edge between two labels.
  using Index = typename Grid<D>::Index;
  constexpr int corners = 1 << D;
  for_each_mixed_cube<D>(out, [&](const Index& lo) {
    std::int64_t id[corners];
    int lab[corners];
    for (int c = 0; c < corners; ++c) {
      Index p;
      bool in = true;
      for (int a = 0; a < D; ++a) {
        p[a] = lo[a] + ((c >> a) & 1);
        in = in && p[a] >= 0 && p[a] < g.size[a];
      }
      id[c] = in ? g.index(p) : -1;
      lab[c] = in ? out.label[std::size_t(id[c])] : 0;
    }
    for (int a = 0; a < corners; ++a)
      for (int b = a + 1; b < corners; ++b) {
        if ((a & b) != a || lab[a] == lab[b]) continue;   // Kuhn edges join a corner to one whose bits contain its bits
        for (int end : {a, b})
          if (id[end] >= 0)
            for (int l : {lab[a], lab[b]})
              if (!std::isfinite(out.fields[std::size_t(l)].value(id[end]))) need[std::size_t(l)].push_back(id[end]);
      }
  });
  for (int l = 0; l < L; ++l) evaluate_into<D>(P, cells[std::size_t(l)], out.fields[std::size_t(l)], need[std::size_t(l)], eps, o, stats);
  return out;
}

template LabelGrid<2> sample_labels<2>(const Partition<2>&, const CellBoundaries<2>&, const LabelRegions<2>&,
                                       const Grid<2>&, double, const Options&, const WarningCallback&, EvaluateStats*);
template LabelGrid<3> sample_labels<3>(const Partition<3>&, const CellBoundaries<3>&, const LabelRegions<3>&,
                                       const Grid<3>&, double, const Options&, const WarningCallback&, EvaluateStats*);

}  // namespace xsr
