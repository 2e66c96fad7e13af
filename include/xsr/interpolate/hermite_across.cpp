#include "xsr/interpolate/hermite_across.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace xsr {
namespace {

template <int D> using Projected = Eigen::Matrix<double, D - 1, 1>;

// Linear coordinates of q in the projected simplex s (D of them).
template <int D>
Eigen::Matrix<double, D, 1> projected_coordinates(const AcrossTables<D>& t, const CellBoundary<D>& c, int s,
                                                  const Projected<D>& q) {
  Eigen::Matrix<double, D, 1> l;
  const Projected<D>& a = t.projected[std::size_t(c.F(s, 0))];
  const Projected<D>& b = t.projected[std::size_t(c.F(s, 1))];
  if constexpr (D == 2) {
    const double len = b[0] - a[0];
    l[1] = len != 0.0 ? (q[0] - a[0]) / len : 0.5;
    l[0] = 1.0 - l[1];
  } else {
    const Projected<D>& e = t.projected[std::size_t(c.F(s, 2))];
    const auto cross = [](const Projected<D>& u, const Projected<D>& v) { return u[0] * v[1] - u[1] * v[0]; };
    const double det = cross(b - a, e - a);
    if (det == 0.0) return Eigen::Matrix<double, D, 1>::Constant(1.0 / 3.0);
    l[1] = cross(q - a, e - a) / det;
    l[2] = cross(b - a, q - a) / det;
    l[0] = 1.0 - l[1] - l[2];
  }
  return l;
}

// The bucket of q (clamped to the grid), as one index.
template <int D>
int bucket_of(const AcrossTables<D>& t, const Projected<D>& q) {
  int index = 0, stride = 1;
  for (int a = 0; a < D - 1; ++a) {
    const double k = std::floor((q[a] - t.lo[a]) / t.size);   // clamped (NaN to 0) before it is an int
    index += int(k >= 0.0 ? std::min(k, double(t.count[a] - 1)) : 0.0) * stride;
    stride *= t.count[a];
  }
  return index;
}

// The face data where the line through x along d meets sheet k (q: x projected): the value F,
// the slope d . g and the signed distance t along d from x.
template <int D>
bool face_data(const CellBoundary<D>& c, const AcrossTables<D>& t, int k, const Vec<D>& x, const Projected<D>& q,
               double& F, double& slope, double& along) {
  const Vec<D>& d = t.d;
  const int b = bucket_of<D>(t, q);
  int best = -1;
  double best_min = -std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, D, 1> lambda;
  auto test = [&](int s) {
    const Eigen::Matrix<double, D, 1> l = projected_coordinates<D>(t, c, s, q);
    if (l.minCoeff() > best_min) { best_min = l.minCoeff(); best = s; lambda = l; }
  };
  for (int i = t.start[k][std::size_t(b)]; i < t.start[k][std::size_t(b) + 1]; ++i) test(t.simplices[k][std::size_t(i)]);
  if (best < 0 || best_min < -1e-9) {  // only beside the sheet's outline, where rounding put q
    const std::size_t all = t.start[k].size() - 2;   // the last range holds the whole sheet
    for (int i = t.start[k][all]; i < t.start[k][all + 1]; ++i) test(t.simplices[k][std::size_t(i)]);
  }
  if (best < 0) return false;
  lambda = lambda.cwiseMax(0.0);
  lambda /= lambda.sum();
  Vec<D> p = Vec<D>::Zero();
  for (int j = 0; j < D; ++j) p += lambda[j] * c.V.row(c.F(best, j)).transpose();
  double num = 0.0, den = 0.0, s = 0.0;
  for (int j = 0; j < D; ++j) {
    if (lambda[j] == 0.0) continue;
    const int v = c.F(best, j);
    const double mu = element::xsr_hermite_lift(lambda[j]);
    num += mu * (c.f[v] + c.G.row(v).dot(p - c.V.row(v).transpose()));
    s += mu * c.G.row(v).dot(d);
    den += mu;
  }
  F = num / den;
  slope = s / den;
  along = d.dot(p - x);
  return true;
}

}  // namespace

