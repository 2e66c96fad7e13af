/* Hermite mean value interpolation of one cell's boundary data at a batch of points
 * (docs/method.md, docs/performance.md), the OpenCL twin of the CPU backend: the same
 * per-element functions (mvc_element.h and mvc_element4.h, prepended to this file at build time)
 * in the same order, so both backends compute the same double-precision formulas.
 *
 * Buffers (row-major, as CellBoundary stores them; the cells concatenated, see below):
 *   V   #V by D vertex positions       f   #V values         G  #V by D gradients
 *   F   #F by D vertex indices         X0, X1, X2  the points' coordinates (X2 unused in 2D)
 *   R   #F far-field records (3D, mvc_element.h)
 * 2D (xsr_hermite_mvc_2): one work item per point; its weights w_i accumulate in the global
 * scratch buffer at scratch[i * vs + p * ps] (vertex-major: vs = the row length, ps = 1;
 * point-major: vs = 1, ps = #V), so no per-point private array of #V entries is needed.
 * 3D (xsr_near_3 after the passes of far_field_3.cl, then xsr_far_lift): four points per work
 * item, weights in #V rows of Pp doubles.
 * linear != 0: plain MVC (sum lambda_i f_i); otherwise Hermite with Langer & Seidel's lift.
 * A point without coordinates (all weights vanish) gets NaN, as on the CPU. */

/* Adds simplex k's exact weights for the point x; returns 1 where x lies on it (its weights are
 * then x's coordinates, alone) and the caller stops. */
inline int xsr_add_simplex(const int dim, __global const double* V, const int nv, __global const int* F, const int k,
                           const double* x, const double eps, const int vs, const int o, __global double* scratch) {
  double s[9], w[3];
  int a, i, j;
  for (j = 0; j < dim; ++j)
    for (a = 0; a < dim; ++a) s[j * dim + a] = V[F[k * dim + j] * dim + a] - x[a];
  const int status = dim == 2 ? xsr_mvc_segment(s, w, eps) : xsr_mvc_triangle(s, w, eps);
  if (status == XSR_ON_ELEMENT) {
    /* x lies on this simplex: its own coordinates there are x's coordinates */
    for (i = 0; i < nv; ++i) scratch[i * vs + o] = 0.0;
    for (j = 0; j < dim; ++j) scratch[F[k * dim + j] * vs + o] += w[j];
    return 1;
  }
  if (status == XSR_ACCUMULATE)
    for (j = 0; j < dim; ++j) scratch[F[k * dim + j] * vs + o] += w[j];
  return 0;
}

