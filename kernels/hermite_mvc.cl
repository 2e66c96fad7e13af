/* Hermite mean value interpolation of one cell's boundary data at a batch of points
 * (docs/method.md), the OpenCL twin of hermite_mvc.h: the same loop over boundary simplices, the
 * same per-element functions (mvc_element.h, prepended to this file at build time), the same
 * order of summation, so both backends compute the same double-precision formulas.
 *
 * One work item per point p of a launch of P points. The weights w_i of p are accumulated in
 * the global scratch buffer (#V * P doubles; layout in xsr_interpolate), so no per-point
 * private array of #V entries is needed.
 *
 * Buffers (row-major, as CellBoundary stores them):
 *   V   #V by D vertex positions       f   #V values         G  #V by D gradients
 *   F   #F by D vertex indices         X   P by D points     out  P results
 *   scratch  at least #V * P doubles
 * point_major: the scratch layout (see xsr_interpolate).
 * R   #F far-field records (3D, mvc_element.h), read only when far_field > 0.
 * far_field: 3D, the far-field tolerance (0 = exact).
 * linear != 0: plain MVC (sum lambda_i f_i); otherwise Hermite with Langer & Seidel's lift.
 * A point without coordinates (all weights vanish) gets NaN, as on the CPU. */

inline double xsr_interpolate(const int dim, __global const double* V, const int nv, __global const int* F,
                              const int nf, __global const double* f, __global const double* G,
                              __global const double* R, __global const double* X, const int P, const double eps,
                              const double far_field, const int linear, const int point_major,
                              __global double* scratch, const int p) {
  double x[3], s[9], w[3];
  int a, i, j, k;
  /* w_i of point p at scratch[i * vs + ps]: vertex-major (vs = P, ps = p) on GPUs, where
   * neighbouring work items then touch neighbouring words; point-major (vs = 1, ps = p * nv) on
   * CPU devices, where a work item runs alone through its loop and wants its own cache lines. */
  const int vs = point_major ? 1 : P, ps = point_major ? p * nv : p;
  for (a = 0; a < dim; ++a) x[a] = X[p * dim + a];
  for (i = 0; i < nv; ++i) scratch[i * vs + ps] = 0.0;

  for (k = 0; k < nf; ++k) {
    /* the far field, as on the CPU (mean_value_coordinates.h) */
    const int tier = dim == 3 && far_field > 0.0
                         ? xsr_far_tier(R[k * XSR_FAR_RECORD] - x[0], R[k * XSR_FAR_RECORD + 1] - x[1],
                                        R[k * XSR_FAR_RECORD + 2] - x[2], R[k * XSR_FAR_RECORD + 3], far_field)
                         : 0;
    if (tier == 1) {
      xsr_far_midpoint(R + k * XSR_FAR_RECORD, x[0], x[1], x[2], w);
      for (j = 0; j < 3; ++j) scratch[F[k * 3 + j] * vs + ps] += w[j];
      continue;
    }
    for (j = 0; j < dim; ++j)
      for (a = 0; a < dim; ++a) s[j * dim + a] = V[F[k * dim + j] * dim + a] - x[a];
    if (tier == 2) {
      xsr_far_rule7(s, w);
      for (j = 0; j < 3; ++j) scratch[F[k * 3 + j] * vs + ps] += w[j];
      continue;
    }
    const int status = dim == 2 ? xsr_mvc_segment(s, w, eps) : xsr_mvc_triangle(s, w, eps);
    if (status == XSR_ON_ELEMENT) {
      /* x lies on this simplex: its own coordinates there are x's coordinates */
      for (i = 0; i < nv; ++i) scratch[i * vs + ps] = 0.0;
      for (j = 0; j < dim; ++j) scratch[F[k * dim + j] * vs + ps] += w[j];
      break;
    }
    if (status == XSR_ACCUMULATE)
      for (j = 0; j < dim; ++j) scratch[F[k * dim + j] * vs + ps] += w[j];
  }

  double sum = 0.0;
  for (i = 0; i < nv; ++i) sum += scratch[i * vs + ps];
  if (!(fabs(sum) > 0.0) || !isfinite(sum)) return NAN;

  /* lambda_i = w_i / sum, then interpolate_from_coordinates */
  double lin = 0.0, num = 0.0, den = 0.0;
  for (i = 0; i < nv; ++i) {
    const double lambda = scratch[i * vs + ps] / sum;
    lin += lambda * f[i];
    if (linear || lambda == 0.0) continue;
    const double mu = xsr_hermite_lift(lambda);
    double dot = 0.0;
    for (a = 0; a < dim; ++a) dot += G[i * dim + a] * (x[a] - V[i * dim + a]);
    num += mu * (f[i] + dot);
    den += mu;
  }
  if (linear) return lin;
  return den > 0.0 ? num / den : lin;
}

__kernel void xsr_hermite_mvc_2(__global const double* V, const int nv, __global const int* F, const int nf,
                                __global const double* f, __global const double* G, __global const double* R,
                                __global const double* X,
                                const int P, const double eps, const double far_field, const int linear,
                                const int point_major, __global double* scratch, __global double* out) {
  const int p = (int)get_global_id(0);
  if (p >= P) return; /* the launch is rounded up to whole work groups */
  out[p] = xsr_interpolate(2, V, nv, F, nf, f, G, R, X, P, eps, far_field, linear, point_major, scratch, p);
}

__kernel void xsr_hermite_mvc_3(__global const double* V, const int nv, __global const int* F, const int nf,
                                __global const double* f, __global const double* G, __global const double* R,
                                __global const double* X,
                                const int P, const double eps, const double far_field, const int linear,
                                const int point_major, __global double* scratch, __global double* out) {
  const int p = (int)get_global_id(0);
  if (p >= P) return;
  out[p] = xsr_interpolate(3, V, nv, F, nf, f, G, R, X, P, eps, far_field, linear, point_major, scratch, p);
}