template <int D>
std::vector<Vec<D>> across_directions(const Partition<D>& P) {
  std::vector<Vec<D>> out(P.cells.size(), Vec<D>::Zero());
  for (std::size_t c = 0; c < P.cells.size(); ++c) {
    Eigen::Matrix<double, D, D> scatter = Eigen::Matrix<double, D, D>::Zero();
    Vec<D> first = Vec<D>::Zero();
    bool parallel = true;
    for (const auto& face : P.cells[c].faces) {
      if (!P.is_cut(face.plane)) continue;
      const Vec<D> n = P.hyperplanes[std::size_t(face.plane)].normal().normalized();
      if (first.isZero()) first = n;
      else parallel = parallel && (n - n.dot(first) * first).norm() < 1e-9;
      double measure = 0.0;   // the face's length (2D) or area (3D; a convex polygon, as a fan)
      const Vec<D>& o = P.vertices[std::size_t(face.vertices[0])];
      if constexpr (D == 2) {
        measure = (P.vertices[std::size_t(face.vertices[1])] - o).norm();
      } else {
        Vec<3> twice = Vec<3>::Zero();
        for (std::size_t i = 1; i + 1 < face.vertices.size(); ++i)
          twice += (P.vertices[std::size_t(face.vertices[i])] - o).cross(P.vertices[std::size_t(face.vertices[i + 1])] - o);
        measure = 0.5 * twice.norm();
      }
      scatter += measure * n * n.transpose();
    }
    if (first.isZero()) continue;
    if (parallel) {   // a stack's cell: exactly the planes' normal
      out[c] = first;
      continue;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> principal(scatter);
    Vec<D> d = principal.eigenvectors().col(D - 1);   // eigenvalues ascend
    if (d.dot(first) < 0.0) d = -d;
    out[c] = d.normalized();
  }
  return out;
}

template <int D>
void assign_across_directions(const Partition<D>& P, std::vector<CellBoundary<D>>& cells) {
  const std::vector<Vec<D>> d = across_directions<D>(P);
  for (std::size_t c = 0; c < cells.size() && c < d.size(); ++c) cells[c].across = d[c];
}

template <int D>
AcrossTables<D> across_tables(const CellBoundary<D>& c) {
  AcrossTables<D> t;
  t.d = c.across.normalized();
  const Vec<D>& d = t.d;
  if constexpr (D == 2) {
    t.basis << -d[1], d[0];
  } else {
    int least = 0;
    d.cwiseAbs().minCoeff(&least);
    const Vec<3> u = (Vec<3>::Unit(least) - d[least] * d).normalized();
    t.basis.row(0) = u.transpose();
    t.basis.row(1) = d.cross(u).transpose();
  }
  const int nv = int(c.V.rows());
  t.projected.resize(std::size_t(nv));
  Projected<D> lo = Projected<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec<D> centre = Vec<D>::Zero();
  for (int i = 0; i < nv; ++i) {
    t.projected[std::size_t(i)] = t.basis * c.V.row(i).transpose();
    lo = lo.cwiseMin(t.projected[std::size_t(i)]);
    hi = hi.cwiseMax(t.projected[std::size_t(i)]);
    centre += c.V.row(i).transpose();
  }
  centre /= std::max(1, nv);

  // Sheets: a simplex's normal, turned away from the (convex) cell's centre, against d.
  std::vector<int> sheet[2];
  for (int s = 0; s < c.F.rows(); ++s) {
    Vec<D> n, mid = Vec<D>::Zero();
    for (int j = 0; j < D; ++j) mid += c.V.row(c.F(s, j)).transpose() / double(D);
    const Vec<D> a = c.V.row(c.F(s, 0)).transpose(), b = c.V.row(c.F(s, 1)).transpose();
    if constexpr (D == 2) n = Vec<2>(b[1] - a[1], a[0] - b[0]);
    else n = (b - a).cross(Vec<3>(c.V.row(c.F(s, 2)).transpose()) - a);
    if (n.norm() == 0.0) continue;
    if (n.dot(mid - centre) < 0.0) n = -n;
    const double cosine = n.normalized().dot(d);
    if (cosine < -1e-9) sheet[0].push_back(s);
    else if (cosine > 1e-9) sheet[1].push_back(s);
  }

  // About one bucket per simplex of the larger sheet.
  const Projected<D> extent = (hi - lo).cwiseMax(1e-300);
  const double n = double(std::max<std::size_t>({1, sheet[0].size(), sheet[1].size()}));
  t.size = std::pow(extent.prod() / n, 1.0 / double(D - 1));
  if (!(t.size > 0.0)) t.size = extent.maxCoeff();
  int buckets = 1;
  for (int a = 0; a < D - 1; ++a) {
    t.count[a] = int(std::clamp(std::ceil(extent[a] / t.size), 1.0, 1024.0));   // clamped before it is an int
    buckets *= t.count[a];
  }
  t.lo = lo;
  for (int k = 0; k < 2; ++k) {
    std::vector<std::vector<int>> in(static_cast<std::size_t>(buckets));
    for (int s : sheet[k]) {
      Projected<D> slo = t.projected[std::size_t(c.F(s, 0))], shi = slo;
      for (int j = 1; j < D; ++j) {
        slo = slo.cwiseMin(t.projected[std::size_t(c.F(s, j))]);
        shi = shi.cwiseMax(t.projected[std::size_t(c.F(s, j))]);
      }
      const int b0 = bucket_of<D>(t, slo), b1 = bucket_of<D>(t, shi);
      if constexpr (D == 2) {
        for (int b = b0; b <= b1; ++b) in[std::size_t(b)].push_back(s);
      } else {
        for (int y = b0 / t.count[0]; y <= b1 / t.count[0]; ++y)
          for (int x = b0 % t.count[0]; x <= b1 % t.count[0]; ++x) in[std::size_t(y * t.count[0] + x)].push_back(s);
      }
    }
    t.start[k].assign(std::size_t(buckets) + 1, 0);
    for (int b = 0; b < buckets; ++b) {
      t.start[k][std::size_t(b) + 1] = t.start[k][std::size_t(b)] + int(in[std::size_t(b)].size());
      t.simplices[k].insert(t.simplices[k].end(), in[std::size_t(b)].begin(), in[std::size_t(b)].end());
    }
    // The fallback scan in face_data reads every simplex of the sheet once: keep them last.
    t.simplices[k].insert(t.simplices[k].end(), sheet[k].begin(), sheet[k].end());
    t.start[k].push_back(t.start[k].back() + int(sheet[k].size()));
  }
  return t;
}

template <int D>
double hermite_across(const CellBoundary<D>& c, const AcrossTables<D>& t, const Vec<D>& x) {
  const Projected<D> q = t.basis * x;
  double F0, m0, a0, F1, m1, a1;
  if (!face_data<D>(c, t, 0, x, q, F0, m0, a0) || !face_data<D>(c, t, 1, x, q, F1, m1, a1)) return std::nan("");
  const double t0 = std::max(0.0, -a0), H = t0 + std::max(0.0, a1);
  if (!(H > 0.0)) return F0;
  const double s = t0 / H, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * F0 + (3 * s2 - 2 * s3) * F1 + H * ((s3 - 2 * s2 + s) * m0 + (s3 - s2) * m1);
}

template std::vector<Vec<2>> across_directions<2>(const Partition<2>&);
template std::vector<Vec<3>> across_directions<3>(const Partition<3>&);
template void assign_across_directions<2>(const Partition<2>&, std::vector<CellBoundary<2>>&);
template void assign_across_directions<3>(const Partition<3>&, std::vector<CellBoundary<3>>&);
template AcrossTables<2> across_tables<2>(const CellBoundary<2>&);
template AcrossTables<3> across_tables<3>(const CellBoundary<3>&);
template double hermite_across<2>(const CellBoundary<2>&, const AcrossTables<2>&, const Vec<2>&);
template double hermite_across<3>(const CellBoundary<3>&, const AcrossTables<3>&, const Vec<3>&);

}  // namespace xsr
