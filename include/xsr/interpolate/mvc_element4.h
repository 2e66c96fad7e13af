/* Four-lane forms of mvc_element.h's triangle functions: one triangle seen from four points at
 * once, the same operations in the same order as the scalar functions, so that each lane rounds
 * as they do. Written once in the common subset of C++ (GCC/Clang vector extensions) and OpenCL
 * C (double4), like mvc_element.h, after which it is included (C++: by cell_tables_3.cpp; OpenCL:
 * prepended to the kernels at build time). A lane is a double; a mask lane is -1 (true) or 0.
 * C++: compile with -Wno-psabi (GCC notes that 32-byte vectors pass differently without AVX;
 * every function here is inlined). */
#ifndef XSR_MVC_ELEMENT4_H
#define XSR_MVC_ELEMENT4_H

#ifdef __OPENCL_VERSION__
typedef double4 xsr_d4;
typedef long4 xsr_m4;
#define XSR_FN4 inline
#define XSR_D4(x) ((double4)(x))
#define xsr_select4(a, b, m) select((a), (b), (m)) /* b where m, else a */
#define xsr_sqrt4(v) sqrt(v)
#define xsr_fabs4(v) fabs(v)
#define xsr_any4(m) any(m)
/* c = k / 8 and atan(k / 8) for k = (int)(8 t + 0.5) where t <= 1, else k = 0 (NaN: 0) */
inline void xsr_atan_reduce4(const double4 t, double4* c, double4* base) {
  const int4 k = select((int4)(0), convert_int4(8.0 * t + 0.5), convert_int4(t <= 1.0));
  *c = 0.125 * convert_double4(k);
  *base = (double4)(xsr_atan_eighths[k.x], xsr_atan_eighths[k.y], xsr_atan_eighths[k.z], xsr_atan_eighths[k.w]);
}
#else
/* 32-byte aligned whatever the target (GCC gives the plain vector type 16 without AVX but assumes
 * 32 in code compiled for AVX); may alias arrays of four doubles */
