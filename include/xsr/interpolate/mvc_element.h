/* Per-element mean value mathematics, written once in the common subset of C++ and OpenCL C so
 * the CPU backend and the OpenCL kernels cannot drift (docs/method.md, docs/performance.md). Included by
 * mean_value_coordinates.h (C++) and prepended to the kernels in kernels/ at build time.
 *
 * An element is one boundary simplex: a segment (2D) or a triangle (3D). s holds the vectors
 * from the evaluation point x to the element's vertices (s[i*D + a]). The function adds the
 * element's unnormalised weights to w and returns
 *   XSR_ACCUMULATE: w holds weights to add to the running sums;
 *   XSR_ON_ELEMENT: x lies on the element: w holds x's normalised coordinates on it, and they
 *                   alone define x's coordinates (boundary values are interpolated exactly);
 *   XSR_SKIP:       x lies on the element's supporting line/plane outside it: no contribution.
 * eps is an absolute length (a tiny fraction of the domain's size). */
#ifndef XSR_MVC_ELEMENT_H
#define XSR_MVC_ELEMENT_H

#ifdef __OPENCL_VERSION__
#define XSR_FN inline
#define XSR_PRIVATE __private
#define XSR_CONSTANT __constant
#define XSR_GLOBAL __global
#else
#define XSR_FN inline
#define XSR_PRIVATE
#define XSR_CONSTANT static const
#define XSR_GLOBAL
#endif

#define XSR_ACCUMULATE 0
#define XSR_ON_ELEMENT 1
#define XSR_SKIP 2
#define XSR_PI 3.14159265358979323846

/* Floater's mean value weights of a segment (x at the origin, s = (v_a - x, v_b - x)). */
XSR_FN int xsr_mvc_segment(const XSR_PRIVATE double* s, XSR_PRIVATE double* w, double eps) {
  const double ra = sqrt(s[0] * s[0] + s[1] * s[1]);
  const double rb = sqrt(s[2] * s[2] + s[3] * s[3]);
  if (ra <= eps) { w[0] = 1.0; w[1] = 0.0; return XSR_ON_ELEMENT; }
  if (rb <= eps) { w[0] = 0.0; w[1] = 1.0; return XSR_ON_ELEMENT; }
  const double det = s[0] * s[3] - s[1] * s[2]; /* 2 A: signed, > 0 when x is left of a->b */
  const double dot = s[0] * s[2] + s[1] * s[3];
  if (fabs(det) <= eps * (ra + rb) * 1e-3) {
    if (dot < 0.0) { /* on the segment: linear interpolation between its ends */
      w[0] = rb / (ra + rb); w[1] = ra / (ra + rb); return XSR_ON_ELEMENT;
    }
    w[0] = 0.0; w[1] = 0.0; return XSR_SKIP; /* on the line beyond an end: angle 0 */
  }
  /* tan(alpha/2) in the form without cancellation */
  const double t = dot >= 0.0 ? det / (ra * rb + dot) : (ra * rb - dot) / det;
  w[0] = t / ra; w[1] = t / rb;
  return XSR_ACCUMULATE;
}

/* atan(k / 8), k = 0..8 */
XSR_CONSTANT double xsr_atan_eighths[9] = {
    0.0, 0.12435499454676143503, 0.24497866312686415417, 0.3587706702705722204, 0.46364760900080611621,
    0.55859931534356243597, 0.6435011087932843868, 0.71882999962162450542, 0.78539816339744830962};

/* atan2(y, x) in [0, pi/2] for y, x >= 0, not both 0 -- the only case the weights need. Written
 * out rather than taken from the maths library because OpenCL implementations' atan2 is several
 * times slower than glibc's (PoCL: 3.5x) and because both backends then round identically.
 * t = min/max in [0, 1]; atan t = atan c + atan r with c = k/8 nearest t and
 * r = (t - c)/(1 + t c), |r| <= 1/16, where the alternating series to r^13 leaves a relative
 * error below r^14/15 = 1e-18. */
