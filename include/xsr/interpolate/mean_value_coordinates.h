// Mean value coordinates of a point with respect to a closed boundary (docs/method.md):
// Floater's for polygons (D = 2), Ju, Schaefer & Warren's for closed triangle meshes (D = 3).
#pragma once
#include <cmath>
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

// lambda (#V) = the mean value coordinates of x w.r.t. the boundary (V, F). On the boundary they
// are the simplex's own linear coordinates. eps: an absolute length below which x counts as on a
// vertex (use a tiny fraction of the domain's size). Returns false if x has no coordinates
// (all weights vanish: x outside on a degenerate boundary).
template <int D>
bool mean_value_coordinates(const BoundaryVertices<D>& V, const BoundarySimplices<D>& F,
                            const Vec<D>& x, Eigen::VectorXd& lambda, double eps) {
  lambda.setZero(V.rows());
  double s[D * D], w[D];
  for (int f = 0; f < F.rows(); ++f) {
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
