/* Hermite mean value interpolation of one cell's boundary data at a batch of points
 * (docs/method.md), the OpenCL twin of hermite_mvc.h: the same loop over boundary simplices and
 * the same per-element functions (mvc_element.h, prepended to this file at build time), so both
 * backends compute the same double-precision formulas.
 *
 * One work item per point p of a launch of P points. The weights w_i of p are accumulated in
 * the global scratch buffer at scratch[i * vs + p * ps] (vertex-major: vs = the row length,
 * ps = 1; point-major: vs = 1, ps = #V), so no per-point private array of #V entries is needed.
 *
 * Buffers (row-major, as CellBoundary stores them):
 *   V   #V by D vertex positions       f   #V values         G  #V by D gradients
 *   F   #F by D vertex indices         X0, X1, X2  the points' coordinates (X2 unused in 2D)
 *   out P results
 * R   #F far-field records (3D, mvc_element.h), read only when far_field > 0.
 * far_field: 3D, the far-field tolerance (0 = exact). When it is positive, the midpoint-rule
 *   triangles' weights are already in scratch (far_field_3.cl): this kernel adds the 7-point
 *   rule's and the exact ones.
 * linear != 0: plain MVC (sum lambda_i f_i); otherwise Hermite with Langer & Seidel's lift.
 * A point without coordinates (all weights vanish) gets NaN, as on the CPU. */

/* Adds simplex k's weights for the point x; returns 1 where x lies on it (its weights are then
 * x's coordinates, alone) and the caller stops. Tier 1 of the far field is summed elsewhere
 * (far_field_3.cl), so far_field > 0 skips it. */