typedef double xsr_d4 __attribute__((vector_size(32), aligned(32), __may_alias__));
typedef decltype(xsr_d4{} < xsr_d4{}) xsr_m4;
#define XSR_FN4 inline __attribute__((always_inline))
XSR_FN4 xsr_d4 XSR_D4(double x) { return xsr_d4{x, x, x, x}; }
XSR_FN4 xsr_d4 xsr_select4(xsr_d4 a, xsr_d4 b, xsr_m4 m) { return m ? b : a; }
#if defined(__SSE2__) && defined(__GNUC__) && !defined(__clang__)
/* two SSE2 halves (GCC does not fuse four scalar square roots); correctly rounded like sqrt */
typedef double xsr_d2 __attribute__((vector_size(16)));
XSR_FN4 xsr_d4 xsr_sqrt4(xsr_d4 v) {
  const xsr_d2 lo = __builtin_ia32_sqrtpd(xsr_d2{v[0], v[1]}), hi = __builtin_ia32_sqrtpd(xsr_d2{v[2], v[3]});
  return xsr_d4{lo[0], lo[1], hi[0], hi[1]};
}
#else
XSR_FN4 xsr_d4 xsr_sqrt4(xsr_d4 v) { return xsr_d4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])}; }
#endif
XSR_FN4 xsr_d4 xsr_fabs4(xsr_d4 v) { return xsr_d4{std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2]), std::fabs(v[3])}; }
XSR_FN4 bool xsr_any4(xsr_m4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
XSR_FN4 void xsr_atan_reduce4(xsr_d4 t, xsr_d4* c, xsr_d4* base) {
  for (int l = 0; l < 4; ++l) {
    const int k = (int)(8.0 * (t[l] <= 1.0 ? t[l] : 0.0) + 0.5);   /* t >= 0 */
    (*c)[l] = 0.125 * k;
    (*base)[l] = xsr_atan_eighths[k];
  }
}
#endif

/* xsr_atan2_nonneg, lane by lane */
XSR_FN4 xsr_d4 xsr_atan2_nonneg4(const xsr_d4 y, const xsr_d4 x) {
  const xsr_m4 swap = y > x;
  const xsr_d4 t = xsr_select4(y / x, x / y, swap);
  xsr_d4 c, base;
  xsr_atan_reduce4(t, &c, &base);
  const xsr_d4 r = (t - c) / (1.0 + t * c), r2 = r * r;
  const xsr_d4 p =
      1.0 - r2 * (1.0 / 3 - r2 * (1.0 / 5 - r2 * (1.0 / 7 - r2 * (1.0 / 9 - r2 * (1.0 / 11 - r2 * (1.0 / 13))))));
  const xsr_d4 a = base + r * p;
  return xsr_select4(a, 0.5 * XSR_PI - a, swap);
}

/* xsr_mvc_triangle for four points. s: the triangle's vertices minus the points (vertex j,
 * component a at s[3j + a]). Returns the lanes where the point lies on a vertex or inside the
 * triangle (the scalar function's XSR_ON_ELEMENT: the caller takes the scalar function there);
 * w holds the other lanes' weights, 0 where the scalar function skips the triangle. */
XSR_FN4 xsr_m4 xsr_mvc_triangle4(const XSR_PRIVATE xsr_d4* s, XSR_PRIVATE xsr_d4* w, const double eps) {
  xsr_d4 d[3], u[9], theta[3], sth[3], cth[3], c[3], sn[3];
  xsr_d4 h = XSR_D4(0.0), ch = XSR_D4(1.0), sh = XSR_D4(0.0);
  xsr_m4 special = XSR_D4(0.0) != XSR_D4(0.0), skip; /* all false */
  int i;
  for (i = 0; i < 3; ++i) {
    d[i] = xsr_sqrt4(s[3 * i] * s[3 * i] + s[3 * i + 1] * s[3 * i + 1] + s[3 * i + 2] * s[3 * i + 2]);
    special |= d[i] <= eps;
    u[3 * i] = s[3 * i] / d[i]; u[3 * i + 1] = s[3 * i + 1] / d[i]; u[3 * i + 2] = s[3 * i + 2] / d[i];
  }
  for (i = 0; i < 3; ++i) { /* xsr_mvc_edge of the edge opposite vertex i, then the angle sums */
    const XSR_PRIVATE xsr_d4* a = u + 3 * ((i + 1) % 3);
    const XSR_PRIVATE xsr_d4* b = u + 3 * ((i + 2) % 3);
    const xsr_d4 dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    const xsr_d4 px = a[0] + b[0], py = a[1] + b[1], pz = a[2] + b[2];
    const xsr_d4 l = xsr_sqrt4(dx * dx + dy * dy + dz * dz), m = xsr_sqrt4(px * px + py * py + pz * pz);
    const xsr_d4 phi = xsr_atan2_nonneg4(l, m);
    const xsr_d4 cphi = 0.5 * m, sphi = 0.5 * l, cprev = ch;
    theta[i] = 2.0 * phi;
    sth[i] = 0.5 * l * m;
    cth[i] = 0.25 * (m * m - l * l);
    h += phi;
    ch = cprev * cphi - sh * sphi;
    sh = cprev * sphi + sh * cphi;
  }
  special |= XSR_PI - h < 1e-9;
  const xsr_d4 det = u[0] * (u[4] * u[8] - u[5] * u[7]) - u[1] * (u[3] * u[8] - u[5] * u[6]) +
                     u[2] * (u[3] * u[7] - u[4] * u[6]);
  skip = xsr_fabs4(det) <= 1e-14;
  const xsr_d4 sgn = xsr_select4(XSR_D4(1.0), XSR_D4(-1.0), det < 0.0);
  for (i = 0; i < 3; ++i) {
    const xsr_d4 denom = sth[(i + 1) % 3] * sth[(i + 2) % 3];
    skip |= xsr_fabs4(denom) <= 1e-300;
    c[i] = 2.0 * sh * (sh * cth[i] - ch * sth[i]) / denom - 1.0;
    c[i] = xsr_select4(c[i], XSR_D4(1.0), c[i] > 1.0);
    c[i] = xsr_select4(c[i], XSR_D4(-1.0), c[i] < -1.0);
    sn[i] = sgn * xsr_sqrt4(1.0 - c[i] * c[i]);
    skip |= xsr_fabs4(sn[i]) <= 1e-9;
  }
  for (i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    w[i] = (theta[i] - c[a] * theta[b] - c[b] * theta[a]) / (d[i] * sth[a] * sn[b]);
    w[i] = xsr_select4(w[i], XSR_D4(0.0), skip | special);
  }
  return special;
}

/* xsr_far_rule7 for four points, from s as above */
XSR_FN4 void xsr_far_rule74(const XSR_PRIVATE xsr_d4* s, XSR_PRIVATE xsr_d4* w) {
  const xsr_d4 det = s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6]) +
                     s[2] * (s[3] * s[7] - s[4] * s[6]);
  int q;
  w[0] = XSR_D4(0.0); w[1] = XSR_D4(0.0); w[2] = XSR_D4(0.0);
  for (q = 0; q < 7; ++q) {
    const double b0 = xsr_rule7[q][1], b1 = xsr_rule7[q][2], b2 = xsr_rule7[q][3];
    const xsr_d4 yx = b0 * s[0] + b1 * s[3] + b2 * s[6], yy = b0 * s[1] + b1 * s[4] + b2 * s[7],
                 yz = b0 * s[2] + b1 * s[5] + b2 * s[8];
    const xsr_d4 r2 = yx * yx + yy * yy + yz * yz;
    const xsr_d4 k = xsr_rule7[q][0] * det / (r2 * r2);
    w[0] += k * b0; w[1] += k * b1; w[2] += k * b2;
  }
}