XSR_FN double xsr_atan2_nonneg(double y, double x) {
  const int swap = y > x;
  const double t = swap ? x / y : y / x;
  const int k = t <= 1.0 ? (int)(8.0 * t + 0.5) : 0; /* NaN: k = 0, and NaN comes out */
  const double c = 0.125 * k;
  const double r = (t - c) / (1.0 + t * c), r2 = r * r;
  const double p =
      1.0 - r2 * (1.0 / 3 - r2 * (1.0 / 5 - r2 * (1.0 / 7 - r2 * (1.0 / 9 - r2 * (1.0 / 11 - r2 * (1.0 / 13))))));
  const double a = xsr_atan_eighths[k] + r * p;
  return swap ? 0.5 * XSR_PI - a : a;
}

/* The half angle phi of the edge between unit vectors a and b seen from x, with l = |a - b| and
 * m = |a + b| (l^2 + m^2 = 4): the angle is theta = 2 phi, phi = atan2(l, m),
 * (cos phi, sin phi) = (m, l) / 2. Symmetric in a and b, bit for bit. */
XSR_FN void xsr_mvc_edge(const XSR_PRIVATE double* a, const XSR_PRIVATE double* b, XSR_PRIVATE double* lmphi) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  const double px = a[0] + b[0], py = a[1] + b[1], pz = a[2] + b[2];
  lmphi[0] = sqrt(dx * dx + dy * dy + dz * dz);
  lmphi[1] = sqrt(px * px + py * py + pz * pz);
  lmphi[2] = xsr_atan2_nonneg(lmphi[0], lmphi[1]);
}

/* Ju, Schaefer & Warren's weights of a triangle from its vertices' distances d[i] and unit
 * vectors u[3i..3i+2] (seen from x) and its edges' xsr_mvc_edge values e[3i..3i+2] for the edge
 * opposite vertex i, so that callers summing many triangles can compute each vertex's and each
 * edge's share once. sin theta = l m / 2, cos theta = (m^2 - l^2) / 4; h = sum of the phi_i,
 * and (cos h, sin h) is the product of the (cos phi_i, sin phi_i) -- one arctangent per angle
 * and no other transcendental function. */
XSR_FN int xsr_mvc_triangle_from(const XSR_PRIVATE double* d, const XSR_PRIVATE double* u,
                                 const XSR_PRIVATE double* e, XSR_PRIVATE double* w) {
  double theta[3], c[3], sn[3], sth[3], cth[3], h = 0.0, ch = 1.0, sh = 0.0;
  int i;
  for (i = 0; i < 3; ++i) {
    const double l = e[3 * i], m = e[3 * i + 1], phi = e[3 * i + 2], cphi = 0.5 * m, sphi = 0.5 * l, cprev = ch;
    theta[i] = 2.0 * phi;
    sth[i] = 0.5 * l * m;
    cth[i] = 0.25 * (m * m - l * l);
    h += phi;
    ch = cprev * cphi - sh * sphi;
    sh = cprev * sphi + sh * cphi;
  }
  if (XSR_PI - h < 1e-9) { /* x inside the triangle: its barycentric coordinates */
    double sum = 0.0;
    for (i = 0; i < 3; ++i) { w[i] = sth[i] * d[(i + 2) % 3] * d[(i + 1) % 3]; sum += w[i]; }
    for (i = 0; i < 3; ++i) w[i] /= sum;
    return XSR_ON_ELEMENT;
  }
  const double det = u[0] * (u[4] * u[8] - u[5] * u[7]) - u[1] * (u[3] * u[8] - u[5] * u[6]) +
                     u[2] * (u[3] * u[7] - u[4] * u[6]);
  /* x on the triangle's plane outside it, or a degenerate (zero-area) triangle: no solid angle,
   * and the formula below would divide one rounding error by another. */
  if (fabs(det) <= 1e-14) { w[0] = 0.0; w[1] = 0.0; w[2] = 0.0; return XSR_SKIP; }
  const double sgn = det < 0.0 ? -1.0 : 1.0;
  for (i = 0; i < 3; ++i) {
    const double denom = sth[(i + 1) % 3] * sth[(i + 2) % 3];
    if (fabs(denom) <= 1e-300) { w[0] = 0.0; w[1] = 0.0; w[2] = 0.0; return XSR_SKIP; }
    c[i] = 2.0 * sh * (sh * cth[i] - ch * sth[i]) / denom - 1.0; /* sin(h - theta_i) expanded */
    if (c[i] > 1.0) c[i] = 1.0;
    if (c[i] < -1.0) c[i] = -1.0;
    sn[i] = sgn * sqrt(1.0 - c[i] * c[i]);
    if (fabs(sn[i]) <= 1e-9) { w[0] = 0.0; w[1] = 0.0; w[2] = 0.0; return XSR_SKIP; }
  }
  for (i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    w[i] = (theta[i] - c[a] * theta[b] - c[b] * theta[a]) / (d[i] * sth[a] * sn[b]);
  }
  return XSR_ACCUMULATE;
}