inline int xsr_add_simplex(const int dim, __global const double* V, const int nv, __global const int* F, const int k,
                           __global const double* R, const double* x, const double eps, const double far_field,
                           const int vs, const int o, __global double* scratch) {
  double s[9], w[3];
  int a, i, j;
  /* the far field, as on the CPU (mean_value_coordinates.h) */
  const int tier = dim == 3 && far_field > 0.0
                       ? xsr_far_tier(R[k * XSR_FAR_RECORD] - x[0], R[k * XSR_FAR_RECORD + 1] - x[1],
                                      R[k * XSR_FAR_RECORD + 2] - x[2], R[k * XSR_FAR_RECORD + 3], far_field)
                       : 0;
  if (tier == 1) return 0;
  for (j = 0; j < dim; ++j)
    for (a = 0; a < dim; ++a) s[j * dim + a] = V[F[k * dim + j] * dim + a] - x[a];
  if (tier == 2) {
    xsr_far_rule7(s, w);
    for (j = 0; j < 3; ++j) scratch[F[k * 3 + j] * vs + o] += w[j];
    return 0;
  }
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

/* F(x) from every simplex, the weights summed from zero (no far-field passes). */
inline double xsr_interpolate(const int dim, __global const double* V, const int nv, __global const int* F,
                              const int nf, __global const double* f, __global const double* G,
                              __global const double* R, __global const double* X0, __global const double* X1,
                              __global const double* X2, const double eps, const double far_field, const int linear,
                              const int vs, const int ps, __global double* scratch, const int p) {
  double x[3];
  int a, i, k;
  const int o = p * ps;
  x[0] = X0[p];
  x[1] = X1[p];
  x[2] = dim == 3 ? X2[p] : 0.0;
  for (i = 0; i < nv; ++i) scratch[i * vs + o] = 0.0;
  for (k = 0; k < nf; ++k)
    if (xsr_add_simplex(dim, V, nv, F, k, R, x, eps, far_field, vs, o, scratch)) break;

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
#define XSR_POINT_KERNEL_ARGS                                                                                   \
  __global const double *V, const int v0, const int nv, __global const int *F, const int f0, const int nf,       \
      __global const double *f, __global const double *G, __global const double *R, __global const double *X0,  \
      __global const double *X1, __global const double *X2, const int xo, const int P, const double eps,         \
      const double far_field, const int linear, const int vs, const int ps, __global double *scratch,            \
      __global double *out

#define XSR_POINT_KERNEL_BODY(dim)                                                                              \
  const int p = (int)get_global_id(0);                                                                          \
  if (p >= P) return; /* the launch is rounded up to whole work groups */                                       \
  out[xo + p] = xsr_interpolate(dim, V + dim * v0, nv, F + dim * f0, nf, f + v0, G + dim * v0,                  \
                                R + XSR_FAR_RECORD * f0, X0 + xo, X1 + xo, X2 + xo, eps, far_field, linear, vs, ps, \
                                scratch, p);

/* 2D; 3D takes xsr_near_3 and the far passes (far_field_3.cl). */
__kernel void xsr_hermite_mvc_2(XSR_POINT_KERNEL_ARGS) { XSR_POINT_KERNEL_BODY(2) }

/* Four-lane forms of mvc_element.h's xsr_atan2_nonneg, xsr_mvc_triangle and xsr_far_rule7, for
 * four points at once: the same operations in the same order, so that each lane rounds as the
 * scalar function does (the consistency tests compare both backends). */
inline double4 xsr_atan2_nonneg4(const double4 y, const double4 x) {
  const long4 swap = y > x;
  const double4 t = select(y / x, x / y, swap);
  const int4 k = select((int4)(0), convert_int4(8.0 * t + 0.5), convert_int4(t <= 1.0)); /* NaN: 0 */
  const double4 c = 0.125 * convert_double4(k);
  const double4 r = (t - c) / (1.0 + t * c), r2 = r * r;
  const double4 p =
      1.0 - r2 * (1.0 / 3 - r2 * (1.0 / 5 - r2 * (1.0 / 7 - r2 * (1.0 / 9 - r2 * (1.0 / 11 - r2 * (1.0 / 13))))));
  const double4 base = (double4)(xsr_atan_eighths[k.x], xsr_atan_eighths[k.y], xsr_atan_eighths[k.z],
                                 xsr_atan_eighths[k.w]);
  const double4 a = base + r * p;
  return select(a, 0.5 * XSR_PI - a, swap);
}

/* s: the triangle's vertices minus the points (vertex j, component a at s[3j + a]). Returns the
 * lanes where the point lies on a vertex or inside the triangle (xsr_mvc_triangle's
 * XSR_ON_ELEMENT: the caller takes the scalar function there); w holds the other lanes' weights,
 * 0 where the scalar function skips the triangle (XSR_SKIP). */
inline long4 xsr_mvc_triangle4(const double4* s, double4* w, const double eps) {
  double4 d[3], u[9], theta[3], sth[3], cth[3], c[3], sn[3];
  double4 h = (double4)(0.0), ch = (double4)(1.0), sh = (double4)(0.0);
  long4 special = (long4)(0), skip;
  int i;
  for (i = 0; i < 3; ++i) {
    d[i] = sqrt(s[3 * i] * s[3 * i] + s[3 * i + 1] * s[3 * i + 1] + s[3 * i + 2] * s[3 * i + 2]);
    special |= d[i] <= eps;
    u[3 * i] = s[3 * i] / d[i]; u[3 * i + 1] = s[3 * i + 1] / d[i]; u[3 * i + 2] = s[3 * i + 2] / d[i];
  }
  for (i = 0; i < 3; ++i) { /* xsr_mvc_edge of the edge opposite vertex i, then the angle sums */
    const double4* a = u + 3 * ((i + 1) % 3);
    const double4* b = u + 3 * ((i + 2) % 3);
    const double4 dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    const double4 px = a[0] + b[0], py = a[1] + b[1], pz = a[2] + b[2];
    const double4 l = sqrt(dx * dx + dy * dy + dz * dz), m = sqrt(px * px + py * py + pz * pz);
    const double4 phi = xsr_atan2_nonneg4(l, m);
    const double4 cphi = 0.5 * m, sphi = 0.5 * l, cprev = ch;
    theta[i] = 2.0 * phi;
    sth[i] = 0.5 * l * m;
    cth[i] = 0.25 * (m * m - l * l);
    h += phi;
    ch = cprev * cphi - sh * sphi;
    sh = cprev * sphi + sh * cphi;
  }
  special |= XSR_PI - h < 1e-9;
  const double4 det = u[0] * (u[4] * u[8] - u[5] * u[7]) - u[1] * (u[3] * u[8] - u[5] * u[6]) +
                      u[2] * (u[3] * u[7] - u[4] * u[6]);
  skip = fabs(det) <= 1e-14;
  const double4 sgn = select((double4)(1.0), (double4)(-1.0), det < 0.0);
  for (i = 0; i < 3; ++i) {
    const double4 denom = sth[(i + 1) % 3] * sth[(i + 2) % 3];
    skip |= fabs(denom) <= 1e-300;
    c[i] = 2.0 * sh * (sh * cth[i] - ch * sth[i]) / denom - 1.0;
    c[i] = select(c[i], (double4)(1.0), c[i] > 1.0);
    c[i] = select(c[i], (double4)(-1.0), c[i] < -1.0);
    sn[i] = sgn * sqrt(1.0 - c[i] * c[i]);
    skip |= fabs(sn[i]) <= 1e-9;
  }
  for (i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    w[i] = (theta[i] - c[a] * theta[b] - c[b] * theta[a]) / (d[i] * sth[a] * sn[b]);
    w[i] = select(w[i], (double4)(0.0), skip | special);
  }
  return special;
}

inline void xsr_far_rule74(const double4* s, double4* w) {
  const double4 det = s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6]) +
                      s[2] * (s[3] * s[7] - s[4] * s[6]);
  int q;
  w[0] = (double4)(0.0); w[1] = (double4)(0.0); w[2] = (double4)(0.0);
  for (q = 0; q < 7; ++q) {
    const double b0 = xsr_rule7[q][1], b1 = xsr_rule7[q][2], b2 = xsr_rule7[q][3];
    const double4 yx = b0 * s[0] + b1 * s[3] + b2 * s[6], yy = b0 * s[1] + b1 * s[4] + b2 * s[7],
                  yz = b0 * s[2] + b1 * s[5] + b2 * s[8];
    const double4 r2 = yx * yx + yy * yy + yz * yz;
    const double4 k = xsr_rule7[q][0] * det / (r2 * r2);
    w[0] += k * b0; w[1] += k * b1; w[2] += k * b2;
  }
}

