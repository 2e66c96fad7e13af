#include "xsr/sections/contour_crossings.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace xsr {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// One edge and the grid cells its bounding box covers.
struct Edge {
  std::size_t ring;
  std::size_t index;
  K::Segment_2 seg;
  int x0, y0, x1, y1;
};

// Do two edges of one ring meet anywhere but at the point consecutive edges share?
bool self_meet(const Edge& a, const Edge& b, std::size_t m) {
  if ((a.index + 1) % m == b.index || (b.index + 1) % m == a.index) {
    // Consecutive: they share a point, and overlap only if they fold back on a line.
    const Edge& first = (a.index + 1) % m == b.index ? a : b;
    const Edge& second = &first == &a ? b : a;
    const K::Point_2& p = first.seg.source();
    const K::Point_2& q = first.seg.target();
    const K::Point_2& s = second.seg.target();
    return CGAL::collinear(p, q, s) && (q - p) * (s - q) < 0;
  }
  return CGAL::do_intersect(a.seg, b.seg);
}

}  // namespace

std::vector<ContourCrossing> contour_crossings(const std::vector<Points<2>>& rings, bool first_per_pair,
                                               std::size_t limit) {
  std::vector<ContourCrossing> out;
  if (limit == 0) return out;
  std::size_t total = 0;
  CGAL::Bbox_2 box;
  for (const auto& r : rings) {
    total += std::size_t(r.rows());
    for (Eigen::Index i = 0; i < r.rows(); ++i) box += K::Point_2(r(i, 0), r(i, 1)).bbox();
  }
  if (total == 0) return out;

  // Candidate edge pairs from a uniform grid over the rings, each pair tested once: in the first
  // cell (lowest x, then y) that both edges' boxes cover.
  const int G = std::clamp(int(std::sqrt(double(total))), 1, 256);
  const double w = std::max(box.xmax() - box.xmin(), 1e-300), h = std::max(box.ymax() - box.ymin(), 1e-300);
  auto cell = [&](double x, double lo, double ext) { return std::clamp(int((x - lo) / ext * G), 0, G - 1); };
  std::vector<Edge> edges;
  edges.reserve(total);
  for (std::size_t c = 0; c < rings.size(); ++c) {
    const Points<2>& r = rings[c];
    const Eigen::Index m = r.rows();
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index j = (i + 1) % m;
      K::Segment_2 s(K::Point_2(r(i, 0), r(i, 1)), K::Point_2(r(j, 0), r(j, 1)));
      const auto b = s.bbox();
      edges.push_back({c, std::size_t(i), s, cell(b.xmin(), box.xmin(), w), cell(b.ymin(), box.ymin(), h),
                       cell(b.xmax(), box.xmin(), w), cell(b.ymax(), box.ymin(), h)});
    }
  }
  std::vector<std::vector<std::size_t>> grid(std::size_t(G) * G);
  for (std::size_t e = 0; e < edges.size(); ++e)
    for (int y = edges[e].y0; y <= edges[e].y1; ++y)
      for (int x = edges[e].x0; x <= edges[e].x1; ++x) grid[std::size_t(y) * G + x].push_back(e);

  std::set<std::pair<std::size_t, std::size_t>> found;   // ring pairs already reported
  for (int y = 0; y < G; ++y)
    for (int x = 0; x < G; ++x) {
      const auto& in = grid[std::size_t(y) * G + x];
      for (std::size_t ia = 0; ia < in.size(); ++ia)
        for (std::size_t ib = ia + 1; ib < in.size(); ++ib) {
          const Edge* a = &edges[in[ia]];
          const Edge* b = &edges[in[ib]];
          if (std::max(a->x0, b->x0) != x || std::max(a->y0, b->y0) != y) continue;
          if (a->ring > b->ring || (a->ring == b->ring && a->index > b->index)) std::swap(a, b);
          const std::pair<std::size_t, std::size_t> pair(a->ring, b->ring);
          if (first_per_pair && found.count(pair)) continue;
          const bool meet = a->ring == b->ring ? self_meet(*a, *b, std::size_t(rings[a->ring].rows()))
                                               : CGAL::do_intersect(a->seg, b->seg);
          if (!meet) continue;
          out.push_back({a->ring, b->ring, a->index, b->index});
          if (out.size() >= limit) return out;
          if (first_per_pair) found.insert(pair);
        }
    }
  return out;
}

}  // namespace xsr
