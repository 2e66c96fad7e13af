/* The midpoint-rule triangles of one 3D cell at a chunk of points, as passes over the cell's
 * elements: the OpenCL twin of the CPU's tier, edge and gather passes (cell_tables_3.cpp), with
 * the same formulas in the same order, so both backends give these weights bit for bit. The
 * nearer triangles follow in xsr_near_3 (hermite_mvc.cl), which adds their weights to what
 * these passes leave in `lambda`.
 *
 * T (#F + 1 rows, the pad row included), Q (#E) and gather (#V) run on an NDRange
 * (Pp / 4, rows); Q_extra and lift run on Pp / 4 and loop over their pairs and vertices. A work
 * item takes four neighbouring points of one element (triangle, edge or vertex) as double4
 * arithmetic, which is SIMD on CPU devices (PoCL does not vectorise these loops across work
 * items by itself) and neighbouring words for neighbouring work items on GPUs.
 *
 * The cells' data are concatenated, one launch sequence per chunk of one cell's points: f0, e0
 * (and the like) are the cell's first triangle, edge, ... in the concatenated arrays, whose
 * entries hold the cell's own (local) ids; xo is the chunk's first point.
 * Points: X0, X1, X2 from xo, Pp each (Pp a multiple of the work-group width; the padding
 * repeats a point). Per-element rows of Pp doubles: T (#F + 1 rows), Q (#E), lambda (#V); row #F
 * of T is the pad row, zero, that f12 names for "no triangle".
 *   R     #F far-field records (mvc_element.h)
 *   mid   #E by 3 edge midpoints            f12  #E by 2: the edge's two triangles (#F: none)
 *   vertex_start, vertex_edges: each vertex's edges (CellTables3), vertex_start of #V + 1
 *         entries per cell
 *   extra (edge, triangle) pairs beyond two triangles per edge, n_extra of them. */

#define XSR_POINTS                                                                                             \
  __global const double *restrict X0, __global const double *restrict X1, __global const double *restrict X2,   \
      const int xo, const int Pp

/* T = h A / 3 of the midpoint-rule triangles, 0 for the others (xsr_far_tier); rows nf + 1. */
__kernel void xsr_far_T(__global const double* restrict R, const int f0, const int nf, XSR_POINTS, const double theta,
                        __global double* restrict T) {
  const size_t q = get_global_id(0), f = get_global_id(1);
  if (f == (size_t)nf) { /* the pad row */
    vstore4((double4)(0.0), q, T + f * Pp);
    return;
  }
  __global const double* r = R + (f0 + f) * XSR_FAR_RECORD;
  const double4 x0 = vload4(q, X0 + xo), x1 = vload4(q, X1 + xo), x2 = vload4(q, X2 + xo);
  long4 within;
  const long4 mid = xsr_far_tier4(r[0] - x0, r[1] - x1, r[2] - x2, r[3], theta, &within);
  const double4 one = select((double4)(0.0), (double4)(1.0), mid);
  vstore4(one * (r[16] - (r[13] * x0 + r[14] * x1 + r[15] * x2)), q, T + f * Pp);
}

/* Q_e = K(m_e) (T_f1 + T_f2), K(m) = 1 / |m - x|^4, floored as on the CPU; rows ne. */
__kernel void xsr_far_Q(__global const double* restrict mid, __global const int* restrict f12, const int e0,
                        XSR_POINTS, __global const double* restrict T, __global double* restrict Q) {
  const size_t q = get_global_id(0), e = get_global_id(1);
  __global const double* m = mid + 3 * (e0 + e);
  __global const int* t = f12 + 2 * (e0 + e);
  const double4 dx = m[0] - vload4(q, X0 + xo), dy = m[1] - vload4(q, X1 + xo), dz = m[2] - vload4(q, X2 + xo);
  const double4 m2 = dx * dx + dy * dy + dz * dz, m4 = m2 * m2;
  const double4 w = vload4(q, T + (size_t)t[0] * Pp) + vload4(q, T + (size_t)t[1] * Pp);
  vstore4(w / fmax(m4, 1e-280), q, Q + e * Pp);
}

