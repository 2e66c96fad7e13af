// Mean value coordinates of a point with respect to a closed boundary (docs/method.md):
// Floater's for polygons (D = 2), Ju, Schaefer & Warren's for closed triangle meshes (D = 3).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {
namespace element {
using std::cos; using std::fabs; using std::sqrt;
#include "xsr/interpolate/mvc_element.h"
}  // namespace element

// #V by D vertex positions, #F by D boundary simplices (segments or triangles, consistently
// oriented, closed) as rows of vertex indices.
template <int D> using BoundaryVertices = Eigen::Matrix<double, Eigen::Dynamic, D, Eigen::RowMajor>;
template <int D> using BoundarySimplices = Eigen::Matrix<int, Eigen::Dynamic, D, Eigen::RowMajor>;

// The weights of one boundary simplex (a segment or a triangle) seen from x; see mvc_element.h.
template <int D>
inline int mvc_element(const double* s, double* w, double eps) {
  static_assert(D == 2 || D == 3, "D is 2 or 3");
  if constexpr (D == 2) return element::xsr_mvc_segment(s, w, eps);
  else return element::xsr_mvc_triangle(s, w, eps);
}

// The far-field record (mvc_element.h) of triangle (a, b, c), XSR_FAR_RECORD doubles at r.
inline void far_record(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, double* r) {
  const Vec<3> centroid = (a + b + c) / 3.0, m[3] = {(a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0};
  const Vec<3> area = (b - a).cross(c - a) / 6.0;   // (area vector) / 3
  r[0] = centroid[0]; r[1] = centroid[1]; r[2] = centroid[2];
  r[3] = std::max({(a - b).squaredNorm(), (b - c).squaredNorm(), (c - a).squaredNorm()});
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[4 + 3 * i + k] = m[i][k];
  r[13] = area[0]; r[14] = area[1]; r[15] = area[2];
  r[16] = area.dot(a);
}

// Every triangle's record, F's rows in order (#F * XSR_FAR_RECORD doubles).
inline std::vector<double> far_records(const BoundaryVertices<3>& V, const BoundarySimplices<3>& F) {
  std::vector<double> out(std::size_t(F.rows()) * XSR_FAR_RECORD);
  for (int f = 0; f < F.rows(); ++f)
    far_record(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose(),
               out.data() + std::size_t(f) * XSR_FAR_RECORD);
  return out;
}

// lambda (#V) = the mean value coordinates of x w.r.t. the boundary (V, F). On the boundary they
// are the simplex's own linear coordinates. eps: an absolute length below which x counts as on a
// vertex (use a tiny fraction of the domain's size). Returns false if x has no coordinates
// (all weights vanish: x outside on a degenerate boundary). far_field > 0 with `far` (3D: F's
// far-field records, far_records): triangles whose diameter is below far_field times their
// distance take a quadrature rule (mvc_element.h); otherwise every simplex is summed exactly.
template <int D>
bool mean_value_coordinates(const BoundaryVertices<D>& V, const BoundarySimplices<D>& F,
                            const Vec<D>& x, Eigen::VectorXd& lambda, double eps, double far_field = 0.0,
                            const double* far = nullptr) {
  lambda.setZero(V.rows());
  double s[D * D], w[D];
  if (!far) far_field = 0.0;
  for (int f = 0; f < F.rows(); ++f) {
    if constexpr (D == 3)
      if (far_field > 0.0) {
        const double* r = far + std::size_t(f) * XSR_FAR_RECORD;
        const int tier = element::xsr_far_tier(r[0] - x[0], r[1] - x[1], r[2] - x[2], r[3], far_field);
        if (tier == 1) {
          element::xsr_far_midpoint(r, x[0], x[1], x[2], w);
          for (int j = 0; j < 3; ++j) lambda[F(f, j)] += w[j];
          continue;
        }
        if (tier == 2) {
          for (int j = 0; j < 3; ++j)
            for (int a = 0; a < 3; ++a) s[j * 3 + a] = V(F(f, j), a) - x[a];
          element::xsr_far_rule7(s, w);
          for (int j = 0; j < 3; ++j) lambda[F(f, j)] += w[j];
          continue;
        }
      }
    for (int j = 0; j < D; ++j)
      for (int a = 0; a < D; ++a) s[j * D + a] = V(F(f, j), a) - x[a];
    const int status = mvc_element<D>(s, w, eps);
    if (status == XSR_ON_ELEMENT) {
      lambda.setZero();
      for (int j = 0; j < D; ++j) lambda[F(f, j)] += w[j];
      return true;
    }
    if (status == XSR_ACCUMULATE)
      for (int j = 0; j < D; ++j) lambda[F(f, j)] += w[j];
  }
  const double sum = lambda.sum();
  if (!(std::fabs(sum) > 0.0) || !std::isfinite(sum)) return false;
  lambda /= sum;
  return true;
}

}  // namespace xsr
