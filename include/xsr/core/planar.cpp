#include "xsr/core/planar.h"

#include <algorithm>
#include <cmath>

namespace xsr {

void plane_frame(const Vec<3>& n, Vec<3>& u, Vec<3>& v) {
  const int a = std::abs(n.x()) < 0.6 ? 0 : (std::abs(n.y()) < 0.6 ? 1 : 2);
  u = n.cross(Vec<3>::Unit(a)).normalized();
  v = n.cross(u);   // u x v = u x (n x u) = n
}

Points<2> to_frame(const Points<3>& c, const Vec<3>& u, const Vec<3>& v) {
  Points<2> p(c.rows(), 2);
  for (Eigen::Index i = 0; i < c.rows(); ++i) p.row(i) << c.row(i).dot(u.transpose()), c.row(i).dot(v.transpose());
  return p;
}

std::vector<Points<2>> to_frame(const std::vector<Points<3>>& contours, const Vec<3>& u, const Vec<3>& v) {
  std::vector<Points<2>> out;
  out.reserve(contours.size());
  for (const auto& c : contours) out.push_back(to_frame(c, u, v));
  return out;
}

double signed_area(const Points<2>& p) {
  const Eigen::Index n = p.rows();
  if (n == 0) return 0.0;
  const double ox = p(0, 0), oy = p(0, 1);
  double s = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    s += (p(i, 0) - ox) * (p(j, 1) - oy) - (p(j, 0) - ox) * (p(i, 1) - oy);
  }
  return 0.5 * s;
}

