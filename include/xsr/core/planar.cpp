#include "xsr/core/planar.h"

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

double signed_area(const Points<2>& p) {
  double s = 0;
  for (Eigen::Index i = 0, n = p.rows(); i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    s += p(i, 0) * p(j, 1) - p(j, 0) * p(i, 1);
  }
  return 0.5 * s;
}

bool contains_point(const Points<2>& p, const Vec<2>& q) {
  bool in = false;
  for (Eigen::Index i = 0, n = p.rows(), j = n - 1; i < n; j = i++) {
    const double yi = p(i, 1), yj = p(j, 1);
    if ((yi > q[1]) != (yj > q[1])) {
      const double x = p(j, 0) + (q[1] - yj) / (yi - yj) * (p(i, 0) - p(j, 0));
      if (q[0] < x) in = !in;
    }
  }
  return in;
}

std::vector<int> nesting_depths(const std::vector<Points<2>>& rings) {
  std::vector<int> depth(rings.size(), 0);
  for (std::size_t i = 0; i < rings.size(); ++i) {
    if (rings[i].rows() == 0) continue;
    const Vec<2> q = rings[i].row(0).transpose();
    for (std::size_t j = 0; j < rings.size(); ++j)
      if (j != i && rings[j].rows() >= 3 && contains_point(rings[j], q)) ++depth[i];
  }
  return depth;
}

template <int D>
Points<D> without_repeated_points(const Points<D>& c, double tol) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < c.rows(); ++i)
    if (keep.empty() || (c.row(i) - c.row(keep.back())).norm() > tol) keep.push_back(i);
  while (keep.size() > 1 && (c.row(keep.back()) - c.row(keep.front())).norm() <= tol) keep.pop_back();
  Points<D> p(keep.size(), D);
  for (std::size_t i = 0; i < keep.size(); ++i) p.row(i) = c.row(keep[i]);
  return p;
}

template Points<2> without_repeated_points<2>(const Points<2>&, double);
template Points<3> without_repeated_points<3>(const Points<3>&, double);

}  // namespace xsr