/* The triangles beyond two per edge (extra[k0 ..], local ids), in the CPU's order. */
__kernel void xsr_far_Q_extra(__global const double* restrict mid, __global const int* restrict extra, const int e0,
                              const int k0, const int n_extra, XSR_POINTS, __global const double* restrict T,
                              __global double* restrict Q) {
  const size_t q = get_global_id(0);
  int k;
  for (k = k0; k < k0 + n_extra; ++k) {
    const int e = extra[2 * k], f = extra[2 * k + 1];
    __global const double* m = mid + 3 * (e0 + e);
    const double4 dx = m[0] - vload4(q, X0 + xo), dy = m[1] - vload4(q, X1 + xo), dz = m[2] - vload4(q, X2 + xo);
    const double4 m2 = dx * dx + dy * dy + dz * dz;
    __global double* row = Q + (size_t)e * Pp;
    vstore4(vload4(q, row) + vload4(q, T + (size_t)f * Pp) / fmax(m2 * m2, 1e-280), q, row);
  }
}

/* lambda_i = the sum of Q over vertex i's edges: vertex_edges[vertex_start[i] ..
 * vertex_start[i + 1]), the cell's entries from s0 and ve0. */
__kernel void xsr_far_gather(__global const int* restrict vertex_start, const int s0,
                             __global const int* restrict vertex_edges, const int ve0, const int Pp,
                             __global const double* restrict Q, __global double* restrict lambda) {
  const size_t q = get_global_id(0), i = get_global_id(1);
  __global const int* e = vertex_edges + ve0;
  double4 acc = (double4)(0.0);
  int k;
  for (k = vertex_start[s0 + i]; k < vertex_start[s0 + i + 1]; ++k) acc += vload4(q, Q + (size_t)e[k] * Pp);
  vstore4(acc, q, lambda + i * Pp);
}

/* F at four points from their weights (#V rows of Pp, every triangle's share added): lambda_i /
 * their sum, then Langer & Seidel's lift (xsr_hermite_lift4), as the CPU's lift pass and in its
 * order. NaN where a point has no coordinates. V, f, G
 * from the cell's first vertex v0; out from xo. Corner copies (CellBoundary::copy_start): cs0 < 0
 * for none; else the copies of row i < n0 are the rows copy_start[cs0 + i] ..
 * copy_start[cs0 + i + 1], and a row and its copies are one vertex. */
inline double4 xsr_hermite_term4(__global const double* restrict V, __global const double* restrict f,
                                 __global const double* restrict G, const int i, const double4 x0, const double4 x1,
                                 const double4 x2) {
  return f[i] + (G[3 * i] * (x0 - V[3 * i]) + G[3 * i + 1] * (x1 - V[3 * i + 1]) + G[3 * i + 2] * (x2 - V[3 * i + 2]));
}

__kernel void xsr_far_lift(__global const double* restrict V, __global const double* restrict f,
                           __global const double* restrict G, const int v0, const int nv,
                           __global const int* restrict copy_start, const int cs0, const int n0, XSR_POINTS,
                           const int linear, __global const double* restrict lambda, __global double* restrict out) {
  const size_t q = get_global_id(0);
  const double4 x0 = vload4(q, X0 + xo), x1 = vload4(q, X1 + xo), x2 = vload4(q, X2 + xo);
  double4 sum = (double4)(0.0), lin = (double4)(0.0), num = (double4)(0.0), den = (double4)(0.0);
  int i, k;
  V += 3 * v0;
  G += 3 * v0;
  f += v0;
  for (i = 0; i < nv; ++i) sum += vload4(q, lambda + (size_t)i * Pp);
  const int np = cs0 < 0 ? nv : n0;
  for (i = 0; i < np; ++i) {
    const int k0 = cs0 < 0 ? 0 : copy_start[cs0 + i], k1 = cs0 < 0 ? 0 : copy_start[cs0 + i + 1];
    if (k0 == k1) { /* no copies */
      const double4 t = vload4(q, lambda + (size_t)i * Pp) / sum;
      lin += t * f[i];
      if (linear) continue;
      const double4 mu = xsr_hermite_lift4(t);
      num += mu * xsr_hermite_term4(V, f, G, i, x0, x1, x2);
      den += mu;
      continue;
    }
    double4 w = vload4(q, lambda + (size_t)i * Pp);
    double4 wh = w * xsr_hermite_term4(V, f, G, i, x0, x1, x2);
    for (k = k0; k < k1; ++k) {
      const double4 l = vload4(q, lambda + (size_t)k * Pp);
      w += l;
      wh += l * xsr_hermite_term4(V, f, G, k, x0, x1, x2);
    }
    const double4 t = w / sum;
    lin += t * f[i];
    if (linear) continue;
    const double4 mu = xsr_hermite_lift4(t);
    num += mu * (wh / select(w, (double4)(1.0), w == 0.0));
    den += mu;
  }
  const double4 value = linear ? lin : select(lin, num / den, den > 0.0);
  vstore4(select(value, (double4)(NAN), !(fabs(sum) > 0.0) || !isfinite(sum)), q, out + xo);
}
