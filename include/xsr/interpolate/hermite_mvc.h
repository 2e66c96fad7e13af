// Interpolation of values f_i and gradients g_i given at boundary vertices (docs/method.md):
//   hermite: F(x) = sum_i mu_i (f_i + g_i . (x - v_i)),  mu_i = G(lambda_i) / sum_j G(lambda_j)
//   linear:  F(x) = sum_i lambda_i f_i                    (plain mean value interpolation)
// lambda are mean value coordinates; G is Langer & Seidel's lift (mvc_element.h).
#pragma once
#include "xsr/interpolate/mean_value_coordinates.h"
#include "xsr/options.h"

namespace xsr {

// One cell's closed boundary with its data: the evaluator's unit of work.
template <int D>
struct CellBoundary {
  BoundaryVertices<D> V;     // #V by D vertex positions
  BoundarySimplices<D> F;    // #F by D boundary simplices, outward oriented
  Eigen::VectorXd f;         // #V values
  BoundaryVertices<D> G;     // #V by D gradients
  std::vector<double> far;   // 3D: F's far-field records (far_records); empty: every simplex exact
  Vec<D> across = Vec<D>::Zero();  // Interpolation::across: the cell's direction
                                   // (hermite_across.h); 0: mean-value
};


// F(x) from coordinates lambda (#V) of x. Affine functions are reproduced exactly.
template <int D>
double interpolate_from_coordinates(const CellBoundary<D>& c, const Vec<D>& x,
                                    const Eigen::VectorXd& lambda, Interpolation how) {
  if (how == Interpolation::linear) return lambda.dot(c.f);
  double num = 0.0, den = 0.0;
  for (int i = 0; i < lambda.size(); ++i) {
    if (lambda[i] == 0.0) continue;
    const double mu = element::xsr_hermite_lift(lambda[i]);
    num += mu * (c.f[i] + c.G.row(i).dot(x - c.V.row(i).transpose()));
    den += mu;
  }
  return den > 0.0 ? num / den : lambda.dot(c.f);
}

// F(x) for one point; NaN if x has no coordinates. far_field as in mean_value_coordinates.
template <int D>
double hermite_mvc(const CellBoundary<D>& c, const Vec<D>& x, Interpolation how, double eps,
                   Eigen::VectorXd& scratch, double far_field = 0.0) {
  const bool has_far = D == 3 && c.far.size() == std::size_t(c.F.rows()) * XSR_FAR_RECORD;
  if (!mean_value_coordinates<D>(c.V, c.F, x, scratch, eps, far_field, has_far ? c.far.data() : nullptr))
    return std::nan("");
  return interpolate_from_coordinates<D>(c, x, scratch, how);
}

}  // namespace xsr