/* Ju, Schaefer & Warren's mean value weights of a triangle (robust form), from s alone. */
XSR_FN int xsr_mvc_triangle(const XSR_PRIVATE double* s, XSR_PRIVATE double* w, double eps) {
  double d[3], u[9], e[9];
  int i;
  for (i = 0; i < 3; ++i) {
    d[i] = sqrt(s[3 * i] * s[3 * i] + s[3 * i + 1] * s[3 * i + 1] + s[3 * i + 2] * s[3 * i + 2]);
    if (d[i] <= eps) { w[0] = 0.0; w[1] = 0.0; w[2] = 0.0; w[i] = 1.0; return XSR_ON_ELEMENT; }
    u[3 * i] = s[3 * i] / d[i]; u[3 * i + 1] = s[3 * i + 1] / d[i]; u[3 * i + 2] = s[3 * i + 2] / d[i];
  }
  for (i = 0; i < 3; ++i) xsr_mvc_edge(u + 3 * ((i + 1) % 3), u + 3 * ((i + 2) % 3), e + 3 * i);
  return xsr_mvc_triangle_from(d, u, e, w);
}

/* The far field of a triangle (docs/performance.md). Mean value weights are surface integrals,
 *   w_i(x) = 2 * integral over T of phi_i(y) h / |y - x|^4 dA,   h = n . (y - x),
 * (phi_i: the hat function of vertex i, n: the unit normal; h is constant on T, and
 * h A = det(s0, s1, s2) / 2). Away from x the integrand is smooth on T and a quadrature rule
 * replaces the exact formula: with r the distance from x to T's centroid and d T's diameter,
 *   d < theta r / 2:  the edge-midpoint rule (3 points, exact for quadratics);
 *   d < theta r:      the 7-point rule exact for quintics (Dunavant's degree-5 rule);
 * otherwise the exact formula. Measured on random triangles: the
 * 3-point rule is within 14 % (mean 3.5 %) of the exact weight at d = r / 2, the 7-point rule
 * within 7 % (mean 0.2 %) at d = r; a far triangle's weight is a small part of the sum, so the
 * field moves far less (docs/performance.md). theta = 0 sums every triangle exactly. */
XSR_CONSTANT double xsr_rule7[7][4] = {
    {0.225, 1.0 / 3, 1.0 / 3, 1.0 / 3},
    {0.13239415278850618, 0.059715871789769820, 0.47014206410511509, 0.47014206410511509},
    {0.13239415278850618, 0.47014206410511509, 0.059715871789769820, 0.47014206410511509},
    {0.13239415278850618, 0.47014206410511509, 0.47014206410511509, 0.059715871789769820},
    {0.12593918054482715, 0.79742698535308732, 0.10128650732345634, 0.10128650732345634},
    {0.12593918054482715, 0.10128650732345634, 0.79742698535308732, 0.10128650732345634},
    {0.12593918054482715, 0.10128650732345634, 0.10128650732345634, 0.79742698535308732}};