/* F(x) in 2D from every segment, the weights summed from zero. */
inline double xsr_interpolate_2(__global const double* V, const int nv, __global const int* F, const int nf,
                                __global const double* f, __global const double* G, const double x0,
                                const double x1, const double eps, const int linear, const int vs, const int o,
                                __global double* scratch) {
  const int dim = 2;
  const double x[3] = {x0, x1, 0.0};
  int a, i, k;
  for (i = 0; i < nv; ++i) scratch[i * vs + o] = 0.0;
  for (k = 0; k < nf; ++k)
    if (xsr_add_simplex(dim, V, nv, F, k, x, eps, vs, o, scratch)) break;

  double sum = 0.0;
  for (i = 0; i < nv; ++i) sum += scratch[i * vs + o];
  if (!(fabs(sum) > 0.0) || !isfinite(sum)) return NAN;

  /* lambda_i = w_i / sum, then interpolate_from_coordinates */
  double lin = 0.0, num = 0.0, den = 0.0;
  for (i = 0; i < nv; ++i) {
    const double lambda = scratch[i * vs + o] / sum;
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

/* The cells' data are concatenated: V, f, G from the cell's first vertex v0, F and R from its
 * first simplex f0 (F holds the cell's own vertex ids); the chunk's points X0, X1, X2 and out
 * from xo. */
__kernel void xsr_hermite_mvc_2(__global const double* V, const int v0, const int nv, __global const int* F,
                                const int f0, const int nf, __global const double* f, __global const double* G,
                                __global const double* X0, __global const double* X1, const int xo, const int P,
                                const double eps, const int linear, const int vs, const int ps,
                                __global double* scratch, __global double* out) {
  const int p = (int)get_global_id(0);
  if (p >= P) return; /* the launch is rounded up to whole work groups */
  out[xo + p] = xsr_interpolate_2(V + 2 * v0, nv, F + 2 * f0, nf, f + v0, G + 2 * v0, X0[xo + p], X1[xo + p], eps,
                                  linear, vs, p * ps, scratch);
}

/* 3D: adds the 7-point rule's and the exact weights to lambda (#V rows of Pp; zero, or what the
 * far passes left there), four points per work item: from every triangle (all != 0, with
 * far_field 0: every triangle exact; or near_range[2b] < 0) or from those that may be near some
 * point of the points' block of `block`: near[near_range[2b]] .. near[near_range[2b + 1] - 1],
 * b = nb0 + p / block (local ids; the others are midpoint-rule triangles at every point of the
 * block, listed so by the host). The rules and the exact formula are mvc_element4.h's four-lane
 * forms; lanes on a vertex or inside a triangle take the scalar xsr_add_simplex, and once a
 * lane's point lies on a triangle it takes nothing more. Offsets as above. */
__kernel void xsr_near_3(__global const double* V, const int v0, const int nv, __global const int* F, const int f0,
                         const int nf, __global const double* R, const int all, __global const int* near,
                         __global const int* near_range, const int nb0, const int block,
                         __global const double* X0, __global const double* X1, __global const double* X2,
                         const int xo, const int Pp, const double eps, const double far_field,
                         __global double* lambda) {
  const int q = (int)get_global_id(0), p0 = 4 * q, b = nb0 + p0 / block;
  const int every = all || near_range[2 * b] < 0;
  const int first = every ? 0 : near_range[2 * b], last = every ? nf : near_range[2 * b + 1];
  const double4 x[3] = {vload4(q, X0 + xo), vload4(q, X1 + xo), vload4(q, X2 + xo)};
  double xl[3][4];
  long4 done = (long4)(0);
  int a, j, k, l;
  for (a = 0; a < 3; ++a) vstore4(x[a], 0, xl[a]);
  V += 3 * v0;
  F += 3 * f0;
  R += XSR_FAR_RECORD * f0;
  for (k = first; k < last; ++k) {
    const int t = every ? k : near[k];
    __global const double* r = R + t * XSR_FAR_RECORD;
    long4 within;
    const long4 nearer = ~done & ~xsr_far_tier4(r[0] - x[0], r[1] - x[1], r[2] - x[2], r[3], far_field, &within);
    const long4 rule7 = nearer & within, exact = nearer & ~within;
    if (!any(nearer)) continue;
    double4 s[9], sum[3];
    for (j = 0; j < 3; ++j)
      for (a = 0; a < 3; ++a) s[3 * j + a] = V[F[3 * t + j] * 3 + a] - x[a];
    const long4 special = xsr_near_triangle4(s, rule7, exact, eps, sum);
    if (any(special)) {
      long sp[4], dn[4];
      vstore4(special, 0, sp);
      vstore4(done, 0, dn);
      for (l = 0; l < 4; ++l)
        if (sp[l]) {
          const double xp[3] = {xl[0][l], xl[1][l], xl[2][l]};
          if (xsr_add_simplex(3, V, nv, F, t, xp, eps, Pp, p0 + l, lambda)) dn[l] = -1;
        }
      done = vload4(0, dn);
    }
    for (j = 0; j < 3; ++j) {
      __global double* row = lambda + F[3 * t + j] * Pp;
      vstore4(vload4(q, row) + sum[j], q, row);
    }
  }
}