bool contains_point(const Points<2>& p, const Vec<2>& q) {
  bool in = false;
  // Edge j -> i; the crossing's x from the edge's end i (the rounding every stage has used).
  for (Eigen::Index i = 0, n = p.rows(), j = n - 1; i < n; j = i++) {
    const double xi = p(i, 0), yi = p(i, 1), xj = p(j, 0), yj = p(j, 1);
    if ((yi > q[1]) != (yj > q[1]) && q[0] < (xj - xi) * (q[1] - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

EvenOddRegion::EvenOddRegion(const std::vector<Points<2>>& rings) {
  for (const Points<2>& p : rings)
    for (Eigen::Index i = 0, n = p.rows(), j = n - 1; i < n; j = i++)
      edges.push_back({p(i, 0), p(i, 1), p(j, 0), p(j, 1)});
  if (edges.empty()) return;
  y_min = y_max = edges[0].yi;
  for (const Edge& e : edges) {
    y_min = std::min(y_min, e.yi);
    y_max = std::max(y_max, e.yi);
  }
  // About two edges per band; fewer bands where long edges would be stored in too many.
  const std::size_t m = edges.size();
  for (bands = int(std::clamp<std::size_t>(m / 2, 1, 1 << 20));; bands = std::max(1, bands / 2)) {
    per_unit = y_max > y_min ? bands / (y_max - y_min) : 0.0;
    if (!std::isfinite(per_unit)) per_unit = 0.0, bands = 1;   // a height range that rounds to nothing
    std::size_t stored = 0;
    for (const Edge& e : edges) stored += std::size_t(band(std::max(e.yi, e.yj)) - band(std::min(e.yi, e.yj)) + 1);
    if (stored <= 8 * m || bands == 1) break;
  }
  first.assign(std::size_t(bands) + 1, 0);
  for (const Edge& e : edges)
    for (int b = band(std::min(e.yi, e.yj)); b <= band(std::max(e.yi, e.yj)); ++b) ++first[std::size_t(b) + 1];
  for (int b = 0; b < bands; ++b) first[std::size_t(b) + 1] += first[std::size_t(b)];
  in_band.resize(first.back());
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (std::size_t k = 0; k < m; ++k)
    for (int b = band(std::min(edges[k].yi, edges[k].yj)); b <= band(std::max(edges[k].yi, edges[k].yj)); ++b)
      in_band[fill[std::size_t(b)]++] = std::uint32_t(k);
}

// Monotone in y, so an edge stored in the bands of its ends' heights is in the band of every
// height between them.
int EvenOddRegion::band(double y) const {
  return int(std::clamp(std::floor((y - y_min) * per_unit), 0.0, double(bands - 1)));
}

bool EvenOddRegion::contains(const Vec<2>& q) const {
  // Beyond the edges' heights no edge has its ends on two sides of q's.
  if (edges.empty() || !(q[1] >= y_min) || !(q[1] < y_max)) return false;
  const int b = band(q[1]);
  bool in = false;
  for (std::size_t k = first[std::size_t(b)]; k < first[std::size_t(b) + 1]; ++k) {
    const Edge& e = edges[in_band[k]];
    if ((e.yi > q[1]) != (e.yj > q[1]) && q[0] < (e.xj - e.xi) * (q[1] - e.yi) / (e.yj - e.yi) + e.xi) in = !in;
  }
  return in;
}

std::vector<std::vector<std::size_t>> containing_rings(const std::vector<Points<2>>& rings) {
  std::vector<std::vector<std::size_t>> out(rings.size());
  for (std::size_t i = 0; i < rings.size(); ++i) {
    if (rings[i].rows() == 0) continue;
    const Vec<2> q = rings[i].row(0).transpose();
    for (std::size_t j = 0; j < rings.size(); ++j)
      if (j != i && rings[j].rows() >= 3 && contains_point(rings[j], q)) out[i].push_back(j);
  }
  return out;
}

std::vector<int> nesting_depths(const std::vector<Points<2>>& rings) {
  const auto containers = containing_rings(rings);
  std::vector<int> depth(rings.size());
  for (std::size_t i = 0; i < rings.size(); ++i) depth[i] = int(containers[i].size());
  return depth;
}

std::vector<std::vector<Vec<3>>> inward_edge_normals(const std::vector<Points<3>>& contours, const Vec<3>& n) {
  Vec<3> u, v;
  plane_frame(n, u, v);
  const std::vector<Points<2>> flat = to_frame(contours, u, v);
  const std::vector<int> depth = nesting_depths(flat);
  std::vector<std::vector<Vec<3>>> out(contours.size());
  for (std::size_t c = 0; c < contours.size(); ++c) {
    const Points<3>& C = contours[c];
    const Eigen::Index m = C.rows();
    // n x t is left of the direction t; the orientation and the nesting say which side is in
    const double side = (signed_area(flat[c]) > 0 ? 1.0 : -1.0) * (depth[c] % 2 == 0 ? 1.0 : -1.0);
    for (Eigen::Index j = 0; j < m; ++j) {
      const Vec<3> t = (C.row((j + 1) % m) - C.row(j)).transpose();
      out[c].push_back(t.norm() > 0 ? Vec<3>(side * n.cross(t).normalized()) : Vec<3>::Zero());
    }
  }
  return out;
}

template <int D>
std::vector<Eigen::Index> distinct_point_rows(const Points<D>& c, double tol) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    if (keep.empty() || (c.row(i) - c.row(keep.back())).norm() > tol) keep.push_back(i);
  while (keep.size() > 1 && (c.row(keep.back()) - c.row(keep.front())).norm() <= tol) keep.pop_back();
  return keep;
}

template <int D>
Points<D> without_repeated_points(const Points<D>& c, double tol) {
  const std::vector<Eigen::Index> keep = distinct_point_rows<D>(c, tol);
  Points<D> p(Eigen::Index(keep.size()), D);
  for (std::size_t i = 0; i < keep.size(); ++i) p.row(Eigen::Index(i)) = c.row(keep[i]);
  return p;
}

template std::vector<Eigen::Index> distinct_point_rows<2>(const Points<2>&, double);
template std::vector<Eigen::Index> distinct_point_rows<3>(const Points<3>&, double);
template Points<2> without_repeated_points<2>(const Points<2>&, double);
template Points<3> without_repeated_points<3>(const Points<3>&, double);

}  // namespace xsr