/* 3D: adds the 7-point rule's and the exact weights to lambda (#V rows of Pp; zero, or what the
 * far passes left there), four points per work item: from every triangle (all != 0, with
 * far_field 0: every triangle exact; or near_range[2b] < 0) or from those that may be near some
 * point of the points' block of `block`: near[near_range[2b]] .. near[near_range[2b + 1] - 1],
 * b = nb0 + p / block (local ids; the others are midpoint-rule triangles at every point of the
 * block, listed so by the host). Lanes on a vertex or inside a triangle take the scalar
 * xsr_add_simplex, and once a lane's point lies on a triangle it takes nothing more. Offsets as
 * above. */
__kernel void xsr_near_3(__global const double* V, const int v0, const int nv, __global const int* F, const int f0,
                         const int nf, __global const double* R, const int all, __global const int* near,
                         __global const int* near_range, const int nb0, const int block, __global const double* X0, __global const double* X1,
                         __global const double* X2, const int xo, const int Pp, const double eps,
                         const double far_field, __global double* lambda) {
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
  const double theta2 = far_field * far_field;
  for (k = first; k < last; ++k) {
    const int t = every ? k : near[k];
    __global const double* r = R + t * XSR_FAR_RECORD;
    const double4 cx = r[0] - x[0], cy = r[1] - x[1], cz = r[2] - x[2];
    const double4 t2 = theta2 * (cx * cx + cy * cy + cz * cz); /* xsr_far_tier */
    const long4 nearer = ~done & !(4.0 * r[3] < t2);
    const long4 rule7 = nearer & (r[3] < t2), exact = nearer & !(r[3] < t2);
    if (!any(nearer)) continue;
    double4 s[9], w[3], sum[3] = {(double4)(0.0), (double4)(0.0), (double4)(0.0)};
    for (j = 0; j < 3; ++j)
      for (a = 0; a < 3; ++a) s[3 * j + a] = V[F[3 * t + j] * 3 + a] - x[a];
    if (any(rule7)) {
      xsr_far_rule74(s, w);
      for (j = 0; j < 3; ++j) sum[j] = select(sum[j], w[j], rule7);
    }
    if (any(exact)) {
      const long4 special = xsr_mvc_triangle4(s, w, eps) & exact;
      for (j = 0; j < 3; ++j) sum[j] = select(sum[j], w[j], exact & ~special);
      if (any(special)) {
        long sp[4], dn[4];
        vstore4(special, 0, sp);
        vstore4(done, 0, dn);
        for (l = 0; l < 4; ++l)
          if (sp[l]) {
            const double xp[3] = {xl[0][l], xl[1][l], xl[2][l]};
            if (xsr_add_simplex(3, V, nv, F, t, R, xp, eps, far_field, Pp, p0 + l, lambda)) dn[l] = -1;
          }
        done = vload4(0, dn);
      }
    }
    for (j = 0; j < 3; ++j) {
      __global double* row = lambda + F[3 * t + j] * Pp;
      vstore4(vload4(q, row) + sum[j], q, row);
    }
  }
}