/* xsr_far_tier for four points, from the offsets (dx, dy, dz) of the triangle's centroid to them
 * and its squared diameter d2: the lanes where the midpoint rule applies (tier 1); *within gets
 * those where a rule applies (tier 1 or 2). */
XSR_FN4 xsr_m4 xsr_far_tier4(const xsr_d4 dx, const xsr_d4 dy, const xsr_d4 dz, const double d2, const double theta,
                             XSR_PRIVATE xsr_m4* within) {
  const xsr_d4 t2 = theta * theta * (dx * dx + dy * dy + dz * dz);
  *within = d2 < t2;
  return 4.0 * d2 < t2;
}

/* xsr_hermite_lift for four coordinates: the series where |t| < 1/8, the cosine beyond. */
XSR_FN4 xsr_d4 xsr_hermite_lift4(const xsr_d4 t) {
  const xsr_d4 z = 0.5 * XSR_PI * t, z2 = z * z;
  const xsr_d4 sn =
      z * (1.0 - z2 / 6.0 * (1.0 - z2 / 20.0 * (1.0 - z2 / 42.0 * (1.0 - z2 / 72.0 * (1.0 - z2 / 110.0)))));
  xsr_d4 mu = sn * sn;
  const xsr_m4 large = ~((t < 0.125) & (t > -0.125));
  if (xsr_any4(large)) {
#ifdef __OPENCL_VERSION__
    mu = select(mu, 0.5 * (1.0 - cos(XSR_PI * t)), large);
#else
    for (int l = 0; l < 4; ++l)
      if (large[l]) mu[l] = xsr_hermite_lift(t[l]);
#endif
  }
  return mu;
}

/* One nearer triangle at four points: the 7-point rule's weights in the lanes of `rule7`, the
 * exact formula's in those of `exact`, 0 elsewhere (s as above). Returns the lanes of `exact`
 * where the point lies on a vertex or inside the triangle, which the caller takes with the scalar
 * xsr_mvc_triangle. */
XSR_FN4 xsr_m4 xsr_near_triangle4(const XSR_PRIVATE xsr_d4* s, const xsr_m4 rule7, const xsr_m4 exact,
                                  const double eps, XSR_PRIVATE xsr_d4* sum) {
  xsr_d4 w[3];
  xsr_m4 special = rule7 & ~rule7;
  int j;
  for (j = 0; j < 3; ++j) sum[j] = XSR_D4(0.0);
  if (xsr_any4(rule7)) {
    xsr_far_rule74(s, w);
    for (j = 0; j < 3; ++j) sum[j] = xsr_select4(sum[j], w[j], rule7);
  }
  if (xsr_any4(exact)) {
    special = xsr_mvc_triangle4(s, w, eps) & exact;
    for (j = 0; j < 3; ++j) sum[j] = xsr_select4(sum[j], w[j], exact & ~special);
  }
  return special;
}

#endif
