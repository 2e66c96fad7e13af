// Interpolation of values f_i and gradients g_i given at boundary vertices (docs/method.md):
//   hermite: F(x) = sum_i mu_i (f_i + g_i . (x - v_i)),  mu_i = G(lambda_i) / sum_j G(lambda_j)
//   linear:  F(x) = sum_i lambda_i f_i                    (plain mean value interpolation)
// lambda are mean value coordinates; G is Langer & Seidel's lift (mvc_element.h). A vertex with
// corner copies (CellBoundary::copy_start) counts once: lambda summed over it and its copies, its
// term their mean weighted by their lambda.
#pragma once
#include <algorithm>
#include <vector>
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
  // Corner copies (3D; empty: none). Rows from copy_start[0] on repeat earlier rows' positions
  // and values with gradients of their own, named by the simplex corners that use them
  // (ContourCorner, cell_boundaries.h); the copies of row p < copy_start[0] are the rows
  // copy_start[p] .. copy_start[p + 1]. A row and its copies are one vertex: its coordinate is
  // their sum, its gradient term their mean weighted by their coordinates.
  std::vector<int> copy_start;
};

// The number of rows that are no copies.
template <int D>
int primary_rows(const CellBoundary<D>& c) {
  return c.copy_start.empty() ? int(c.V.rows()) : c.copy_start[0];
}

// A corner copy: corner `corner` of simplex `simplex`, at row `vertex`, takes the gradient g.
template <int D>
struct CornerCopy {
  int vertex, simplex, corner;
  Vec<D> g;
};

// Appends the copies as rows, grouped by vertex (copy_start), and points their simplex corners
// at them. c must have no copies yet.
template <int D>
void append_corner_copies(CellBoundary<D>& c, std::vector<CornerCopy<D>> copies) {
  if (copies.empty()) return;
  std::stable_sort(copies.begin(), copies.end(),
                   [](const CornerCopy<D>& a, const CornerCopy<D>& b) { return a.vertex < b.vertex; });
  const int n0 = int(c.V.rows()), n = n0 + int(copies.size());
  c.V.conservativeResize(n, D);
  c.G.conservativeResize(n, D);
  c.f.conservativeResize(n);
  c.copy_start.assign(std::size_t(n0) + 1, 0);
  for (int k = 0; k < int(copies.size()); ++k) {
    const CornerCopy<D>& q = copies[std::size_t(k)];
    c.V.row(n0 + k) = c.V.row(q.vertex);
    c.G.row(n0 + k) = q.g.transpose();
    c.f[n0 + k] = c.f[q.vertex];
    c.F(q.simplex, q.corner) = n0 + k;
    ++c.copy_start[std::size_t(q.vertex) + 1];
  }
  c.copy_start[0] = n0;
  for (int i = 0; i < n0; ++i) c.copy_start[std::size_t(i) + 1] += c.copy_start[std::size_t(i)];
}


// F(x) from coordinates lambda (#V) of x. Affine functions are reproduced exactly.
template <int D>
double interpolate_from_coordinates(const CellBoundary<D>& c, const Vec<D>& x,
                                    const Eigen::VectorXd& lambda, Interpolation how) {
  if (how == Interpolation::linear) return lambda.dot(c.f);
  auto h = [&](int i) { return c.f[i] + c.G.row(i).dot(x - c.V.row(i).transpose()); };
  double num = 0.0, den = 0.0;
  const int n0 = primary_rows<D>(c);
  for (int i = 0; i < n0; ++i) {
    const bool copies = !c.copy_start.empty() && c.copy_start[std::size_t(i) + 1] > c.copy_start[std::size_t(i)];
    if (!copies) {
      if (lambda[i] == 0.0) continue;
      const double mu = element::xsr_hermite_lift(lambda[i]);
      num += mu * h(i);
      den += mu;
      continue;
    }
    double l = lambda[i], lh = lambda[i] == 0.0 ? 0.0 : lambda[i] * h(i);
    for (int k = c.copy_start[std::size_t(i)]; k < c.copy_start[std::size_t(i) + 1]; ++k)
      if (lambda[k] != 0.0) { l += lambda[k]; lh += lambda[k] * h(k); }
    if (l == 0.0) continue;
    const double mu = element::xsr_hermite_lift(l);
    num += mu * (lh / l);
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