/* Which rule a triangle takes: 1 the midpoint rule, 2 the 7-point rule, 0 the exact formula,
 * from its centroid c and squared diameter d2 (r = |c - x|). */
XSR_FN int xsr_far_tier(double cx, double cy, double cz, double d2, double theta) {
  if (!(theta > 0.0)) return 0;
  const double t2 = theta * theta * (cx * cx + cy * cy + cz * cz);
  return 4.0 * d2 < t2 ? 1 : d2 < t2 ? 2 : 0;
}

/* The 7-point rule from s (see above): w_i = 2 h A sum_q omega_q beta_qi K(y_q), 2 h A = det. */
XSR_FN void xsr_far_rule7(const XSR_PRIVATE double* s, XSR_PRIVATE double* w) {
  const double det = s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6]) +
                     s[2] * (s[3] * s[7] - s[4] * s[6]);
  int q;
  w[0] = 0.0; w[1] = 0.0; w[2] = 0.0;
  for (q = 0; q < 7; ++q) {
    const double b0 = xsr_rule7[q][1], b1 = xsr_rule7[q][2], b2 = xsr_rule7[q][3];
    const double yx = b0 * s[0] + b1 * s[3] + b2 * s[6], yy = b0 * s[1] + b1 * s[4] + b2 * s[7],
                 yz = b0 * s[2] + b1 * s[5] + b2 * s[8];
    const double r2 = yx * yx + yy * yy + yz * yz;
    const double k = xsr_rule7[q][0] * det / (r2 * r2);
    w[0] += k * b0; w[1] += k * b1; w[2] += k * b2;
  }
}

/* A triangle's far-field record, XSR_FAR_RECORD doubles, so that the far test and the midpoint
 * rule need neither its vertices nor any square root: centroid (3), squared diameter, the edge
 * midpoints m01, m12, m20 (9), a = (area vector) / 3 (3) and a . v0. Then h A / 3 =
 * a . v0 - a . x, and w_i = (h A / 3) (K(m_ij) + K(m_ik)). */
#define XSR_FAR_RECORD 17

/* Tier 1 from the record (x: the point). */
XSR_FN void xsr_far_midpoint(const XSR_GLOBAL double* r, double x0, double x1, double x2, XSR_PRIVATE double* w) {
  double k[3];
  int i;
  for (i = 0; i < 3; ++i) {
    const double mx = r[4 + 3 * i] - x0, my = r[5 + 3 * i] - x1, mz = r[6 + 3 * i] - x2;
    const double m2 = mx * mx + my * my + mz * mz;
    k[i] = 1.0 / (m2 * m2);
  }
  const double c = r[16] - (r[13] * x0 + r[14] * x1 + r[15] * x2);
  w[0] = c * (k[0] + k[2]);
  w[1] = c * (k[0] + k[1]);
  w[2] = c * (k[1] + k[2]);
}

/* G(t) = (1 - cos(pi t)) / 2 = sin^2(pi t / 2). Most coordinates are small (far vertices): there
 * sin z, z = pi t / 2 <= pi / 16, is its series to z^11 (relative error below 1e-18), which is
 * cheaper than cos and free of the cancellation in 1 - cos. */
XSR_FN double xsr_hermite_lift(double t) {
  if (t < 0.125 && t > -0.125) {
    const double z = 0.5 * XSR_PI * t, z2 = z * z;
    const double sn =
        z * (1.0 - z2 / 6.0 * (1.0 - z2 / 20.0 * (1.0 - z2 / 42.0 * (1.0 - z2 / 72.0 * (1.0 - z2 / 110.0)))));
    return sn * sn;
  }
  return 0.5 * (1.0 - cos(XSR_PI * t));
}

#endif
